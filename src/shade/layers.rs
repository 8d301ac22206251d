//! The extensions' layers of the pipeline, each a small function: the dielectric's
//! reflectance (KHR_materials_specular, KHR_materials_ior), the iridescent Fresnel, the
//! anisotropic frame and lobe, the base's BRDF, the sheen over it, the coat over everything,
//! the light a thin wall lets through, and the split sum with the dielectric and the metal
//! taken apart. `shade_light` and `shade_indirect` (in `shade`) stack them.

use crate::anisotropy::{
    anisotropic_alphas, d_ggx_anisotropic, v_smith_ggx_correlated_anisotropic,
};
use crate::brdf::{
    cook_torrance_dv, diffuse_lambert, fresnel_schlick, fresnel_schlick_roughness,
    metallic_fresnel, MIN_SHADE_N_DOT_V, MIN_SHADE_ROUGHNESS,
};
use crate::clearcoat::{clearcoat_layer, CLEARCOAT_F0};
use crate::ibl::{multiscatter_ibl, radiance};
use crate::iridescence::fresnel_iridescence;
use crate::light::Incidence;
use crate::material::MaterialSurface;
use crate::real::{Alpha, Real, Roughness, Vector2, Vector3};
use crate::sheen::sheen_albedo_scaling;
use crate::transmission::{specular_transmission_thin, volume_attenuation};

use super::{IndirectLight, Scattering};

/// The dielectric's f0 and f90 (KHR_materials_specular): f0_dielectric · specular and
/// specular; 0.04 and 1 in the core model.
#[inline]
fn dielectric_reflectance<T: Real>(surface: &MaterialSurface<T>) -> (T::Vec3, T) {
    let weight = surface.specular.saturate();
    (surface.f0_dielectric.saturate() * weight, weight)
}

/// f0 = mix(f0_d, albedo, metallic), as two non-negative terms (as in
/// [`brdf_metallic_roughness`](crate::brdf::brdf_metallic_roughness)).
#[inline]
pub(super) fn base_reflectance<T: Real>(surface: &MaterialSurface<T>) -> T::Vec3 {
    let m = surface.metallic.saturate();
    let (f0, _) = dielectric_reflectance(surface);
    f0 * (T::ONE - m) + surface.albedo.saturate() * m
}

/// The largest channel.
#[inline]
fn largest<T: Real>(c: T::Vec3) -> T {
    c.x().max(c.y()).max(c.z())
}

/// KHR_materials_iridescence's Fresnel of the metallic mix at cosine c: the film over the
/// dielectric (its f0 before the specular strength, the result weighted by it) and over the
/// metal (f0 = albedo), mixed by metallic; each evaluated only where its weight is not 0.
#[inline]
fn iridescent_fresnel<T: Real>(surface: &MaterialSurface<T>, c: T) -> T::Vec3 {
    let m = surface.metallic.saturate();
    let film = |base: T::Vec3| {
        fresnel_iridescence::<T>(
            c,
            T::ONE,
            surface.iridescence_ior,
            surface.iridescence_thickness,
            base,
        )
    };
    let mut f = T::Vec3::splat(T::ZERO);
    if m < T::ONE {
        f = film(surface.f0_dielectric.saturate()) * (surface.specular.saturate() * (T::ONE - m));
    }
    if m > T::ZERO {
        f = f + film(surface.albedo.saturate()) * m;
    }
    f
}

/// The anisotropy's world-space tangent and bitangent: the surface's tangent made
/// orthogonal to n (Gram-Schmidt), turned to the anisotropy direction; `None` where the
/// surface has no tangent off the normal.
#[inline]
pub(super) fn anisotropy_frame<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
) -> Option<(T::Vec3, T::Vec3)> {
    let t = surface.tangent - n * n.dot(surface.tangent);
    let len2 = t.dot(t);
    if !(len2 > T::lit(1e-12) && len2.is_finite()) {
        return None;
    }
    let t = t / len2.sqrt();
    let b = n.cross(t);
    let d = surface.anisotropy_direction;
    let along = t * d.x() + b * d.y();
    Some((along, n.cross(along)))
}

