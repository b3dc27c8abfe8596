// atmolut_common.glsl: first of the shared GLSL files (docs/shaders.md gives the order an engine
// concatenates them in, after its own "#version 410 core"). The parameters, the textures and the
// ray-sphere geometry. This text is also compiled as C++ by the tests (tests/glsl/): it keeps to
// the subset both languages take (docs/shaders.md, "The shared subset").
#ifndef ATMO_CPP
#define IN(x) const in x
#define OUT(x) out x
#define INOUT(x) inout x
#endif

const float ATMO_PI = 3.14159265358979f;
// A segment whose lowest sun cosine (at its start, its end or its closest approach to the
// planet) is below this lies in the twilight band: its single scattering is integrated along
// the ray instead of read from the 4D table, which cannot follow the shadow's edge.
const float ATMO_TWILIGHT_MU_S = 0.15f;
// A zero column of the optical-depth table is stored as this log (a ray above the ozone layer).
const float ATMO_LOG_ZERO = -1.0e30f;
// Points of the Gauss-Legendre rule per monotone piece of a directly integrated ray.
const int ATMO_RAY_NODES = 8;
// Density kink altitudes (the tent profiles' ends and peaks): three per tent component.
const int ATMO_MAX_KINKS = 9;

// A 4D table over (r, mu, mu_s, nu) as a 3D texture: x = nu_i * mu_s + mu_s_i, y = mu_i, z = r_i.
struct AtmoTable4D {
  int present;
  int nu, mu_s, mu, r;           // texels per axis
  int quantities;                // 1 to 4; their logs packed 4 to a texel, 3 colours each
  int quantity0, quantity1, quantity2, quantity3;  // 0 rayleigh, 1 mie, 2 multiple, 3 multiple_mie
  int normalized;                // texels divided by atmo_ray_length_factor
  float altitude_min, altitude_max;  // the radii the table covers, as altitudes (m)
  float rho_min, rho_max;        // sqrt(r^2 - R_g^2) at them (m)
  float mu_s_d_min;              // R_t - R_g (m)
  float mu_s_per_metre;          // 1 / (H - (R_t - R_g))
  float mu_s_per_a_min;          // 1 / a(mu_s_min)
};

// A 2D table over (r, mu_s) (irradiance, multiple transfer) as a 2D array texture.
struct AtmoTable2D {
  int present;
  int mu_s, r;                   // texels per axis
  int layers;                    // 1 (the light), 5 (and its shape), 10 (and order 1's Mie part)
  int extrapolate;               // below mu_s_min the light keeps falling (multiple transfer)
  float mu_s_min;
  float s_min, per_s;            // s(mu_s_min) and 1 / (s(1) - s(mu_s_min)), s = mu_s / (1 + |mu_s|)
};

struct AtmosphereParameters {
  float bottom_radius, top_radius;   // m
  float thickness;                   // top_radius - bottom_radius (m)
  float shell_h;                     // sqrt(top^2 - bottom^2): the top's horizon seen from the ground (m)
  vec3 solar_irradiance;
  float sun_angular_radius;          // rad
  vec3 sun_limb_darkening;           // the limb-darkening law's exponent per channel
  // The optical-depth table: log columns per channel (its components), their extinction.
  int od_mu, od_r, od_channels;
  vec3 channel_extinction[4];        // per metre at peak density
  // The scattering components for direct integration (density kind: 0 exponential, 1 tent,
  // 2 seed; phase kind: 0 Rayleigh, 1 Cornette-Shanks, 2 Henyey-Greenstein, 3 none).
  int has_rayleigh, has_mie;
  vec3 rayleigh_scattering, mie_scattering;
  int rayleigh_density_kind, mie_density_kind;
  vec4 rayleigh_density, mie_density;  // scale height, tent centre, tent width, seed falloff (m, m, m, 1)
  int rayleigh_phase_kind, mie_phase_kind;
  float rayleigh_g, mie_g;
  // 3 chi_1 and 15/2 chi_2 of each phase function (the fast mode's last scattering).
  float rayleigh_gain1, rayleigh_gain2, mie_gain1, mie_gain2;
  float density_scale_m;             // the smallest altitude over which a density falls by e
  int kink_count;
  float kink_altitude[ATMO_MAX_KINKS];
  AtmoTable4D scattering;            // single scattering (and the fast mode's orders)
  AtmoTable4D multiple;              // the exact mode's orders >= 2
  AtmoTable2D irradiance;            // sky irradiance on a horizontal surface
  AtmoTable2D transfer;              // Psi of the orders per unit scattering, and its shape
  int has_mie_mie_kernel;            // atmo_mie_mie_kernel holds 1025 samples in sin(theta / 2)
};

uniform AtmosphereParameters atmo;

