// atmolut_tables.glsl: the phase functions and the table lookups. Every table holds logs (of
// columns, of light) and is blended by the sampler, bilinearly or trilinearly, in log space; a
// 4D table's fourth axis (nu) is blended here from two fetches. textureLod(.., 0) throughout:
// the lookups run in non-uniform control flow, where implicit derivatives are undefined.

// ---- Phase functions, per steradian; nu = cos(scattering angle).
float atmo_rayleigh_phase(float nu) { return 3.0f / (16.0f * ATMO_PI) * (1.0f + nu * nu); }
float atmo_phase(int kind, float g, float nu) {
  if (kind == 0) return atmo_rayleigh_phase(nu);
  if (kind == 3) return 0.0f;
  float g2 = g * g;
  float denom = max(1.0f + g2 - 2.0f * g * nu, 1.0e-30f);
  if (kind == 1) return 3.0f / (8.0f * ATMO_PI) * (1.0f - g2) * (1.0f + nu * nu) / ((2.0f + g2) * denom * sqrt(denom));
  return (1.0f - g2) / (4.0f * ATMO_PI * denom * sqrt(denom));
}
float atmo_mie_phase(float nu) { return atmo_phase(atmo.mie_phase_kind, atmo.mie_g, nu); }
// K(nu) = int P_mie(w . v) P_mie(w . s) dw, tabulated at 1025 points in sin(theta / 2).
float atmo_mie_by_mie(float nu) {
  if (!ATMO_HAS_MIE_MIE_KERNEL) return 0.0f;
  float x = clamp(sqrt(max(0.0f, 0.5f * (1.0f - nu))), 0.0f, 1.0f) * 1024.0f;
  return textureLod(atmo_mie_mie_kernel, vec2((x + 0.5f) / 1025.0f, 0.5f), 0.0f).x;
}

// ---- The optical-depth table: column densities to the top of each channel's component.
struct AtmoOdRow {
  float r, h, rho, v;  // a radius clamped to the shell, its altitude, rho, and the r coordinate
};
AtmoOdRow atmo_od_row(float r, float h) {
  AtmoPoint p;
  p.r = r;
  p.h = h;
  p = atmo_clamp_point(p);
  AtmoOdRow row;
  row.r = p.r;
  row.h = p.h;
  row.rho = atmo_rho(p.h);
  row.v = atmo_od_v(row.rho);
  return row;
}
// Columns at a texel-index position along mu: the sampler's bilinear blend of the logs (layer
// 0), except in a channel where a corner's column is 0 (its log ATMO_LOG_ZERO, which pulls the
// blend below -1e20): there the blend of the columns themselves (layer 1), as the library does.
// Two fetches and a select: a branch to four texelFetch instead costs its fetches on a SIMD
// software rasteriser, which runs both sides.
vec4 atmo_od_columns_at(AtmoOdRow row, float position) {
  vec2 uv = vec2((position + 0.5f) / float(atmo.od_mu), row.v);
  vec4 logs = textureLod(atmo_optical_depth, vec3(uv.x, uv.y, 0.0f), 0.0f);
  vec4 linear = textureLod(atmo_optical_depth, vec3(uv.x, uv.y, 1.0f), 0.0f);
  vec4 log_blend = exp(logs);
  vec4 columns;
  columns.x = logs.x < -1.0e20f ? linear.x : log_blend.x;
  columns.y = logs.y < -1.0e20f ? linear.y : log_blend.y;
  columns.z = logs.z < -1.0e20f ? linear.z : log_blend.z;
  columns.w = logs.w < -1.0e20f ? linear.w : log_blend.w;
  return columns;
}
vec4 atmo_od_columns_to_top_at_distance(AtmoOdRow row, float d) {
  return atmo_od_columns_at(row, atmo_od_mu_position(row.h, row.rho, d));
}
vec4 atmo_od_columns_to_top(float r, float h, float mu) {
  AtmoOdRow row = atmo_od_row(r, h);
  return atmo_od_columns_to_top_at_distance(row, atmo_distance_to_top(row.r, row.h, atmo_clamp_cosine(mu)));
}
// exp(-sum of extinction times column) over the table's channels.
vec3 atmo_transmittance_of(vec4 columns) {
  vec3 tau = vec3(0.0f);
  for (int k = 0; k < 4; ++k) {
    if (k < atmo.od_channels) tau += atmo.channel_extinction[k] * min(columns[k], 1.0e30f);
  }
  return exp(-min(tau, vec3(1.0e4f)));
}
// The columns of a ray's start (looked up reversed for a ray to the ground, so both ends of any
// segment are rays to the top), and of its first d metres given them.
vec4 atmo_od_ray_start(float r, float h, float mu, bool ray_hits_ground) {
  return atmo_od_columns_to_top(r, h, ray_hits_ground ? -mu : mu);
}
vec4 atmo_od_columns_along(vec4 start, float r, float h, float mu, float d, bool ray_hits_ground) {
  AtmoPoint p = atmo_clamp_point(atmo_point_at(r, h, mu, d));
  float mu_d = atmo_mu_at(r, mu, d, p.r);
  vec4 c = ray_hits_ground ? atmo_od_columns_to_top(p.r, p.h, -mu_d) - start
                           : start - atmo_od_columns_to_top(p.r, p.h, mu_d);
  return max(c, vec4(0.0f));
}

