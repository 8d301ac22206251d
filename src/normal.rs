//! Normal mapping: perturbation of the geometric normal by a tangent-space normal map.
//!
//! Twin: `shaders/normal.wgsl`. The map texel is the stored value in [0, 1]³ (linear, not
//! sRGB); `green` selects the [`GreenConvention`] of its second channel.

use crate::catalogue::declare::catalogue;
use crate::choice::choice;
use crate::real::{Real, Vector2, Vector3};

choice! {
    /// The convention of a normal map's green channel, in the order of the WGSL `green` codes.
    pub enum GreenConvention (past the last: OpenGl) {
        /// +Y up, as glTF 2.0 stores it.
        OpenGl = "opengl",
        /// +Y down.
        DirectX = "directx",
    }
}

#[inline]
fn abs<T: Real>(x: T) -> T {
    x.max(-x)
}

/// The largest magnitude among `v`'s components.
#[inline]
fn largest<T: Real>(v: T::Vec3) -> T {
    abs(v.x()).max(abs(v.y())).max(abs(v.z()))
}

#[inline]
fn positive_finite<T: Real>(x: T) -> bool {
    x > T::ZERO && x.is_finite()
}

/// The tangent-space normal of a texel: 2 · texel − 1, with green negated for DirectX maps.
#[inline]
fn unpack<T: Real>(texel: T::Vec3, green: GreenConvention) -> T::Vec3 {
    let t = texel.saturate();
    let two = T::lit(2.0);
    let y = two * t.y() - T::ONE;
    T::Vec3::new(
        two * t.x() - T::ONE,
        if green == GreenConvention::DirectX {
            -y
        } else {
            y
        },
        two * t.z() - T::ONE,
    )
}

/// `v` at unit length: `v` itself where it is unit within 1e-6 (so that a unit normal comes
/// back bit for bit) or is zero or not finite, else scaled by its largest component first so
/// that no square overflows or underflows, then normalised.
#[inline]
fn unit_or_self<T: Real>(v: T::Vec3) -> T::Vec3 {
    let off = v.dot(v) - T::ONE;
    if off.max(-off) <= T::lit(1e-6) {
        return v;
    }
    let largest = largest::<T>(v);
    if positive_finite(largest) {
        (v / largest).normalize_or(v)
    } else {
        v
    }
}

