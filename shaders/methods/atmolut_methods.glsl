// atmolut_methods.glsl: the per-pixel methods the LUTs are measured against, for the viewer's
// method switch and the GL benchmarks; not part of what an engine links (docs/shaders.md
// section 9). After the shared library files, in the shared subset (section 5). Single
// scattering, the point sun with the planet's shadow, Rayleigh and Mie: the C++ twins are
// seed_single_scattering and raymarch_single_scattering (methods.h) on a set without ozone.

// The seed paper's Algorithms 1 and 2 (its defaults): 30 midpoint samples along the view, each
// with a fresh 20-point march of the densities towards the sun and another back to the camera.
const int ATMO_SEED_IN_SCATTER = 30;
const int ATMO_SEED_OPTICAL_DEPTH = 20;
// The ray-march: 64 midpoint samples, every transmittance from the optical-depth table.
const int ATMO_RAYMARCH_SAMPLES = 64;

// Rayleigh's and Mie's densities at altitude h (0 where not modelled).
vec2 atmo_method_densities(float h) {
  return vec2(atmo.has_rayleigh != 0 ? atmo_density(atmo.rayleigh_density_kind, atmo.rayleigh_density, h) : 0.0f,
              atmo.has_mie != 0 ? atmo_density(atmo.mie_density_kind, atmo.mie_density, h) : 0.0f);
}
// Their optical depth from the midpoint columns: the optical-depth table's channels come in
// component order, Rayleigh's first where it is modelled.
vec3 atmo_method_optical_depth(vec2 columns) {
  vec3 tau = atmo.has_rayleigh != 0 ? atmo.channel_extinction[0] * columns.x : vec3(0.0f);
  if (atmo.has_mie != 0) tau += atmo.channel_extinction[atmo.has_rayleigh != 0 ? 1 : 0] * columns.y;
  return tau;
}
// Midpoint columns over the first d metres of the ray (r, h, mu).
vec2 atmo_seed_columns(float r, float h, float mu, float d) {
  vec2 column = vec2(0.0f);
  for (int j = 0; j < ATMO_SEED_OPTICAL_DEPTH; ++j) {
    AtmoPoint q = atmo_point_at(r, h, mu, (float(j) + 0.5f) * d / float(ATMO_SEED_OPTICAL_DEPTH));
    column += atmo_method_densities(q.h);
  }
  return column * (d / float(ATMO_SEED_OPTICAL_DEPTH));
}
// The scattering coefficient times the phase functions at density `rho`.
vec3 atmo_method_scattering(vec2 rho, float nu) {
  return atmo.rayleigh_scattering * (rho.x * atmo_rayleigh_phase(nu)) +
         atmo.mie_scattering * (rho.y * atmo_phase(atmo.mie_phase_kind, atmo.mie_g, nu));
}

vec3 atmo_seed_segment(AtmoSegment seg, OUT(vec3) transmittance) {
  transmittance = vec3(1.0f);
  if (!seg.in_air) return vec3(0.0f);
  float dt = seg.air_m / float(ATMO_SEED_IN_SCATTER);
  vec3 sum = vec3(0.0f);
  for (int i = 0; i < ATMO_SEED_IN_SCATTER; ++i) {
    float t = (float(i) + 0.5f) * dt;
    AtmoPoint p = atmo_clamp_point(atmo_point_at(seg.r, seg.h, seg.mu, t));
    float mu_s_t = atmo_mu_s_at(seg.r, seg.mu_s, seg.nu, t, p.r);
    if (atmo_ray_hits_ground(p.r, p.h, mu_s_t)) continue;
    vec2 path = atmo_seed_columns(p.r, p.h, mu_s_t, atmo_distance_to_top(p.r, p.h, mu_s_t)) +
                atmo_seed_columns(seg.r, seg.h, seg.mu, t);
    sum += atmo_method_scattering(atmo_method_densities(p.h), seg.nu) * exp(-atmo_method_optical_depth(path));
  }
  transmittance = exp(-atmo_method_optical_depth(atmo_seed_columns(seg.r, seg.h, seg.mu, seg.air_m)));
  return sum * dt * atmo.solar_irradiance;
}

vec3 atmo_raymarch_segment(AtmoSegment seg, OUT(vec3) transmittance) {
  transmittance = vec3(1.0f);
  if (!seg.in_air) return vec3(0.0f);
  float dt = seg.air_m / float(ATMO_RAYMARCH_SAMPLES);
  vec4 start = atmo_od_ray_start(seg.r, seg.h, seg.mu, seg.ray_hits_ground);
  vec3 sum = vec3(0.0f);
  for (int i = 0; i < ATMO_RAYMARCH_SAMPLES; ++i) {
    float t = (float(i) + 0.5f) * dt;
    AtmoPoint p = atmo_clamp_point(atmo_point_at(seg.r, seg.h, seg.mu, t));
    float mu_s_t = atmo_mu_s_at(seg.r, seg.mu_s, seg.nu, t, p.r);
    if (atmo_ray_hits_ground(p.r, p.h, mu_s_t)) continue;
    vec3 to_sun = atmo_transmittance_of(atmo_od_columns_to_top(p.r, p.h, mu_s_t));
    vec3 to_camera = atmo_transmittance_of(atmo_od_columns_along(start, seg.r, seg.h, seg.mu, t, seg.ray_hits_ground));
    sum += atmo_method_scattering(atmo_method_densities(p.h), seg.nu) * to_sun * to_camera;
  }
  transmittance = atmo_transmittance_of(atmo_od_columns_along(start, seg.r, seg.h, seg.mu, seg.air_m, seg.ray_hits_ground));
  return sum * dt * atmo.solar_irradiance;
}
