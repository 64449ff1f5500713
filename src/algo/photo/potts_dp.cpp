#include "algo/photo/potts_dp.h"

#include "model/error.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>

namespace fenestra {
namespace {

void checkCommon(std::span<const double> cost, int k, double lambda) {
    if (k < 1) throw InvalidArgumentError("potts: need at least one label, got k=" + std::to_string(k));
    if (!std::isfinite(lambda) || lambda < 0.0)
        throw InvalidArgumentError("potts: lambda must be finite and >= 0, got " + std::to_string(lambda));
    for (std::size_t i = 0; i < cost.size(); ++i)
        if (!std::isfinite(cost[i]))
            throw InvalidArgumentError("potts: data cost " + std::to_string(i) + " is not finite");
}

// One chain, no validation. `from[x*k+l]` = label of stage x-1 on the best path ending in l at x.
void solveChain(const double* cost, int n, int k, double lambda, int* labels, std::vector<double>& acc,
                std::vector<double>& next, std::vector<std::int32_t>& from) {
    const std::size_t K = static_cast<std::size_t>(k);
    from.assign(static_cast<std::size_t>(n) * K, 0);
    acc.assign(cost, cost + K);
    next.resize(K);
    for (int x = 1; x < n; ++x) {
        int argMin = 0;
        for (int l = 1; l < k; ++l)
            if (acc[static_cast<std::size_t>(l)] < acc[static_cast<std::size_t>(argMin)]) argMin = l;
        const double switchCost = acc[static_cast<std::size_t>(argMin)] + lambda;
        const double* c = cost + static_cast<std::size_t>(x) * K;
        std::int32_t* f = from.data() + static_cast<std::size_t>(x) * K;
        for (int l = 0; l < k; ++l) {
            const double stay = acc[static_cast<std::size_t>(l)];
            // Staying wins ties, so no split is placed unless it strictly lowers the energy.
            if (stay <= switchCost) {
                next[static_cast<std::size_t>(l)] = stay + c[l];
                f[l] = l;
            } else {
                next[static_cast<std::size_t>(l)] = switchCost + c[l];
                f[l] = argMin;
            }
        }
        acc.swap(next);
    }
    int l = 0;
    for (int j = 1; j < k; ++j)
        if (acc[static_cast<std::size_t>(j)] < acc[static_cast<std::size_t>(l)]) l = j;
    for (int x = n - 1; x >= 0; --x) {
        labels[x] = l;
        l = from[static_cast<std::size_t>(x) * K + static_cast<std::size_t>(l)];
    }
}

}  // namespace

std::vector<int> pottsLabel(std::span<const double> cost, int n, int k, double lambda) {
    if (n < 1) throw InvalidArgumentError("potts: need at least one stage, got n=" + std::to_string(n));
    const int len[1] = {n};
    return pottsLabelChains(cost, k, len, lambda);
}

std::vector<int> pottsLabelChains(std::span<const double> cost, int k, std::span<const int> chainLengths,
                                  double lambda) {
    checkCommon(cost, k, lambda);
    if (chainLengths.empty()) throw InvalidArgumentError("potts: no chains given");
    std::size_t total = 0;
    for (int len : chainLengths) {
        if (len < 1) throw InvalidArgumentError("potts: chain of length " + std::to_string(len));
        total += static_cast<std::size_t>(len);
    }
    if (cost.size() != total * static_cast<std::size_t>(k))
        throw InvalidArgumentError("potts: cost matrix has " + std::to_string(cost.size()) + " entries, expected " +
                                   std::to_string(total) + " stages x " + std::to_string(k) + " labels");
    std::vector<int> labels(total, 0);
    std::vector<double> acc, next;
    std::vector<std::int32_t> from;
    std::size_t row = 0;
    for (int len : chainLengths) {
        solveChain(cost.data() + row * static_cast<std::size_t>(k), len, k, lambda, labels.data() + row, acc, next,
                   from);
        row += static_cast<std::size_t>(len);
    }
    return labels;
}

double pottsEnergy(std::span<const double> cost, int k, std::span<const int> labels, double lambda) {
    double e = 0.0;
    for (std::size_t x = 0; x < labels.size(); ++x) {
        e += cost[x * static_cast<std::size_t>(k) + static_cast<std::size_t>(labels[x])];
        if (x > 0 && labels[x] != labels[x - 1]) e += lambda;
    }
    return e;
}

}  // namespace fenestra
