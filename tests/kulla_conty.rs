//! Kulla and Conty's multiple scattering for direct light passes the white furnace: GGX's
//! single-scattering lobe (height-correlated, F = 1, by quadrature over the hemisphere) plus
//! `kulla_conty_multiscatter` with E and E_avg from the DFG term reflects all it receives, for
//! every roughness and view; with Schlick's Fresnel and its F_avg the coloured lobe keeps
//! within what it receives and above the single-scattering lobe.

mod common;

use common::{d_ggx, directional_albedo, gauss_legendre, integrate_panels, schlick, v_correlated};
use glam::DVec3;
use refshade::ibl::{dfg, kulla_conty_multiscatter, DfgModel};
use refshade::Roughness;

/// E(μ) at f0 = 1, the DFG term's scale + bias, height-correlated, well converged.
fn e(mu: f64, roughness: f64) -> f64 {
    let t = dfg::<f64>(mu, Roughness(roughness), DfgModel::HeightCorrelated, 16_384);
    t.x + t.y
}

/// μ's panels on [0, 1], narrower towards grazing where E changes fastest.
const MU_BREAKS: [f64; 7] = [0.0, 0.01, 0.05, 0.15, 0.35, 0.65, 1.0];

struct Table {
    nodes: Vec<(f64, f64)>,
    e_avg: f64,
}

/// E at the Gauss-Legendre nodes in μ, and E_avg = 2 ∫ E μ dμ over them.
fn table(roughness: f64) -> Table {
    let rule = gauss_legendre(8);
    let mut nodes = Vec::new();
    let e_avg = 2.0
        * integrate_panels(&MU_BREAKS, &rule, |mu| {
            let value = e(mu, roughness);
            nodes.push((mu, value));
            value * mu
        });
    Table { nodes, e_avg }
}

/// ∫ f_ms μ_i dω_i = 2π ∫ f_ms(μ_o, μ_i) μ_i dμ_i, on the table's own nodes.
fn multiscatter_albedo(t: &Table, e_o: f64, f_avg: DVec3) -> DVec3 {
    let rule = gauss_legendre(8);
    let mut k = 0;
    let mut total = DVec3::ZERO;
    for w in MU_BREAKS.windows(2) {
        let half = (w[1] - w[0]) / 2.0;
        for (_, weight) in &rule {
            let (mu, e_i) = t.nodes[k];
            k += 1;
            total += 2.0
                * std::f64::consts::PI
                * weight
                * half
                * mu
                * kulla_conty_multiscatter::<f64>(e_o, e_i, t.e_avg, f_avg);
        }
    }
    total
}

#[test]
fn white_lobe_with_multiple_scattering_passes_the_furnace() {
    let mut worst = (0.0f64, 0.0, 0.0, 0.0);
    let mut least_single = f64::INFINITY;
    for roughness in [0.045, 0.2, 0.5, 0.8, 1.0] {
        let alpha = roughness * roughness;
        let t = table(roughness);
        for mu_o in [1.0, 0.7, 0.3, 0.1, 0.05] {
            let single = directional_albedo(mu_o, alpha, |c| {
                d_ggx(c.n_dot_h, alpha) * v_correlated(c.n_dot_v, c.n_dot_l, alpha)
            });
            let multiple = multiscatter_albedo(&t, e(mu_o, roughness), DVec3::ONE).x;
            let total = single + multiple;
            least_single = least_single.min(single);
            if (total - 1.0).abs() > worst.0.abs() {
                worst = (total - 1.0, roughness, mu_o, single);
            }
        }
    }
    println!(
        "furnace: worst 1 {:+.2e} at roughness {}, n·v {} (single scattering alone {:.4})",
        worst.0, worst.1, worst.2, worst.3
    );
    println!("single scattering alone reflects as little as {least_single:.4}");
    assert!(worst.0.abs() < 1e-4, "{worst:?}");
}

#[test]
fn coloured_lobe_keeps_between_single_scattering_and_the_furnace() {
    let f0 = DVec3::new(0.95, 0.6, 0.3);
    let f_avg = f0 + (DVec3::ONE - f0) / 21.0;
    for roughness in [0.2, 0.6, 1.0] {
        let alpha = roughness * roughness;
        let t = table(roughness);
        for mu_o in [1.0, 0.5, 0.1] {
            let single = DVec3::from_array([f0.x, f0.y, f0.z].map(|f| {
                directional_albedo(mu_o, alpha, |c| {
                    d_ggx(c.n_dot_h, alpha)
                        * v_correlated(c.n_dot_v, c.n_dot_l, alpha)
                        * schlick(f, 1.0, c.v_dot_h)
                })
            }));
            let total = single + multiscatter_albedo(&t, e(mu_o, roughness), f_avg);
            assert!(
                total.cmple(DVec3::splat(1.0 + 1e-4)).all() && total.cmpge(single).all(),
                "r {roughness} μ {mu_o}: {single} → {total}"
            );
        }
    }
}
