#pragma once
// Exact 1-D Potts labelling by dynamic programming (Musialski et al. 2012, Sec. 4.1, after
// Veksler/Criminisi [VC08]): for a chain of n stages and k labels, minimise
//   E(f) = sum_x cost(x, f_x) + lambda * #{x : f_x != f_{x+1}}
// globally in O(n·k) time (the "min trick": the best predecessor that changes label is the overall
// minimum of the previous stage plus lambda, so each stage costs O(k), not O(k^2)).
//
// Ties are broken deterministically: keeping the previous label wins over changing it, a smaller
// label wins over a larger one (also for the last stage).

#include <span>
#include <vector>

namespace fenestra {

/// `cost` is n×k, row-major (cost[x*k + l] = data cost of label l at stage x). Returns n labels.
/// Throws InvalidArgumentError if n < 1, k < 1, cost.size() != n*k, lambda is negative or not
/// finite, or a cost is not finite.
std::vector<int> pottsLabel(std::span<const double> cost, int n, int k, double lambda);

/// Several independent chains stacked in one cost matrix: chain c covers the next chainLengths[c]
/// rows. There is no smoothness term between the last stage of one chain and the first of the
/// next. Throws like pottsLabel, and if a chain length is < 1 or the lengths do not sum to the
/// number of rows of `cost`.
std::vector<int> pottsLabelChains(std::span<const double> cost, int k, std::span<const int> chainLengths,
                                  double lambda);

/// E(f) for a labelling of one chain (used by tests and to report the optimum).
double pottsEnergy(std::span<const double> cost, int k, std::span<const int> labels, double lambda);

}  // namespace fenestra