/// D · V of the base lobe: the core model's Cook-Torrance term, or with anisotropy the
/// anisotropic GGX distribution and its height-correlated visibility [Heitz 2014] at
/// KHR_materials_anisotropy's (α_t, α_b).
#[inline]
fn base_dv<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    l: T::Vec3,
    h: T::Vec3,
) -> T {
    let (n_dot_v, n_dot_l, n_dot_h) = (n.dot(v), n.dot(l), n.dot(h).saturate());
    if surface.anisotropy > T::ZERO {
        if let Some((t, b)) = anisotropy_frame(surface, n) {
            let r = surface
                .roughness
                .clamp_to(T::lit(MIN_SHADE_ROUGHNESS), T::ONE);
            let alphas = anisotropic_alphas::<T>(Roughness(r), surface.anisotropy);
            let (at, ab) = (Alpha(alphas.x()), Alpha(alphas.y()));
            let nv = n_dot_v.clamp_to(T::lit(MIN_SHADE_N_DOT_V), T::ONE);
            return d_ggx_anisotropic(n_dot_h, t.dot(h), b.dot(h), at, ab)
                * v_smith_ggx_correlated_anisotropic(
                    nv,
                    n_dot_l,
                    t.dot(v),
                    b.dot(v),
                    t.dot(l),
                    b.dot(l),
                    at,
                    ab,
                );
        }
    }
    cook_torrance_dv(n_dot_v, n_dot_l, n_dot_h, Roughness(surface.roughness))
}

/// The base's BRDF for light from l (n·l > 0), half vector h: kd · albedo/π + F · D · V,
/// F and kd those of [`metallic_fresnel`] with the dielectric's f0 and f90, F mixed towards
/// the iridescent Fresnel by the iridescence strength (kd = (1 − F)(1 − m) then), and kd
/// scaled by 1 − transmission. With every extension absent it is
/// [`brdf_metallic_roughness`](crate::brdf::brdf_metallic_roughness), bit for bit.
#[inline]
pub(super) fn base_brdf<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    l: T::Vec3,
    h: T::Vec3,
) -> T::Vec3 {
    let albedo = surface.albedo.saturate();
    let (f0, f90) = dielectric_reflectance(surface);
    let v_dot_h = v.dot(h).saturate();
    let (mut f, mut kd) = metallic_fresnel::<T>(albedo, surface.metallic, f0, f90, v_dot_h);
    if surface.iridescence > T::ZERO {
        let i = surface.iridescence.saturate();
        f = f * (T::ONE - i) + iridescent_fresnel(surface, v_dot_h) * i;
        let one = T::Vec3::splat(T::ONE);
        kd = (one - f).map(|x| x.max(T::ZERO)) * (T::ONE - surface.metallic.saturate());
    }
    if surface.transmission > T::ZERO {
        kd = kd * (T::ONE - surface.transmission.saturate());
    }
    kd * diffuse_lambert::<T>(albedo) + f * base_dv(surface, n, v, l, h)
}

/// The sheen (KHR_materials_sheen) over `below`: the Charlie lobe's radiance `lobe` plus
/// `below` scaled by [`sheen_albedo_scaling`] of E(n·v) and E(n·l); `below` itself where
/// the sheen colour is black.
#[inline]
pub(super) fn over_sheen<T: Real>(
    surface: &MaterialSurface<T>,
    below: T::Vec3,
    lobe: T::Vec3,
    albedo_v: T,
    albedo_l: T,
) -> T::Vec3 {
    if has_sheen(surface) {
        lobe + below * sheen_albedo_scaling::<T>(surface.sheen_color, albedo_v, albedo_l)
    } else {
        below
    }
}

/// Whether the sheen colour is not black (NaN reads as black, as `saturate` reads it).
#[inline]
pub(crate) fn has_sheen<T: Real>(surface: &MaterialSurface<T>) -> bool {
    largest::<T>(surface.sheen_color) > T::ZERO
}

/// The coat's unit normal: the surface's, or n where it has none.
#[inline]
pub(super) fn coat_normal<T: Real>(surface: &MaterialSurface<T>, n: T::Vec3) -> T::Vec3 {
    surface.clearcoat_normal.normalize_or(n)
}

/// F_c(n_c·v), the coat's Fresnel at its normal: the share of the light it takes from the
/// layers beneath in direct light, as the Khronos sample implementation layers it.
#[inline]
pub(super) fn coat_fresnel<T: Real>(surface: &MaterialSurface<T>, n: T::Vec3, v: T::Vec3) -> T {
    let n_c = coat_normal(surface, n);
    fresnel_schlick::<T>(T::Vec3::splat(T::lit(CLEARCOAT_F0)), n_c.dot(v)).x()
}

/// The clear coat (KHR_materials_clearcoat) over `below`: below (1 − c E) + c · `coat`
/// ([`clearcoat_layer`]), E the share of light the coat takes; `below` itself where the
/// coat's strength is 0.
#[inline]
pub(super) fn under_coat<T: Real>(
    surface: &MaterialSurface<T>,
    below: T::Vec3,
    coat: T::Vec3,
    share: T,
) -> T::Vec3 {
    if surface.clearcoat > T::ZERO {
        clearcoat_layer::<T>(below, T::ZERO, surface.clearcoat, share)
            + coat * surface.clearcoat.saturate()
    } else {
        below
    }
}

