#pragma once
// Where the integrand along a ray changes character: shared by the reference integrators and
// the bakers so that both place their panels by the same physics (internal header).
#include <vector>

#include "atmolut/params.h"

namespace atmolut::detail {

// The smallest altitude over which any modelled density changes by a factor of order e.
double density_altitude_scale(const AtmosphereParams& params);

// Distance along a ray that starts at its lowest point (radius r0, zenith cosine mu0 >= 0) to
// where it has risen by dh.
double distance_to_rise(double r0, double mu0, double dh);

// Panel edges in [0, d] for the ray (r, mu): 0, d, the closest approach, the crossings of every
// density kink radius, and edges graded geometrically away from the lowest point(s).
std::vector<double> ray_panel_edges(const AtmosphereParams& params, double r, double mu, double d);

// Adds the distances in (0, d) where the ray (r, mu) crosses a radius at which a density
// profile has a kink (the tent's ends and peak).
void add_density_kink_crossings(const AtmosphereParams& params, double r, double mu, double d,
                                std::vector<double>& edges);

// Adds the distances in (0, d) where the view ray (r, mu), with the sun at mu_s and nu = view .
// sun, crosses the cylinder of radius bottom_radius around the sun axis: the candidates for
// entering or leaving the planet's shadow (which of them are, a point test decides).
void add_shadow_crossings(double bottom_radius, double r, double mu, double mu_s, double nu, double d,
                          std::vector<double>& edges);

// A quadrature node along a ray: distance t and weight (metres).
struct RayNode {
  double t, weight;
};
struct GaussLegendre;
// Appends nodes integrating a density-weighted integrand over [t_a, t_b] of the ray (r, mu): the
// interval is cut at the closest approach into pieces monotone in altitude, each piece at the
// density kinks, and each piece is integrated outwards from its lowest point in
// u = ln(1 + s / l) (s the distance from that point, l the distance over which the densest
// component falls by e), so Gauss-Legendre in u samples the steep end densely.
// share_at_kinks: the pieces between kinks share the rule's node count in proportion to their
// length in u (at least 4 each) instead of taking the rule each. For an in-scatter integral,
// whose integrand holds the kinked densities only inside columns (transmittances, smooth to
// first order across the ozone layer's kinks): the cuts keep the quadrature's order, and the
// ray costs about as many nodes as one without the layer.
void add_graded_ray_nodes(const AtmosphereParams& params, double r, double mu, double t_a, double t_b,
                          const GaussLegendre& rule, std::vector<RayNode>& nodes, bool share_at_kinks = false);

// Adds the distances in (0, d) where the ray (r, mu) crosses the sphere of radius `radius`.
void add_sphere_crossings(double r, double mu, double d, double radius, std::vector<double>& edges);

}  // namespace atmolut::detail