catalogue! {
    module: Normal;

    /// Perturbs the unit geometric normal `n` by a normal-map texel, with the cotangent frame of
    /// the surface built from screen-space derivatives of position and texture coordinate
    /// [Schüler 2013, "Normal mapping without precomputed tangents"].
    ///
    /// The derivatives are arguments so that compute shaders and the CPU can call it; a fragment
    /// shader feeds it `dpdx`/`dpdy` through `fragment_perturb_normal` in the WGSL. A degenerate
    /// UV mapping (zero determinant of the UV derivatives, or a zero frame) returns `n` made
    /// unit (a frame that overflows, from an `n` far from unit length, too), as does a texel
    /// whose normal has no length. The result has unit length for every finite non-zero `n`.
    #[entry(formula = "normalize(T m.x + B m.y + n m.z), m = 2 texel − 1; T, B the cotangent frame of (dp, duv) scaled by 1/√max(|T|², |B|²)",
            source = "Schüler 2013", tolerance = Tolerance::new(16.0, 1e-5))]
    #[inline]
    pub fn perturb_normal<T: Real>(
        #[Direction] n: T::Vec3,
        #[Derivative] dp_dx: T::Vec3,
        #[Derivative] dp_dy: T::Vec3,
        #[Derivative] duv_dx: T::Vec2,
        #[Derivative] duv_dy: T::Vec2,
        #[Reflectance] texel: T::Vec3,
        #[choice] green: GreenConvention,
    ) -> T::Vec3 {
        // The frame is the same when both position derivatives, or both UV derivatives, are
        // scaled by one factor (it is normalised by a common factor, and only the sign of the
        // determinant matters): each pair is brought to a largest component of 1 first, so
        // that no f32 product of small derivatives underflows.
        let (dp_scale, uv_scale) = (
            largest::<T>(dp_dx).max(largest::<T>(dp_dy)),
            abs(duv_dx.x()).max(abs(duv_dx.y())).max(abs(duv_dy.x()).max(abs(duv_dy.y()))),
        );
        if !positive_finite(dp_scale) || !positive_finite(uv_scale) {
            return unit_or_self::<T>(n);
        }
        let (dp_dx, dp_dy) = (dp_dx / dp_scale, dp_dy / dp_scale);
        let shrink = |v: T::Vec2| T::Vec2::new(v.x() / uv_scale, v.y() / uv_scale);
        let (duv_dx, duv_dy) = (shrink(duv_dx), shrink(duv_dy));
        let det = duv_dx.x() * duv_dy.y() - duv_dx.y() * duv_dy.x();
        if !positive_finite(det.max(-det)) {
            return unit_or_self::<T>(n);
        }
        let dp_dy_perp = dp_dy.cross(n);
        let dp_dx_perp = n.cross(dp_dx);
        let t = dp_dy_perp * duv_dx.x() + dp_dx_perp * duv_dy.x();
        let b = dp_dy_perp * duv_dx.y() + dp_dx_perp * duv_dy.y();
        let scale2 = t.dot(t).max(b.dot(b));
        if !positive_finite(scale2) {
            return unit_or_self::<T>(n);
        }
        // Scale-invariant frame: both axes by the same 1/√max(|T|², |B|²).
        let inv = T::ONE / scale2.sqrt();
        let m = unpack::<T>(texel, green);
        (t * (inv * m.x()) + b * (inv * m.y()) + n * m.z()).normalize_or(unit_or_self::<T>(n))
    }

    /// Perturbs the unit geometric normal `n` with a vertex tangent `tangent` and handedness `w`
    /// (glTF's TANGENT.w: the bitangent is w · (n × t)): the tangent is made orthogonal to n
    /// first (Gram-Schmidt). A tangent parallel to n returns `n` made unit (as does a frame
    /// that overflows, from an `n` far from unit length). The result has unit length for
    /// every finite non-zero `n`.
    /// As the tangent approaches n the frame is ill-conditioned in any precision: the `f32`
    /// error grows as 1/sin∠(t, n).
    #[entry(formula = "normalize(t m.x + w (n × t) m.y + n m.z), t = normalize(tangent − n (n·tangent)), m = 2 texel − 1",
            source = "glTF 2.0 tangent space; Mikkelsen 2008", tolerance = Tolerance::new(16.0, 2e-4))]
    #[inline]
    pub fn perturb_normal_tangent<T: Real>(
        #[Direction] n: T::Vec3,
        #[Derivative] tangent: T::Vec3,
        #[Derivative] w: T,
        #[Reflectance] texel: T::Vec3,
        #[choice] green: GreenConvention,
    ) -> T::Vec3 {
        // The tangent's length does not matter: brought to a largest component of 1 first,
        // a short tangent nearly along n keeps the f32 residual that Gram-Schmidt needs.
        let scale = largest::<T>(tangent);
        if !positive_finite(scale) {
            return unit_or_self::<T>(n);
        }
        let tangent = tangent / scale;
        let t = tangent - n * n.dot(tangent);
        let len2 = t.dot(t);
        if !positive_finite(len2) {
            return unit_or_self::<T>(n);
        }
        let t = t / len2.sqrt();
        let sign = if w < T::ZERO { -T::ONE } else { T::ONE };
        let b = n.cross(t) * sign;
        let m = unpack::<T>(texel, green);
        (t * m.x() + b * m.y() + n * m.z()).normalize_or(unit_or_self::<T>(n))
    }
}