/// Light from below the surface (n·l < 0) that KHR_materials_transmission lets through a
/// thin wall: [`specular_transmission_thin`] with l mirrored to the viewer's side, times
/// transmission (1 − metallic), E |n·l| and the volume's [`volume_attenuation`] over its
/// thickness; then the sheen's scaling (with E(n·v) for both cosines, the light leaving on
/// the viewer's side) and the coat's.
#[inline]
pub(super) fn transmitted_light<T: Real>(
    surface: &MaterialSurface<T>,
    n: T::Vec3,
    v: T::Vec3,
    incidence: &Incidence<T>,
    sheen_e: T::Vec2,
) -> T::Vec3 {
    let l = incidence.l;
    let n_dot_l = -n.dot(l);
    let mirrored = l + n * (T::lit(2.0) * n_dot_l);
    let h = (v + mirrored).normalize_or(n);
    let (f0, _) = dielectric_reflectance(surface);
    let lobe = specular_transmission_thin::<T>(
        surface.albedo,
        f0,
        n.dot(v),
        n_dot_l,
        n.dot(h).saturate(),
        v.dot(h).saturate(),
        Roughness(surface.roughness),
        surface.ior,
    );
    let share = surface.transmission.saturate() * (T::ONE - surface.metallic.saturate());
    let through = volume_attenuation::<T>(
        surface.attenuation_color,
        surface.attenuation_distance,
        surface.thickness,
    );
    let light = lobe * through * incidence.radiance * (share * n_dot_l.min(T::ONE));
    let zero = T::Vec3::splat(T::ZERO);
    let sheened = over_sheen(surface, light, zero, sheen_e.x(), sheen_e.x());
    under_coat(surface, sheened, zero, coat_fresnel(surface, n, v))
}

/// The split sum's energy E, what multiplies the prefiltered radiance, and the F that the
/// diffuse gives up, for a lobe of f0: the multiple-scattering E of [`multiscatter_ibl`]
/// (F = E), or single scattering's F_r · scale + bias (F = F_r, roughness-aware).
#[inline]
pub(super) fn split_sum<T: Real>(
    f0: T::Vec3,
    n_dot_v: T,
    roughness: Roughness<T>,
    dfg: T::Vec2,
    scattering: Scattering,
) -> (T::Vec3, T::Vec3) {
    if scattering == Scattering::Multiple {
        let e = multiscatter_ibl::<T>(f0, dfg);
        (e, e)
    } else {
        let f = fresnel_schlick_roughness::<T>(f0, n_dot_v, roughness);
        (
            f * dfg.x().saturate() + T::Vec3::splat(dfg.y().saturate()),
            f,
        )
    }
}

/// The dielectric and the metal taken apart, for a specular strength below 1 (f90 < 1,
/// which the split sum's tables do not carry) or iridescence: E = w E_d (1 − m) + E_m m,
/// the diffuse weighted by (1 − w F_d)(1 − m), each E mixed towards the film's
/// F_irid(n·v) · (scale + bias) by the iridescence strength.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn split_lobes<T: Real>(
    surface: &MaterialSurface<T>,
    n_dot_v: T,
    roughness: Roughness<T>,
    indirect: &IndirectLight<T>,
    diffuse: T::Vec3,
    scattering: Scattering,
) -> T::Vec3 {
    let m = surface.metallic.saturate();
    let w = surface.specular.saturate();
    let (mut e_d, mut f_d) = split_sum(
        surface.f0_dielectric.saturate(),
        n_dot_v,
        roughness,
        indirect.dfg,
        scattering,
    );
    let (mut e_m, _) = split_sum(
        surface.albedo.saturate(),
        n_dot_v,
        roughness,
        indirect.dfg,
        scattering,
    );
    if surface.iridescence > T::ZERO {
        let i = surface.iridescence.saturate();
        let albedo = (indirect.dfg.x().saturate() + indirect.dfg.y().saturate()).saturate();
        let film = |base: T::Vec3| {
            fresnel_iridescence::<T>(
                n_dot_v,
                T::ONE,
                surface.iridescence_ior,
                surface.iridescence_thickness,
                base,
            ) * albedo
        };
        let film_d = film(surface.f0_dielectric.saturate());
        e_d = e_d * (T::ONE - i) + film_d * i;
        f_d = f_d * (T::ONE - i) + film_d * i;
        e_m = e_m * (T::ONE - i) + film(surface.albedo.saturate()) * i;
    }
    let one = T::Vec3::splat(T::ONE);
    let e = e_d * (w * (T::ONE - m)) + e_m * m;
    radiance::<T>(indirect.prefiltered) * e
        + diffuse * (one - f_d * w).map(|x| x.max(T::ZERO)) * (T::ONE - m)
}
