//! Property-test your own BRDF: the white furnace, reciprocity and finiteness of a Rust
//! closure, `cargo run --release --example prove_my_brdf`. tests/readme.rs keeps the README's
//! copy of it true, and tests/testing.rs runs it.

use std::f64::consts::PI;

use glam::DVec3;
use refshade::testing::{furnace, reciprocity, values, Check, Geometry};

/// Burley's diffuse [Burley 2012] with roughness 0.5 and albedo 0.8; `slip` is a classic
/// transcription error: the retro-reflection factor S(n·l) twice instead of S(n·l) S(n·v).
fn burley(slip: bool) -> impl Fn(DVec3, DVec3) -> DVec3 {
    move |v, l| {
        let g = Geometry::local(v, l);
        let f90 = 0.5 + 2.0 * 0.5 * g.v_dot_h * g.v_dot_h;
        let s = |c: f64| 1.0 + (f90 - 1.0) * (1.0 - c.clamp(0.0, 1.0)).powi(5);
        let second = if slip { g.n_dot_l } else { g.n_dot_v };
        DVec3::splat(0.8 / PI) * s(g.n_dot_l) * s(second)
    }
}

pub fn main() {
    // README:start
    let broken = reciprocity(burley(true));
    println!("{broken}");
    assert!(!broken.pass());
    // Fixed: S(n·l) S(n·v). Each check has an assert form for tests, which panics with its report.
    let fixed = burley(false);
    println!("{}", reciprocity(&fixed));
    println!("{}", furnace(&fixed));
    reciprocity(&fixed).assert();
    furnace(&fixed).assert();
    values(&fixed).assert();
    // README:end
}
