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

// Adds the distances in (0, d) where the ray (r, mu) crosses the sphere of radius `radius`.
void add_sphere_crossings(double r, double mu, double d, double radius, std::vector<double>& edges);

}  // namespace atmolut::detail