// What the set holds, as the branches test it: by default the uniforms; an engine that knows its
// set when it compiles may define these as true or false first (ShaderData::defines() gives
// them), and the compiler drops the code of what the set lacks. (A SIMD software rasteriser runs
// both sides of every branch, so dead code costs there.)
#ifndef ATMO_HAS_MULTIPLE_TABLE
#define ATMO_HAS_MULTIPLE_TABLE (atmo.multiple.present != 0)
#endif
#ifndef ATMO_HAS_TRANSFER
#define ATMO_HAS_TRANSFER (atmo.transfer.present != 0)
#endif
#ifndef ATMO_HAS_MIE_MIE_KERNEL
#define ATMO_HAS_MIE_MIE_KERNEL (atmo.has_mie_mie_kernel != 0)
#endif
uniform sampler2DArray atmo_optical_depth;  // layer 0: log columns, layer 1: columns
uniform sampler3D atmo_scattering0;
uniform sampler3D atmo_scattering1;
uniform sampler3D atmo_scattering2;
uniform sampler3D atmo_multiple0;
uniform sampler3D atmo_multiple1;
uniform sampler3D atmo_multiple2;
uniform sampler2DArray atmo_irradiance;
uniform sampler2DArray atmo_transfer;
uniform sampler2D atmo_mie_mie_kernel;

// ---- Geometry. A ray starts at radius r with zenith cosine mu. Its altitude h = r - R_g is
// carried beside r: in float, r rounds to 0.5 m at Earth's radius, and every quantity that
// decides the horizon is taken from h (rho^2 = h (2 R_g + h), not r^2 - R_g^2).

float atmo_clamp_cosine(float mu) { return clamp(mu, -1.0f, 1.0f); }
float atmo_safe_sqrt(float x) { return sqrt(max(x, 0.0f)); }

// rho^2 = r^2 - R_g^2 from the altitude; rho: the distance to the horizon.
float atmo_rho2(float h) { return h * (2.0f * atmo.bottom_radius + h); }
float atmo_rho(float h) { return atmo_safe_sqrt(atmo_rho2(h)); }
// r^2 mu^2 - rho^2: the ground's discriminant.
bool atmo_ray_hits_ground(float r, float h, float mu) {
  return mu < 0.0f && r * r * mu * mu - atmo_rho2(h) >= 0.0f;
}
// To the top, R_t^2 - r^2 = (T - h)(R_t + r); the conjugate root for mu > 0.
float atmo_distance_to_top(float r, float h, float mu) {
  float shell = (atmo.thickness - h) * (atmo.top_radius + r);
  float root = atmo_safe_sqrt(shell + r * r * mu * mu);
  float d = mu > 0.0f ? shell / (r * mu + root) : -r * mu + root;
  return max(d, 0.0f);
}
float atmo_distance_to_bottom(float r, float h, float mu) {
  float rho2 = atmo_rho2(h);
  float denominator = -r * mu + atmo_safe_sqrt(r * r * mu * mu - rho2);
  if (!(denominator > 0.0f)) return 0.0f;
  return max(rho2 / denominator, 0.0f);
}
float atmo_distance_to_boundary(float r, float h, float mu, bool ray_hits_ground) {
  return ray_hits_ground ? atmo_distance_to_bottom(r, h, mu) : atmo_distance_to_top(r, h, mu);
}

// A point at distance d along the ray: its radius and altitude, from r_d^2 - R_g^2 =
// d (d + 2 r mu) + rho^2 (no cancellation of r_d - R_g).
struct AtmoPoint {
  float r, h;
};
AtmoPoint atmo_point_at(float r, float h, float mu, float d) {
  float q = d * (d + 2.0f * r * mu) + atmo_rho2(h);
  AtmoPoint p;
  p.r = atmo_safe_sqrt(q + atmo.bottom_radius * atmo.bottom_radius);
  p.h = q / (p.r + atmo.bottom_radius);
  return p;
}
// The same clamped to the shell.
AtmoPoint atmo_clamp_point(AtmoPoint p) {
  AtmoPoint c;
  c.h = clamp(p.h, 0.0f, atmo.thickness);
  c.r = c.h == p.h ? p.r : atmo.bottom_radius + c.h;
  return c;
}
float atmo_mu_at(float r, float mu, float d, float r_d) {
  return r_d > 0.0f ? atmo_clamp_cosine((r * mu + d) / r_d) : 1.0f;
}
float atmo_mu_s_at(float r, float mu_s, float nu, float d, float r_d) {
  return r_d > 0.0f ? atmo_clamp_cosine((r * mu_s + d * nu) / r_d) : mu_s;
}
// The horizon's zenith cosine at (r, rho).
float atmo_horizon_mu(float r, float rho) { return r > atmo.bottom_radius ? -rho / r : 0.0f; }
