// A D_GGX that reads a uniform: a check passes arguments only.
layout(set = 0, binding = 0) uniform Params { float scale; };
float D_GGX(float alpha, float n_dot_h) { return alpha * scale; }
