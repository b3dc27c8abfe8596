// atmolut_sky_view.glsl: the sky seen from one camera under one sun as a small 2D table, made
// once per frame by the full evaluation and read by a sky pass at two fetches a pixel (Hillaire
// 2020's sky-view table). The sky is symmetric about the sun's vertical plane, so the table
// covers the view's azimuth from the sun, phi in [0, pi], along x (texel 0 towards the sun,
// texel W - 1 away from it). Along y, the view's zenith angle: the upper half from the zenith
// (row 0) to the horizon (row H/2 - 1), the lower half from the horizon (row H/2) to the nadir,
// each by the square root of the angle's distance from the horizon, so that rows crowd where the
// light changes fastest; a lookup stays in its half, so filtering never crosses the horizon.
// RGB of texture 0: the log of the light less order 1's Mie light; of texture 1: the log of that
// light without its phase function, which the pass applies per pixel (the forward peak is too
// sharp for the table). atmo_sky_view_encode gives what a texel stores.

// The horizon's zenith angle from altitude h.
float atmo_sky_view_horizon_zenith(float altitude_m) {
  float h = max(altitude_m, 0.0f);
  return acos(atmo_horizon_mu(atmo.bottom_radius + h, atmo_rho(h)));
}

// The view of texel (x, y) of a W x H table, as the local cosines: its zenith cosine mu and sine,
// and its azimuth from the sun's, cos_phi; whether it is in the lower half.
struct AtmoSkyViewDirection {
  float mu, sin_mu, cos_phi, sin_phi;
  bool lower;
};
AtmoSkyViewDirection atmo_sky_view_direction(int x, int y, int width, int height, float horizon_zenith) {
  int half_rows = height / 2;
  float theta;
  AtmoSkyViewDirection v;
  v.lower = y >= half_rows;
  if (!v.lower) {
    float s = 1.0f - float(y) / float(half_rows - 1);
    theta = horizon_zenith * (1.0f - s * s);
  } else {
    float s = float(y - half_rows) / float(half_rows - 1);
    theta = horizon_zenith + (ATMO_PI - horizon_zenith) * s * s;
  }
  float phi = ATMO_PI * float(x) / float(width - 1);
  v.mu = cos(theta);
  v.sin_mu = sin(theta);
  v.cos_phi = cos(phi);
  v.sin_phi = sin(phi);
  return v;
}

// What texel (x, y) holds, for a camera at altitude h with the sun at zenith cosine mu_s: the
// light less order 1's Mie light (returned) and that light phase-free (mie). The half decides
// whether the view reaches the ground (its own test could flip at the horizon row).
vec3 atmo_sky_view_texel(int x, int y, int width, int height, float altitude_m, float mu_s, bool include_multiple,
                         OUT(vec3) mie) {
  AtmoSkyViewDirection v = atmo_sky_view_direction(x, y, width, height, atmo_sky_view_horizon_zenith(altitude_m));
  float sin_s = sqrt(max((1.0f - mu_s) * (1.0f + mu_s), 0.0f));
  // The sun at azimuth 0: nu = sin(theta) sin(theta_s) cos(phi) + mu mu_s.
  float nu = v.sin_mu * sin_s * v.cos_phi + v.mu * mu_s;
  // The direction from the centre to the view's closest point is up less the view's part along
  // it; the sun's cosine to it, over sin_mu.
  float sun_across = v.sin_mu > 0.0f ? (mu_s - v.mu * nu) / v.sin_mu : 0.0f;
  AtmoSegment seg = atmo_segment(altitude_m, v.mu, v.sin_mu, mu_s, nu, sun_across, -1.0f);
  if (seg.in_air && seg.ray_hits_ground != v.lower) {
    seg.ray_hits_ground = v.lower;
    AtmoPoint p;
    p.r = seg.r;
    p.h = seg.h;
    p = atmo_clamp_point(p);
    seg.mu = v.lower ? min(seg.mu, atmo_horizon_mu(p.r, atmo_rho(p.h))) : max(seg.mu, atmo_horizon_mu(p.r, atmo_rho(p.h)));
    seg.air_m = atmo_distance_to_boundary(p.r, p.h, seg.mu, v.lower);
    seg.in_air = seg.air_m > 0.0f;
  }
  vec3 transmittance;
  return atmo_segment_radiance_parts(seg, include_multiple, transmittance, mie);
}

// What a texel stores of its light: the log (blended by the sampler in log space, as the 4D
// tables are: the light falls exponentially towards the horizon and into the shadow), floored at
// 1e-30.
vec4 atmo_sky_view_encode(vec3 light) { return vec4(log(max(light, vec3(1.0e-30f))), 0.0f); }

// Both textures' texel (x, y) as stored: what a pass drawing the table writes to its two
// attachments.
void atmo_sky_view_texels(int x, int y, int width, int height, float altitude_m, float mu_s, bool include_multiple,
                          OUT(vec4) rest, OUT(vec4) mie) {
  vec3 mie_light;
  rest = atmo_sky_view_encode(atmo_sky_view_texel(x, y, width, height, altitude_m, mu_s, include_multiple, mie_light));
  mie = atmo_sky_view_encode(mie_light);
}

