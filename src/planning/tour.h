// The visiting order of a tour (private to src/planning), from the certified chain costs.
#pragma once

#include <vector>

namespace revisit::planning::detail {

/// The visiting order of a tour (indices into the targets) that minimises the total chain
/// cost, cost[0][j + 1] from the start and cost[i + 1][j + 1] between targets: exact over
/// all orders (dynamic programming over subsets) up to 8 targets; beyond, nearest neighbour
/// then 2-opt (a heuristic: not always the cheapest). Empty if no order has a finite cost.
std::vector<int> tour_order(const std::vector<std::vector<double>>& cost);

}  // namespace revisit::planning::detail
