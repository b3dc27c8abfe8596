// atmolut_atmosphere.glsl: what an engine calls. Radiance in the units of solar_irradiance per
// steradian; every function takes a camera or point by its altitude above the ground (m) and
// directions as cosines to the local zenith, or as unit vectors with the local zenith `up`.

// ---- Transmittance.
// From altitude h along a ray of zenith cosine mu to the top (0 where the ray hits the ground
// is the caller's test: this takes any mu at or above the horizon).
vec3 atmo_transmittance_to_top(float altitude_m, float mu) {
  return atmo_transmittance_of(atmo_od_columns_to_top(atmo.bottom_radius + altitude_m, altitude_m, mu));
}
// Over the first d metres of the ray; ray_hits_ground decided once by the caller.
vec3 atmo_transmittance_along(float r, float h, float mu, float d, bool ray_hits_ground) {
  vec4 start = atmo_od_ray_start(r, h, mu, ray_hits_ground);
  return atmo_transmittance_of(atmo_od_columns_along(start, r, h, mu, d, ray_hits_ground));
}
// To the sun averaged over its disk, seen from altitude h with the sun's zenith cosine mu_s: the
// part of the disk below the horizon gives 0 (8 chords, weighted by their length).
vec3 atmo_transmittance_to_sun(float altitude_m, float mu_s) {
  AtmoPoint p;
  p.r = atmo.bottom_radius + altitude_m;
  p.h = altitude_m;
  p = atmo_clamp_point(p);
  float alpha = atmo.sun_angular_radius;
  float sun_zenith = acos(atmo_clamp_cosine(mu_s));
  float horizon_zenith = acos(atmo_horizon_mu(p.r, atmo_rho(p.h)));
  float c = (sun_zenith - horizon_zenith) / alpha;
  vec3 sum = vec3(0.0f);
  if (c >= 1.0f) return sum;
  float phi_max = acos(max(c, -1.0f));
  for (int i = 0; i < 8; ++i) {
    float x;
    float w;
    atmo_gauss8(i, x, w);
    float phi = 0.5f * phi_max * (x + 1.0f);
    float s = sin(phi);
    float zenith = sun_zenith - alpha * cos(phi);
    sum += atmo_transmittance_of(atmo_od_columns_to_top(p.r, p.h, cos(zenith))) * (w * s * s);
  }
  return sum * (phi_max / ATMO_PI);
}
// Direct sunlight on a horizontal surface at altitude h: the disk's transmittance times the
// average of max(cos, 0) over it.
vec3 atmo_sun_irradiance(float altitude_m, float mu_s) {
  float alpha = atmo.sun_angular_radius;
  float cos_factor = mu_s < -alpha ? 0.0f : (mu_s > alpha ? mu_s : (mu_s + alpha) * (mu_s + alpha) / (4.0f * alpha));
  return atmo.solar_irradiance * atmo_transmittance_to_sun(altitude_m, mu_s) * cos_factor;
}
// The sun's disk before the atmosphere along `view` (unit, as `sun`), 0 off the disk: Hestroffer
// and Magnan 1998's limb darkening, normalized to the solar irradiance (sun_disk_radiance in
// C++, physics.h). The sine from the cross product: 1 - cos is lost in float at these angles.
// Times the view's transmittance, it is what a camera sees of the sun.
vec3 atmo_sun_disk_radiance(vec3 view, vec3 sun) {
  float sin_r = sin(atmo.sun_angular_radius);
  float rho = length(cross(view, sun)) / sin_r;
  if (dot(view, sun) <= 0.0f || rho >= 1.0f) return vec3(0.0f);
  float mu_disk = sqrt(1.0f - rho * rho);
  vec3 a = atmo.sun_limb_darkening;
  return atmo.solar_irradiance * (a + vec3(2.0f)) / (2.0f * ATMO_PI * sin_r * sin_r) * pow(vec3(mu_disk), a);
}

// Skylight on a horizontal surface at altitude h (every baked order).
vec3 atmo_sky_irradiance(float altitude_m, float mu_s) {
  if (atmo.irradiance.present == 0) return vec3(0.0f);
  float h = clamp(altitude_m, 0.0f, atmo.thickness);
  return atmo.solar_irradiance * atmo_sun_angle_lookup(atmo.irradiance, atmo_irradiance, atmo_rho(h), mu_s, false).psi;
}

