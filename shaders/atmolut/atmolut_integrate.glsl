// atmolut_integrate.glsl: the in-scattered light of a segment integrated along it, where the 4D
// table cannot answer: a ray in the twilight band, or a segment cut short (aerial perspective).
// The same nodes as the library's: the lit pieces (cut at the shadow's edges), each cut at the
// closest approach and at the density kinks, and ATMO_RAY_NODES Gauss-Legendre points per piece
// in u = ln(1 + s / l) from its lowest point. At most 3 shadow pieces x (2 + 2 ATMO_MAX_KINKS)
// sub-pieces: every loop has a fixed bound.

// The Gauss-Legendre rule of 8 points on [-1, 1] (nodes descending).
void atmo_gauss8(int i, OUT(float) x, OUT(float) w) {
  int j = i < 4 ? i : 7 - i;
  float a = 0.1834346424956498f;
  float b = 0.3626837833783620f;
  if (j == 0) {
    a = 0.9602898564975363f;
    b = 0.1012285362903763f;
  } else if (j == 1) {
    a = 0.7966664774136267f;
    b = 0.2223810344533745f;
  } else if (j == 2) {
    a = 0.5255324099163290f;
    b = 0.3137066458778873f;
  }
  x = i < 4 ? a : -a;
  w = b;
}

float atmo_density(int kind, vec4 profile, float h) {
  h = max(h, 0.0f);
  if (kind == 0) return exp(-h / profile.x);
  if (kind == 1) return max(0.0f, 1.0f - abs(h - profile.y) / (0.5f * profile.z));
  float x = clamp(h / atmo.thickness, 0.0f, 1.0f);
  return exp(-profile.w * x) * (1.0f - x);
}

// Distance along a ray from its lowest point (radius r0, outward zenith cosine mu0 >= 0) until
// it has risen by dh.
float atmo_distance_to_rise(float r0, float mu0, float dh) {
  float b = r0 * mu0;
  float c = dh * (2.0f * r0 + dh);
  return c / (b + sqrt(b * b + c));
}

// Up to 20 sorted distances; insertion keeps them sorted.
struct AtmoCuts {
  float t[20];
  int n;
};
void atmo_insert_cut(INOUT(AtmoCuts) cuts, float t) {
  if (cuts.n >= 20) return;
  int i = cuts.n;
  while (i > 0 && cuts.t[i - 1] > t) {
    cuts.t[i] = cuts.t[i - 1];
    i -= 1;
  }
  cuts.t[i] = t;
  cuts.n += 1;
}
// The roots in (lo, hi) of a t^2 + 2 b t + c = 0 (a = 1 for a sphere), in the non-cancelling form.
void atmo_insert_roots(INOUT(AtmoCuts) cuts, float a, float b, float c, float lo, float hi, float offset, float dir) {
  float disc = b * b - a * c;
  if (!(a > 0.0f) || disc < 0.0f) return;
  float q = -b - (b >= 0.0f ? 1.0f : -1.0f) * sqrt(disc);
  float r0 = q / a;
  float r1 = q != 0.0f ? c / q : 0.0f;
  float s0 = (r0 - offset) * dir;
  float s1 = (r1 - offset) * dir;
  if (r0 > lo && r0 < hi && s0 > 0.0f) atmo_insert_cut(cuts, s0);
  if (r1 > lo && r1 < hi && s1 > 0.0f) atmo_insert_cut(cuts, s1);
}

// What a node contributes: the phase-free single scattering of each component (where lit) and
// the orders' light from the transfer table.
struct AtmoIntegral {
  vec3 rayleigh, mie, multiple;
};

// The fast mode's last scattering at a point (per unit solar irradiance and metre): each
// component's scattering of the light Psi with its shape, up to l = 2 through its phase
// function; order 1's Mie light apart, through the Mie-by-Mie kernel.
vec3 atmo_transfer_source(AtmoLight light, vec3 sigma_r, vec3 sigma_m, float v_z, float mu_s, float nu) {
  if (atmo.transfer.layers < 5) return (sigma_r + sigma_m) * light.psi;
  float v_sin = sqrt(max(1.0f - v_z * v_z, 0.0f));
  float sun_horizontal2 = 1.0f - mu_s * mu_s;
  float v_h = 0.0f;
  if (sun_horizontal2 > 1.0e-12f) v_h = clamp((nu - v_z * mu_s) / sqrt(sun_horizontal2), -v_sin, v_sin);
  float v_y2 = max(v_sin * v_sin - v_h * v_h, 0.0f);
  float zz = v_z * v_z - v_y2;
  float hh = v_h * v_h - v_y2;
  float zh = 2.0f * v_z * v_h;
  vec3 m = light.m_z * v_z + light.m_h * v_h;
  vec3 t = light.t_zz * zz + light.t_hh * hh + light.t_zh * zh;
  vec3 f_r = max(vec3(1.0f) + atmo.rayleigh_gain1 * m + atmo.rayleigh_gain2 * t, vec3(0.0f));
  bool peaked = light.mie_peak.x > 0.0f || light.mie_peak.y > 0.0f || light.mie_peak.z > 0.0f;
  vec3 rho = peaked ? light.mie_peak : vec3(0.0f);
  vec3 m_rest = m - rho * (light.peak_m_z * v_z + light.peak_m_h * v_h);
  vec3 t_rest = t - rho * (light.peak_t_zz * zz + light.peak_t_hh * hh + light.peak_t_zh * zh);
  vec3 f_m = max(vec3(1.0f) - rho + atmo.mie_gain1 * m_rest + atmo.mie_gain2 * t_rest, vec3(0.0f));
  vec3 j = light.psi * (sigma_r * f_r + sigma_m * f_m);
  if (peaked) j += 4.0f * ATMO_PI * light.psi * light.mie_peak * sigma_m * atmo_mie_by_mie(nu);
  return j;
}

