// A renderer's GGX distribution in the factored form that keeps precision near the peak:
// 1 - (n.h)^2 computed from the half vector's sine, here from n.h itself.
const PI: f32 = 3.14159265359;

fn D_GGX(roughness: f32, NoH: f32) -> f32 {
    let one_minus_noh_squared = (1.0 - NoH) * (1.0 + NoH);
    let a = NoH * roughness;
    let k = roughness / (one_minus_noh_squared + a * a);
    return k * k * (1.0 / PI);
}