// ---- Radiance along an air segment.
// The part of a view in the air: a camera in space moved to where the view enters the top.
struct AtmoSegment {
  bool in_air;
  float r, h;              // radius and altitude at the segment's start
  float mu, mu_s, nu;      // view and sun cosines there
  float air_m;             // metres of air
  bool ray_hits_ground;
};
// A view from altitude h with cosines mu, mu_s, nu, cut at max_distance_m from the camera (< 0:
// to the top or the ground). A camera below the ground stands on it. For a camera in space two
// more, which a far camera's cosines are too close to -1 and to each other to give in float:
// sin_mu = sqrt(1 - mu^2), and sun_across = (mu_s - mu nu) / sin_mu, the sun's cosine to the
// direction from the planet's centre to the view's closest point (0 where sin_mu is 0).
AtmoSegment atmo_segment(float altitude_m, float mu, float sin_mu, float mu_s, float nu, float sun_across,
                         float max_distance_m) {
  AtmoSegment seg;
  seg.in_air = false;
  seg.h = max(altitude_m, 0.0f);
  seg.r = atmo.bottom_radius + seg.h;
  seg.mu = atmo_clamp_cosine(mu);
  seg.mu_s = atmo_clamp_cosine(mu_s);
  seg.nu = atmo_clamp_cosine(nu);
  seg.air_m = 0.0f;
  seg.ray_hits_ground = false;
  float start = 0.0f;
  if (seg.h > atmo.thickness) {
    // Entry into the top sphere: t^2 + 2 r mu t + (r^2 - R_t^2) = 0, with the discriminant from
    // the view's distance l = r sin_mu from the centre, as R_g + h_l: its altitude h_l =
    // h sin_mu - R_g mu^2 / (1 + sin_mu) keeps centimetres where l itself (a float near R_g)
    // keeps half metres, and a ray near the limb crosses decades of air per metre of h_l.
    // At the entry r_t mu_t = -sqrt(disc).
    float h_l = seg.h * sin_mu - atmo.bottom_radius * seg.mu * seg.mu / (1.0f + sin_mu);
    float disc = (atmo.thickness - h_l) * (atmo.top_radius + atmo.bottom_radius + h_l);
    float b = seg.r * seg.mu;
    float root = atmo_safe_sqrt(disc);
    if (disc < 0.0f || root - b <= 0.0f) return seg;
    float c = (seg.h - atmo.thickness) * (2.0f * atmo.bottom_radius + seg.h + atmo.thickness);
    start = max(c / (root - b), 0.0f);
    // The entry is the closest point (at l from the centre) less root along the view.
    seg.mu_s = atmo_clamp_cosine(((atmo.bottom_radius + h_l) * sun_across - root * seg.nu) / atmo.top_radius);
    seg.mu = atmo_clamp_cosine(-root / atmo.top_radius);
    seg.r = atmo.top_radius;
    seg.h = atmo.thickness;
  }
  seg.ray_hits_ground = atmo_ray_hits_ground(seg.r, seg.h, seg.mu);
  seg.air_m = atmo_distance_to_boundary(seg.r, seg.h, seg.mu, seg.ray_hits_ground);
  if (max_distance_m >= 0.0f && max_distance_m - start < seg.air_m) seg.air_m = max(max_distance_m - start, 0.0f);
  seg.in_air = seg.air_m > 0.0f;
  return seg;
}

// Whether the whole ray [0, d] passes through the twilight band: the sun's cosine below
// ATMO_TWILIGHT_MU_S at its start, its end (radius r_end) or its closest approach.
bool atmo_near_shadow(float r, float h, float mu, float mu_s, float nu, float d, float r_end) {
  float lowest = min(mu_s, atmo_mu_s_at(r, mu_s, nu, d, r_end));
  float t_c = -r * mu;
  if (t_c > 0.0f && t_c < d) lowest = min(lowest, atmo_mu_s_at(r, mu_s, nu, t_c, atmo_point_at(r, h, mu, t_c).r));
  return lowest < ATMO_TWILIGHT_MU_S;
}

