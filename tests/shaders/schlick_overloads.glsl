#version 450
// A web engine's Schlick Fresnel, overloaded by its number of arguments.
float F_Schlick(float f0, float f90, float VoH) {
    return f0 + (f90 - f0) * pow(clamp(1.0 - VoH, 0.0, 1.0), 5.0);
}

float F_Schlick(float f0, float VoH) {
    return F_Schlick(f0, 1.0, VoH);
}