// The row coordinate (texel units, 0 at row 0's centre) of a view of zenith cosine mu from a
// camera at altitude h in a table of `height` rows: its half by the camera's own ground test.
float atmo_sky_view_row(int height, float altitude_m, float mu) {
  float horizon_zenith = atmo_sky_view_horizon_zenith(altitude_m);
  float theta = acos(mu);
  int half_rows = height / 2;
  float r = atmo.bottom_radius + max(altitude_m, 0.0f);
  if (!atmo_ray_hits_ground(r, max(altitude_m, 0.0f), mu)) {
    float s = sqrt(clamp((horizon_zenith - theta) / horizon_zenith, 0.0f, 1.0f));
    return float(half_rows - 1) * (1.0f - s);
  }
  float s = sqrt(clamp((theta - horizon_zenith) / (ATMO_PI - horizon_zenith), 0.0f, 1.0f));
  return float(half_rows) + float(half_rows - 1) * s;
}

// The sky pass: the radiance of a whole view from a camera at altitude h (zenith `up`, sun
// `sun_dir`, unit vectors) from the frame's table of width x height texels (texture 0: the
// light less order 1's Mie light, texture 1: that light phase-free).
vec3 atmo_sky_from_view_table(sampler2D rest, sampler2D mie, float altitude_m, vec3 up, vec3 view_dir, vec3 sun_dir) {
  ivec2 size = textureSize(rest, 0);
  float mu = clamp(dot(up, view_dir), -1.0f, 1.0f);
  // The view's azimuth from the sun's about up: cos_phi from the two horizontal components.
  vec3 view_h = view_dir - mu * up;
  vec3 sun_h = sun_dir - dot(up, sun_dir) * up;
  float norms = length(view_h) * length(sun_h);
  float cos_phi = norms > 0.0f ? clamp(dot(view_h, sun_h) / norms, -1.0f, 1.0f) : 1.0f;
  float x = acos(cos_phi) / ATMO_PI * float(size.x - 1);
  float y = atmo_sky_view_row(size.y, altitude_m, mu);
  vec2 uv = vec2((x + 0.5f) / float(size.x), (y + 0.5f) / float(size.y));
  vec4 a = exp(textureLod(rest, uv, 0.0f));
  vec4 b = exp(textureLod(mie, uv, 0.0f));
  return vec3(a.x, a.y, a.z) + vec3(b.x, b.y, b.z) * atmo_mie_phase(dot(view_dir, sun_dir));
}

// The transmittance of a whole view (to the ground or the top) depends on its zenith angle
// alone: a third texture of the table's size, each texel its row's transmittance (log-encoded,
// as the light), read at the row's coordinate. What texel row y stores:
vec4 atmo_sky_view_transmittance_texel(int y, int height, float altitude_m) {
  AtmoSkyViewDirection v = atmo_sky_view_direction(0, y, 2, height, atmo_sky_view_horizon_zenith(altitude_m));
  float h = clamp(altitude_m, 0.0f, atmo.thickness);
  float r = atmo.bottom_radius + h;
  float horizon = atmo_horizon_mu(r, atmo_rho(h));
  float mu = v.lower ? min(v.mu, horizon) : max(v.mu, horizon);
  return atmo_sky_view_encode(atmo_transmittance_along(r, h, mu, atmo_distance_to_boundary(r, h, mu, v.lower), v.lower));
}
vec3 atmo_transmittance_from_view_table(sampler2D transmittance, float altitude_m, vec3 up, vec3 view_dir) {
  int height = textureSize(transmittance, 0).y;
  float y = atmo_sky_view_row(height, altitude_m, clamp(dot(up, view_dir), -1.0f, 1.0f));
  vec4 t = exp(textureLod(transmittance, vec2(0.5f, (y + 0.5f) / float(height)), 0.0f));
  return vec3(t.x, t.y, t.z);
}

// ---- The surface irradiance table: sun and sky light on a horizontal surface, E(h, mu_s) =
// atmo_sun_irradiance + atmo_sky_irradiance, made once per set by a pass (W x H texels, linear
// RGB): 1 fetch a surface pixel instead of the disk's 8 chords. x: s = sign(mu_s) sqrt(|mu_s|) from
// -1 to 1, texel centres at the ends, so texels crowd where the disk crosses the horizon; y: the
// altitude, h_max v^2 for v from 0 to 1 (row 0 the ground).
vec4 atmo_irradiance_table_texel(int x, int y, int width, int height, float altitude_max_m) {
  float s = -1.0f + 2.0f * float(x) / float(width - 1);
  float v = float(y) / float(height - 1);
  float mu_s = s * abs(s), h = altitude_max_m * v * v;
  return vec4(atmo_sun_irradiance(h, mu_s) + atmo_sky_irradiance(h, mu_s), 0.0f);
}
vec3 atmo_irradiance_from_table(sampler2D table, float altitude_max_m, float altitude_m, float mu_s) {
  ivec2 size = textureSize(table, 0);
  float s = sign(mu_s) * sqrt(abs(mu_s));
  float v = sqrt(clamp(altitude_m / altitude_max_m, 0.0f, 1.0f));
  vec2 uv = vec2((0.5f + (0.5f * s + 0.5f) * float(size.x - 1)) / float(size.x),
                 (0.5f + v * float(size.y - 1)) / float(size.y));
  vec4 e = textureLod(table, uv, 0.0f);
  return vec3(e.x, e.y, e.z);
}