// ---- The 4D tables.
// A ray's place in a table: its mu clamped to its half of the mu axis at the horizon, its
// distance d to the boundary it reaches, and its texel-index positions along r and mu.
struct AtmoTableRay {
  float mu, d, r_position, mu_position, factor;
};
// distance: the ray's length from (r, h) where the caller has it (< 0: taken here). A camera
// outside the table's radii is looked up at the nearest one, with that radius's geometry.
AtmoTableRay atmo_table_ray(AtmoTable4D t, float r, float h, float mu, bool ray_hits_ground, float distance) {
  float h_c = clamp(h, t.altitude_min, t.altitude_max);
  float r_c = h_c == h ? r : atmo.bottom_radius + h_c;
  float rho = atmo_rho(h_c);
  float mu_h = atmo_horizon_mu(r_c, rho);
  bool inside_half = mu >= -1.0f && mu <= 1.0f && (ray_hits_ground ? mu <= mu_h : mu >= mu_h);
  AtmoTableRay ray;
  if (distance >= 0.0f && inside_half && h_c == h) {
    ray.mu = mu;
    ray.d = distance;
  } else {
    ray.mu = ray_hits_ground ? min(atmo_clamp_cosine(mu), mu_h) : max(atmo_clamp_cosine(mu), mu_h);
    ray.d = atmo_distance_to_boundary(r_c, h_c, ray.mu, ray_hits_ground);
  }
  int half_mu = t.mu / 2;
  float p = atmo_scattering_mu_position(t, h_c, rho, ray.d, ray_hits_ground);
  ray.mu_position = ray_hits_ground ? clamp(p, 0.0f, float(half_mu - 1)) : clamp(p, float(half_mu), float(t.mu - 1));
  ray.r_position = atmo_scattering_r_position(t, rho);
  ray.factor = t.normalized != 0 ? atmo_ray_length_factor(ray.d) : 1.0f;
  return ray;
}
#ifdef ATMO_MANUAL_FILTER
// The sampler's trilinear blend by hand from 8 texelFetch (GL's LINEAR rule, clamp to edge), in
// full float weights: what a driver whose filter weights are coarse (8 bits on many GPUs) can use
// instead, at 8 fetches for one (docs/shaders.md, section 7, for both costs and errors).
vec4 atmo_texture_3d(sampler3D s, vec3 uvw) {
  ivec3 size = textureSize(s, 0);
  vec3 x = uvw * vec3(size) - vec3(0.5f);
  vec3 f = floor(x);
  vec3 w = x - f;
  ivec3 i0 = clamp(ivec3(f), ivec3(0), size - ivec3(1));
  ivec3 i1 = clamp(ivec3(f) + ivec3(1), ivec3(0), size - ivec3(1));
  vec4 c00 = mix(texelFetch(s, ivec3(i0.x, i0.y, i0.z), 0), texelFetch(s, ivec3(i1.x, i0.y, i0.z), 0), w.x);
  vec4 c10 = mix(texelFetch(s, ivec3(i0.x, i1.y, i0.z), 0), texelFetch(s, ivec3(i1.x, i1.y, i0.z), 0), w.x);
  vec4 c01 = mix(texelFetch(s, ivec3(i0.x, i0.y, i1.z), 0), texelFetch(s, ivec3(i1.x, i0.y, i1.z), 0), w.x);
  vec4 c11 = mix(texelFetch(s, ivec3(i0.x, i1.y, i1.z), 0), texelFetch(s, ivec3(i1.x, i1.y, i1.z), 0), w.x);
  return mix(mix(c00, c10, w.y), mix(c01, c11, w.y), w.z);
}
#else
vec4 atmo_texture_3d(sampler3D s, vec3 uvw) { return textureLod(s, uvw, 0.0f); }
#endif
// Texture k (0 to 2) of table `which` (0 scattering, 1 multiple) at uvw.
vec4 atmo_fetch_4d(int which, int k, vec3 uvw) {
  if (which == 0) {
    if (k == 0) return atmo_texture_3d(atmo_scattering0, uvw);
    if (k == 1) return atmo_texture_3d(atmo_scattering1, uvw);
    return atmo_texture_3d(atmo_scattering2, uvw);
  }
  if (k == 0) return atmo_texture_3d(atmo_multiple0, uvw);
  if (k == 1) return atmo_texture_3d(atmo_multiple1, uvw);
  return atmo_texture_3d(atmo_multiple2, uvw);
}
// The weight of quantity q for a view at nu: its phase function for single scattering, 1 or the
// Mie-by-Mie kernel for the orders.
float atmo_quantity_weight(int q, float nu, bool single, bool multiple) {
  if (q == 0) return single ? atmo_rayleigh_phase(nu) : 0.0f;
  if (q == 1) return single ? atmo_mie_phase(nu) : 0.0f;
  if (q == 2) return multiple ? 1.0f : 0.0f;
  if (q == 3) return multiple ? atmo_mie_by_mie(nu) : 0.0f;
  return 0.0f;
}
// Quantity `kind`'s light added: order 1's Mie light phase-free to mie (the caller applies the
// phase), any other with its weight to light.
void atmo_add_quantity(int kind, vec3 value, float nu, bool single, bool multiple, INOUT(vec3) light, INOUT(vec3) mie) {
  if (kind == 1) {
    if (single) mie += value;
  } else {
    light += atmo_quantity_weight(kind, nu, single, multiple) * value;
  }
}
// The table's light for a view (unit solar irradiance): its quantities blended in log space, each
// times its weight, times the ray-length factor; order 1's Mie light apart, phase-free, in mie.
vec3 atmo_table_light(AtmoTable4D t, int which, AtmoTableRay ray, float mu_s, float nu, bool single, bool multiple,
                      OUT(vec3) mie) {
  float s = atmo_scattering_mu_s_position(t, mu_s);
  float n = atmo_scattering_nu_position(t, ray.mu, mu_s, nu);
  int n0 = min(int(floor(n)), t.nu - 1);
  int n1 = min(n0 + 1, t.nu - 1);
  float fn = n - float(n0);
  float width = float(t.nu * t.mu_s);
  float y = (ray.mu_position + 0.5f) / float(t.mu);
  float z = (ray.r_position + 0.5f) / float(t.r);
  vec3 uvw0 = vec3((float(n0 * t.mu_s) + s + 0.5f) / width, y, z);
  vec3 uvw1 = vec3((float(n1 * t.mu_s) + s + 0.5f) / width, y, z);
  vec4 v[3];
  int textures = (3 * t.quantities + 3) / 4;
  for (int k = 0; k < 3; ++k) {
    v[k] = vec4(0.0f);
    if (k < textures) {
      vec4 logs = atmo_fetch_4d(which, k, uvw0);
      if (fn > 0.0f) logs = mix(logs, atmo_fetch_4d(which, k, uvw1), fn);
      v[k] = exp(logs);
    }
  }
  vec3 light = vec3(0.0f);
  mie = vec3(0.0f);
  atmo_add_quantity(t.quantity0, vec3(v[0].x, v[0].y, v[0].z), nu, single, multiple, light, mie);
  if (t.quantities > 1) atmo_add_quantity(t.quantity1, vec3(v[0].w, v[1].x, v[1].y), nu, single, multiple, light, mie);
  if (t.quantities > 2) atmo_add_quantity(t.quantity2, vec3(v[1].z, v[1].w, v[2].x), nu, single, multiple, light, mie);
  if (t.quantities > 3) atmo_add_quantity(t.quantity3, vec3(v[2].y, v[2].z, v[2].w), nu, single, multiple, light, mie);
  mie *= ray.factor;
  return light * ray.factor;
}

