// A D_GGX that never returns: its loop has no break.
fn D_GGX(alpha: f32, n_dot_h: f32) -> f32 {
    var x = alpha;
    loop { x = x + 1.0; }
    return x;
}
