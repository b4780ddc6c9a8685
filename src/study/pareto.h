// The Pareto front of a set of (cost, error) points, both to be minimised: the points no other
// point beats on one without losing on the other.
#pragma once

#include <cstddef>
#include <vector>

namespace mdvae {

struct ParetoPoint {
  double cost;   // e.g. ms per frame
  double error;  // e.g. MPJPE (mm)
};

// Indices of the non-dominated points, by increasing cost. j dominates i when
// cost_j <= cost_i and error_j <= error_i with one of them strict; of exact duplicates the
// first is kept. Points with a non-finite coordinate are never on the front.
std::vector<size_t> ParetoFront(const std::vector<ParetoPoint>& points);

}  // namespace mdvae