// ---- The 2D tables over (r, mu_s): layer 0 the light's log, layers 1 to 4 its shape (the
// moments m_z, m_h, t_zz, t_hh, t_zh, 3 colours each), layer 5 order 1's Mie part of it and
// layers 6 to 9 that part's own shape (docs/shaders.md).
struct AtmoLight {
  vec3 psi;
  vec3 m_z, m_h, t_zz, t_hh, t_zh;
  vec3 mie_peak;
  vec3 peak_m_z, peak_m_h, peak_t_zz, peak_t_hh, peak_t_zh;
};
void atmo_unpack_shape(vec4 a, vec4 b, vec4 c, vec4 d, OUT(vec3) m_z, OUT(vec3) m_h, OUT(vec3) t_zz,
                       OUT(vec3) t_hh, OUT(vec3) t_zh) {
  m_z = vec3(a.x, a.y, a.z);
  m_h = vec3(a.w, b.x, b.y);
  t_zz = vec3(b.z, b.w, c.x);
  t_hh = vec3(c.y, c.z, c.w);
  t_zh = vec3(d.x, d.y, d.z);
}
AtmoLight atmo_sun_angle_lookup(AtmoTable2D t, sampler2DArray tex, float rho, float mu_s, bool with_shape) {
  float x = atmo_sun_angle_x(t, mu_s);
  float n = float(t.mu_s);
  float u = (clamp(x * (n - 1.0f), 0.0f, n - 1.0f) + 0.5f) / n;
  float v = (atmo_sun_angle_r_position(t, rho) + 0.5f) / float(t.r);
  AtmoLight light;
  vec4 l = textureLod(tex, vec3(u, v, 0.0f), 0.0f);
  vec3 log_psi = vec3(l.x, l.y, l.z);
  // Below a transfer table's lowest sun the light keeps falling at the slope of its first two
  // texels, log-linearly, never rising.
  if (t.extrapolate != 0 && mu_s < t.mu_s_min) {
    vec4 l0 = textureLod(tex, vec3(0.5f / n, v, 0.0f), 0.0f);
    vec4 l1 = textureLod(tex, vec3(1.5f / n, v, 0.0f), 0.0f);
    vec3 first = vec3(l0.x, l0.y, l0.z);
    log_psi = first + x * (n - 1.0f) * max(vec3(l1.x, l1.y, l1.z) - first, vec3(0.0f));
  }
  light.psi = exp(log_psi);
  light.m_z = vec3(0.0f);
  light.m_h = vec3(0.0f);
  light.t_zz = vec3(0.0f);
  light.t_hh = vec3(0.0f);
  light.t_zh = vec3(0.0f);
  light.mie_peak = vec3(0.0f);
  light.peak_m_z = vec3(0.0f);
  light.peak_m_h = vec3(0.0f);
  light.peak_t_zz = vec3(0.0f);
  light.peak_t_hh = vec3(0.0f);
  light.peak_t_zh = vec3(0.0f);
  if (with_shape && t.layers >= 5) {
    atmo_unpack_shape(textureLod(tex, vec3(u, v, 1.0f), 0.0f), textureLod(tex, vec3(u, v, 2.0f), 0.0f),
                      textureLod(tex, vec3(u, v, 3.0f), 0.0f), textureLod(tex, vec3(u, v, 4.0f), 0.0f), light.m_z,
                      light.m_h, light.t_zz, light.t_hh, light.t_zh);
  }
  if (with_shape && t.layers >= 10) {
    vec4 p = textureLod(tex, vec3(u, v, 5.0f), 0.0f);
    light.mie_peak = vec3(p.x, p.y, p.z);
    atmo_unpack_shape(textureLod(tex, vec3(u, v, 6.0f), 0.0f), textureLod(tex, vec3(u, v, 7.0f), 0.0f),
                      textureLod(tex, vec3(u, v, 8.0f), 0.0f), textureLod(tex, vec3(u, v, 9.0f), 0.0f),
                      light.peak_m_z, light.peak_m_h, light.peak_t_zz, light.peak_t_hh, light.peak_t_zh);
  }
  return light;
}
