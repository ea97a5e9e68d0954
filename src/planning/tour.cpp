#include "tour.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace revisit::planning::detail {

std::vector<int> tour_order(const std::vector<std::vector<double>>& cost) {
  const int m = static_cast<int>(cost.size()) - 1;
  auto total = [&](const std::vector<int>& order) {
    double c = 0;
    int from = 0;
    for (int t : order) c += cost[from][t + 1], from = t + 1;
    return c;
  };
  std::vector<int> order;
  if (m <= 8) {
    const int full = (1 << m) - 1;
    std::vector<std::vector<double>> best(full + 1,
                                          std::vector<double>(m, std::numeric_limits<double>::infinity()));
    std::vector<std::vector<int>> previous(full + 1, std::vector<int>(m, -1));
    for (int j = 0; j < m; ++j) best[1 << j][j] = cost[0][j + 1];
    for (int mask = 1; mask <= full; ++mask)
      for (int j = 0; j < m; ++j) {
        if (!(mask & (1 << j)) || !std::isfinite(best[mask][j])) continue;
        for (int k = 0; k < m; ++k) {
          if (mask & (1 << k)) continue;
          const double c = best[mask][j] + cost[j + 1][k + 1];
          if (c < best[mask | (1 << k)][k]) best[mask | (1 << k)][k] = c, previous[mask | (1 << k)][k] = j;
        }
      }
    int last = -1;
    for (int j = 0; j < m; ++j)
      if (std::isfinite(best[full][j]) && (last < 0 || best[full][j] < best[full][last])) last = j;
    if (last < 0) return {};
    for (int mask = full, j = last; j >= 0;) {
      order.push_back(j);
      const int p = previous[mask][j];
      mask &= ~(1 << j);
      j = p;
    }
    std::reverse(order.begin(), order.end());
    return order;
  }
  std::vector<bool> used(m, false);
  for (int from = 0, step = 0; step < m; ++step) {
    int next = -1;
    for (int j = 0; j < m; ++j)
      if (!used[j] && std::isfinite(cost[from][j + 1]) &&
          (next < 0 || cost[from][j + 1] < cost[from][next + 1]))
        next = j;
    if (next < 0) return {};
    used[next] = true;
    order.push_back(next);
    from = next + 1;
  }
  for (bool better = true; better;) {
    better = false;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        std::vector<int> o = order;
        std::reverse(o.begin() + i, o.begin() + j + 1);
        if (total(o) < total(order) - 1e-9) order = o, better = true;
      }
  }
  return order;
}

}  // namespace revisit::planning::detail
