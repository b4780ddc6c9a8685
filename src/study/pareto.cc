#include "study/pareto.h"

#include <algorithm>
#include <cmath>

namespace mdvae {

std::vector<size_t> ParetoFront(const std::vector<ParetoPoint>& points) {
  std::vector<size_t> front;
  for (size_t i = 0; i < points.size(); ++i) {
    const ParetoPoint& p = points[i];
    if (!std::isfinite(p.cost) || !std::isfinite(p.error)) continue;
    bool dominated = false;
    for (size_t j = 0; j < points.size() && !dominated; ++j) {
      const ParetoPoint& q = points[j];
      if (j == i || !std::isfinite(q.cost) || !std::isfinite(q.error)) continue;
      const bool no_worse = q.cost <= p.cost && q.error <= p.error;
      const bool better = q.cost < p.cost || q.error < p.error;
      dominated = no_worse && (better || j < i);  // an exact duplicate: the first stays
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) {
    return points[a].cost < points[b].cost || (points[a].cost == points[b].cost && a < b);
  });
  return front;
}

}  // namespace mdvae
