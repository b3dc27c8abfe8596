#pragma once
// The average over the sun's disk of a transmittance T(mu) seen from radius r: the disk is
// taken flat (its angular radius is small), each horizontal chord weighted by its length, the
// part below the horizon contributing 0. With y = cos(phi) for the chord's offset from the
// centre in units of the angular radius the integral is smooth in phi, so a short Gauss-Legendre
// rule on the visible range of phi converges fast (internal header).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "atmolut/geometry.h"
#include "quadrature.h"

namespace atmolut::detail {

template <class V, class TransmittanceOfMu>
V sun_disk_average(double r, double mu_s, double bottom_radius, double angular_radius,
                   const GaussLegendre& rule, TransmittanceOfMu&& transmittance_of_mu) {
  const double sun_zenith = std::acos(clamp_cosine(mu_s));
  const double horizon_zenith = std::acos(horizon_mu(r, bottom_radius));
  // Chords at offset y (in angular radii, up positive) are visible where y > c.
  const double c = (sun_zenith - horizon_zenith) / angular_radius;
  V sum{};
  if (c >= 1.0) return sum;
  const double phi_max = std::acos(std::max(c, -1.0));
  for (size_t i = 0; i < rule.nodes.size(); ++i) {
    const double phi = 0.5 * phi_max * (rule.nodes[i] + 1.0);
    const double s = std::sin(phi);
    const double zenith = sun_zenith - angular_radius * std::cos(phi);
    sum = sum + transmittance_of_mu(std::cos(zenith)) * (rule.weights[i] * s * s);
  }
  // The chord weights integrate to pi/2 over the whole disk.
  return sum * (0.5 * phi_max / (0.5 * std::numbers::pi));
}

}  // namespace atmolut::detail
