// A renderer's Schlick Fresnel with pow and no clamp of the cosine.
fn F_Schlick(f0: vec3<f32>, VoH: f32) -> vec3<f32> {
    return f0 + (vec3<f32>(1.0) - f0) * pow(1.0 - VoH, 5.0);
}

// The same term, one channel at a time.
fn F_Schlick_scalar(f0: f32, f90: f32, VoH: f32) -> f32 {
    return f0 + (f90 - f0) * pow(1.0 - VoH, 5.0);
}