// Node i of a sub-piece [u0, u1] = mid_u -+ half_u of u = ln(1 + s / ell), s from t_low along dir:
// where it lies, its weight, and what both integrands take there.
struct AtmoNode {
  float t, weight, mu_s;         // distance, weight (m), the sun's cosine there
  AtmoPoint p, pc;               // the point, and clamped to the shell
  vec4 view_columns;             // from the segment's start
  float rho_r, rho_m;            // Rayleigh's and Mie's densities
};
AtmoNode atmo_node(vec4 start, float r, float h, float mu, float mu_s, float nu, bool ray_hits_ground, float t_low,
                   float dir, float ell, float mid_u, float half_u, int i) {
  float x;
  float w;
  atmo_gauss8(i, x, w);
  float e = exp(mid_u + half_u * x);
  AtmoNode n;
  n.t = t_low + dir * ell * (e - 1.0f);
  n.weight = w * half_u * ell * e;
  n.p = atmo_point_at(r, h, mu, n.t);
  n.pc = atmo_clamp_point(n.p);
  n.mu_s = atmo_mu_s_at(r, mu_s, nu, n.t, n.p.r);
  n.view_columns = atmo_od_columns_along(start, r, h, mu, n.t, ray_hits_ground);
  n.rho_r = atmo.has_rayleigh != 0 ? atmo_density(atmo.rayleigh_density_kind, atmo.rayleigh_density, n.p.h) : 0.0f;
  n.rho_m = atmo.has_mie != 0 ? atmo_density(atmo.mie_density_kind, atmo.mie_density, n.p.h) : 0.0f;
  return n;
}

// One piece [t_a, t_b] of the ray (r, h, mu), monotone pieces graded from their lowest point.
// lit: whether the piece is in sunlight (its single scattering counts).
void atmo_integrate_piece(INOUT(AtmoIntegral) sum, vec4 start, float r, float h, float mu, float mu_s, float nu,
                          bool ray_hits_ground, float t_a, float t_b, bool lit, bool with_multiple) {
  float t_closest = -r * mu;
  float r_closest = r * sqrt(max(0.0f, (1.0f - mu) * (1.0f + mu)));
  for (int k = 0; k < 2; ++k) {
    // The piece's lowest point t_low, its far end, and the radius and outward cosine there.
    float t_low = t_a;
    float t_far = t_b;
    float r0 = r_closest;
    float mu0 = 0.0f;
    if (t_closest > t_a && t_closest < t_b) {
      t_low = t_closest;
      t_far = k == 0 ? t_a : t_b;
    } else {
      if (k == 1) break;
      float sign_out = 1.0f;
      if (!(t_closest <= t_a)) {
        t_low = t_b;
        t_far = t_a;
        sign_out = -1.0f;
      }
      AtmoPoint p = atmo_point_at(r, h, mu, t_low);
      r0 = p.r;
      mu0 = max(sign_out * atmo_mu_at(r, mu, t_low, p.r), 0.0f);
    }
    float span = abs(t_far - t_low);
    if (!(span > 0.0f)) continue;
    float dir = t_far > t_low ? 1.0f : -1.0f;
    float ell = atmo_distance_to_rise(r0, mu0, atmo.density_scale_m);
    // Cuts in s = distance from t_low: 0, span, and where the ray crosses a kink altitude in
    // (0, t_b) inside the piece.
    AtmoCuts cuts;
    cuts.n = 0;
    atmo_insert_cut(cuts, 0.0f);
    atmo_insert_cut(cuts, span);
    for (int i = 0; i < ATMO_MAX_KINKS; ++i) {
      if (i < atmo.kink_count) {
        float hk = atmo.kink_altitude[i];
        float c = (h - hk) * (2.0f * atmo.bottom_radius + h + hk);
        float b = r * mu;
        float disc = b * b - c;
        if (disc >= 0.0f) {
          float q = -b - (b >= 0.0f ? 1.0f : -1.0f) * sqrt(disc);
          float roots[2];
          roots[0] = q;
          roots[1] = q != 0.0f ? c / q : 0.0f;
          for (int j = 0; j < 2; ++j) {
            float s = (roots[j] - t_low) * dir;
            if (roots[j] > 0.0f && roots[j] < t_b && s > 0.0f && s < span) atmo_insert_cut(cuts, s);
          }
        }
      }
    }
    for (int c = 0; c + 1 < cuts.n; ++c) {
      float u0 = log(1.0f + cuts.t[c] / ell);
      float u1 = log(1.0f + cuts.t[c + 1] / ell);
      float half_u = 0.5f * (u1 - u0);
      float mid_u = 0.5f * (u1 + u0);
      // Single scattering and the orders' light in loops of their own: a SIMD software
      // rasteriser runs a loop that no lane enters once, not once per node.
      if (!with_multiple) {
        for (int i = 0; i < ATMO_RAY_NODES; ++i) {
          AtmoNode n = atmo_node(start, r, h, mu, mu_s, nu, ray_hits_ground, t_low, dir, ell, mid_u, half_u, i);
          if (lit && !atmo_ray_hits_ground(n.pc.r, n.pc.h, n.mu_s)) {
            vec4 path = atmo_od_columns_to_top(n.pc.r, n.pc.h, n.mu_s) + n.view_columns;
            vec3 tw = atmo_transmittance_of(path) * n.weight;
            sum.rayleigh += tw * n.rho_r;
            sum.mie += tw * n.rho_m;
          }
        }
      } else {
        for (int i = 0; i < ATMO_RAY_NODES; ++i) {
          AtmoNode n = atmo_node(start, r, h, mu, mu_s, nu, ray_hits_ground, t_low, dir, ell, mid_u, half_u, i);
          AtmoLight light = atmo_sun_angle_lookup(atmo.transfer, atmo_transfer, atmo_rho(n.pc.h), n.mu_s, true);
          vec3 j = atmo_transfer_source(light, atmo.rayleigh_scattering * n.rho_r, atmo.mie_scattering * n.rho_m,
                                        atmo_mu_at(r, mu, n.t, n.p.r), n.mu_s, nu);
          sum.multiple += j * atmo_transmittance_of(n.view_columns) * n.weight;
        }
      }
    }
  }
}