// Radiance and transmittance of a segment, with order 1's Mie light apart: the return value is
// the rest, `mie` that light without its phase function (both in the units of
// solar_irradiance; the radiance is the rest + mie * atmo_mie_phase(nu)). A whole ray outside
// the twilight band is one lookup of the 4D table(s); a ray in the band integrates its single
// scattering along it (the orders from the table); a segment cut short integrates everything
// along it, so it is never negative.
vec3 atmo_segment_radiance_parts(AtmoSegment seg, bool include_multiple, OUT(vec3) transmittance, OUT(vec3) mie) {
  transmittance = vec3(1.0f);
  mie = vec3(0.0f);
  if (!seg.in_air || !(seg.air_m > 0.0f)) return vec3(0.0f);
  AtmoPoint p;
  p.r = seg.r;
  p.h = seg.h;
  p = atmo_clamp_point(p);
  float r = p.r;
  float h = p.h;
  bool hits = seg.ray_hits_ground;
  float full = atmo_distance_to_boundary(r, h, seg.mu, hits);
  float d = min(seg.air_m, full);
  // Every segment as the difference of its two ends' columns (a whole ray to the top ends on a
  // zero column): one path for all, whose start the direct integration shares.
  vec4 start = atmo_od_ray_start(r, h, seg.mu, hits);
  transmittance = atmo_transmittance_of(atmo_od_columns_along(start, r, h, seg.mu, d, hits));
  if (atmo.scattering.present == 0) return vec3(0.0f);
  // One call site per path, so that a SIMD software rasteriser, which runs both sides of a
  // branch, runs each once: the direct integration where the segment is cut short (everything)
  // or the whole ray is in the twilight band (single scattering); the 4D tables for a whole ray
  // (single scattering outside the band, the orders always).
  bool cut = seg.air_m < full;
  bool twilight = !cut && atmo_near_shadow(r, h, seg.mu, seg.mu_s, seg.nu, full, hits ? atmo.bottom_radius : atmo.top_radius);
  vec3 light = vec3(0.0f);
#ifdef ATMO_TABLE_ONLY
  cut = false;
  twilight = false;
#else
  if (cut || twilight) {
    AtmoIntegral sum = atmo_integrate_segment(start, r, h, seg.mu, seg.mu_s, seg.nu, d, hits,
                                              cut && include_multiple && ATMO_HAS_TRANSFER);
    light = sum.rayleigh * atmo_rayleigh_phase(seg.nu) + sum.multiple;
    mie = sum.mie;
  }
#endif
  if (!cut) {
    // The exact mode's orders are in their own table; the fast mode's in the scattering table.
    bool own_table = ATMO_HAS_MULTIPLE_TABLE;
    vec3 table_mie;
    light += atmo_table_light(atmo.scattering, 0, atmo_table_ray(atmo.scattering, r, h, seg.mu, hits, full), seg.mu_s,
                              seg.nu, !twilight, include_multiple && !own_table, table_mie);
    mie += table_mie;
    if (include_multiple && own_table) {
      light += atmo_table_light(atmo.multiple, 1, atmo_table_ray(atmo.multiple, r, h, seg.mu, hits, full), seg.mu_s,
                                seg.nu, false, true, table_mie);
    }
  }
  mie *= atmo.solar_irradiance;
  return light * atmo.solar_irradiance;
}
vec3 atmo_segment_radiance(AtmoSegment seg, bool include_multiple, OUT(vec3) transmittance) {
  vec3 mie;
  vec3 rest = atmo_segment_radiance_parts(seg, include_multiple, transmittance, mie);
  return rest + mie * atmo_mie_phase(seg.nu);
}

// A view given by cosines from altitude h (what `atmolut query` takes): radiance and
// transmittance over max_distance_m (< 0: to the top or the ground).
void atmo_view(float altitude_m, float mu, float mu_s, float nu, float max_distance_m, bool include_multiple,
               OUT(vec3) radiance, OUT(vec3) transmittance) {
  float sin_mu = sqrt(max((1.0f - mu) * (1.0f + mu), 0.0f));
  float sun_across = sin_mu > 0.0f ? (mu_s - mu * nu) / sin_mu : 0.0f;
  radiance = atmo_segment_radiance(atmo_segment(altitude_m, mu, sin_mu, mu_s, nu, sun_across, max_distance_m),
                                   include_multiple, transmittance);
}
// The same with a space camera's two extra inputs (atmo_segment) from the caller.
void atmo_view_from_space(float altitude_m, float mu, float sin_mu, float mu_s, float nu, float sun_across,
                          float max_distance_m, bool include_multiple, OUT(vec3) radiance, OUT(vec3) transmittance) {
  radiance = atmo_segment_radiance(atmo_segment(altitude_m, mu, sin_mu, mu_s, nu, sun_across, max_distance_m),
                                   include_multiple, transmittance);
}

// The view's segment from a camera at altitude h with local zenith `up` (unit vectors): the
// sines from cross products, which keep their precision where the cosines are near -1.
AtmoSegment atmo_segment_from_vectors(float altitude_m, vec3 up, vec3 view_dir, vec3 sun_dir, float max_distance_m) {
  vec3 across = cross(view_dir, cross(up, view_dir));  // up less its part along the view, |across| = sin_mu
  float sin_mu = length(across);
  float sun_across = sin_mu > 0.0f ? dot(across, sun_dir) / sin_mu : 0.0f;
  return atmo_segment(altitude_m, dot(up, view_dir), sin_mu, dot(up, sun_dir), dot(view_dir, sun_dir), sun_across,
                      max_distance_m);
}

// The sky seen from a camera at altitude h whose local zenith is `up` (unit vectors, any frame;
// the camera's position relative to the planet's centre is up * (R_g + h), kept apart so that
// nothing of it is lost in float): the whole view to the top or the ground.
vec3 atmo_sky_radiance(float camera_altitude_m, vec3 up, vec3 view_dir, vec3 sun_dir, bool include_multiple,
                       OUT(vec3) transmittance) {
  AtmoSegment seg = atmo_segment_from_vectors(camera_altitude_m, up, view_dir, sun_dir, -1.0f);
  return atmo_segment_radiance(seg, include_multiple, transmittance);
}
// Aerial perspective: the light scattered into the view between the camera and a point
// distance_m along it, and the transmittance to that point.
vec3 atmo_radiance_to_point(float camera_altitude_m, vec3 up, vec3 view_dir, float distance_m, vec3 sun_dir,
                            bool include_multiple, OUT(vec3) transmittance) {
  AtmoSegment seg = atmo_segment_from_vectors(camera_altitude_m, up, view_dir, sun_dir, max(distance_m, 0.0f));
  return atmo_segment_radiance(seg, include_multiple, transmittance);
}
