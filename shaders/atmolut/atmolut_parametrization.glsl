// atmolut_parametrization.glsl: the tables' texture coordinates (docs/parametrizations.md).
// Texel-index positions p in [0, n - 1] become texture coordinates (p + 0.5) / n.

// ---- The optical-depth table over (r, mu) for rays to the top: x_r = rho / H, and along mu the
// distance d to the top between d_min = R_t - r and d_max = rho + H.
// The texel-index position along mu, from the ray's distance d to the top.
float atmo_od_mu_position(float h, float rho, float d) {
  float d_min = atmo.thickness - h;
  float d_max = rho + atmo.shell_h;
  float last = float(atmo.od_mu - 1);
  float per_metre = d_max > d_min ? last / (d_max - d_min) : 0.0f;
  return clamp((d - d_min) * per_metre, 0.0f, last);
}
// The texture coordinate along r (the texel-centre rule over x_r in [0, 1]).
float atmo_od_v(float rho) {
  float n = float(atmo.od_r);
  return 0.5f / n + clamp(rho / atmo.shell_h, 0.0f, 1.0f) * (1.0f - 1.0f / n);
}

// ---- The 4D table (parametrization "atmolut-scattering-v1").
// The factor its radiance is divided by: 1 - exp(-d / l), l = (R_t - R_g) / 8; the series below
// x = 1/4 (where exp would cancel).
float atmo_ray_length_factor(float d) {
  float x = max(d, 0.0f) * 8.0f / atmo.thickness;
  if (x < 0.25f) {
    return x * (1.0f - x * 0.5f * (1.0f - x * (1.0f / 3.0f) * (1.0f - x * 0.25f * (1.0f - x * 0.2f *
           (1.0f - x * (1.0f / 6.0f) * (1.0f - x * (1.0f / 7.0f)))))));
  }
  return 1.0f - exp(-min(x, 100.0f));
}
// r: texel-index position from rho over the table's radii.
float atmo_scattering_r_position(AtmoTable4D t, float rho) {
  float x = t.rho_max > t.rho_min ? clamp((rho - t.rho_min) / (t.rho_max - t.rho_min), 0.0f, 1.0f) : 0.0f;
  return x * float(t.r - 1);
}
// mu: texel-index position from the ray's distance d to the boundary it reaches. Rays to the
// ground use the lower half [0, n/2 - 1] (n/2 - 1 straight down), rays to the top the upper half
// [n/2, n - 1] (n/2 straight up), each by the square root of the distance's place in its range.
float atmo_scattering_mu_position(AtmoTable4D t, float h, float rho, float d, bool ray_hits_ground) {
  float half_last = float(t.mu / 2 - 1);
  if (ray_hits_ground) {
    float d_min = h;
    float d_max = rho;
    float x = d_max > d_min ? clamp((d - d_min) / (d_max - d_min), 0.0f, 1.0f) : 0.0f;
    return half_last * (1.0f - sqrt(x));
  }
  float d_min = atmo.thickness - h;
  float d_max = rho + atmo.shell_h;
  float x = d_max > d_min ? clamp((d - d_min) / (d_max - d_min), 0.0f, 1.0f) : 0.0f;
  return float(t.mu / 2) + half_last * sqrt(x);
}
// mu_s: Bruneton 2017's, x = max(1 - a / A, 0) / (1 + a) with a the distance from the ground to
// the top towards the sun, relative.
float atmo_scattering_mu_s_position(AtmoTable4D t, float mu_s) {
  float d = atmo_distance_to_top(atmo.bottom_radius, 0.0f, atmo_clamp_cosine(mu_s));
  float a = (d - t.mu_s_d_min) * t.mu_s_per_metre;
  float x = clamp(max(1.0f - a * t.mu_s_per_a_min, 0.0f) / (1.0f + a), 0.0f, 1.0f);
  return x * float(t.mu_s - 1);
}
// nu: the view's azimuth about the zenith relative to the sun, x = (1 - cos phi) / 2.
float atmo_scattering_nu_position(AtmoTable4D t, float mu, float mu_s, float nu) {
  mu = atmo_clamp_cosine(mu);
  mu_s = atmo_clamp_cosine(mu_s);
  float s = sqrt(max((1.0f - mu * mu) * (1.0f - mu_s * mu_s), 0.0f));
  float x = 0.0f;
  if (s > 1.0e-12f) x = 0.5f * (1.0f - clamp((nu - mu * mu_s) / s, -1.0f, 1.0f));
  return x * float(t.nu - 1);
}

// ---- The 2D tables over (r, mu_s): x_r = rho / H; x_mu_s affine in s = mu_s / (1 + |mu_s|).
float atmo_sun_angle_x(AtmoTable2D t, float mu_s) {
  mu_s = atmo_clamp_cosine(mu_s);
  return (mu_s / (1.0f + abs(mu_s)) - t.s_min) * t.per_s;  // unclamped: < 0 below mu_s_min
}
float atmo_sun_angle_r_position(AtmoTable2D t, float rho) {
  return clamp(rho / atmo.shell_h, 0.0f, 1.0f) * float(t.r - 1);
}