// The segment [0, d] of the ray (r, h, mu) with the sun at (mu_s, nu): single scattering
// phase-free per component over its lit pieces, and with with_multiple the orders' light from
// the transfer table over all of it, uncut (unit solar irradiance).
// start: the columns of the ray's start (atmo_od_ray_start).
AtmoIntegral atmo_integrate_segment(vec4 start, float r, float h, float mu, float mu_s, float nu, float d,
                                    bool ray_hits_ground, bool with_multiple) {
  AtmoIntegral sum;
  sum.rayleigh = vec3(0.0f);
  sum.mie = vec3(0.0f);
  sum.multiple = vec3(0.0f);
  if (!(d > 0.0f)) return sum;
  // The shadow's edges: where the ray crosses the cylinder of radius R_g about the sun's axis,
  // (1 - nu^2) t^2 + 2 r (mu - mu_s nu) t + r^2 (1 - mu_s^2) - R_g^2 = 0.
  AtmoCuts cuts;
  cuts.n = 0;
  atmo_insert_cut(cuts, 0.0f);
  atmo_insert_cut(cuts, d);
  // r^2 (1 - mu_s^2) - R_g^2 as rho^2 - r^2 mu_s^2: no cancellation of r^2 against R_g^2.
  float c = atmo_rho2(h) - r * r * mu_s * mu_s;
  atmo_insert_roots(cuts, (1.0f - nu) * (1.0f + nu), r * (mu - mu_s * nu), c, 0.0f, d, 0.0f, 1.0f);
  // Pieces 0 to 2: the lit ones between the cuts, single scattering; piece 3: the orders' light,
  // smooth across the shadow's edge, over the whole segment. One call site (see
  // atmo_segment_radiance).
  for (int k = 0; k < 4; ++k) {
    bool multiple_piece = k == 3;
    if (multiple_piece ? with_multiple : k + 1 < cuts.n) {
      float a = multiple_piece ? 0.0f : cuts.t[k];
      float b = multiple_piece ? d : cuts.t[min(k + 1, 19)];
      float tm = 0.5f * (a + b);
      AtmoPoint pm = atmo_point_at(r, h, mu, tm);
      AtmoPoint pmc = atmo_clamp_point(pm);
      bool lit = !multiple_piece && !atmo_ray_hits_ground(pmc.r, pmc.h, atmo_mu_s_at(r, mu_s, nu, tm, pm.r));
      if (b > a && (lit || multiple_piece)) {
        atmo_integrate_piece(sum, start, r, h, mu, mu_s, nu, ray_hits_ground, a, b, lit, multiple_piece);
      }
    }
  }
  if (atmo.has_rayleigh != 0) sum.rayleigh *= atmo.rayleigh_scattering;
  if (atmo.has_mie != 0) sum.mie *= atmo.mie_scattering;
  return sum;
}
