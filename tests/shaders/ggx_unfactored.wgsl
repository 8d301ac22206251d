// A renderer's GGX distribution as the textbook writes it: (n.h)^2 (a^2 - 1) + 1 cancels
// near the peak when a is small.
const PI: f32 = 3.14159265359;

fn D_GGX(alpha: f32, NoH: f32) -> f32 {
    let a2 = alpha * alpha;
    let d = NoH * NoH * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}
