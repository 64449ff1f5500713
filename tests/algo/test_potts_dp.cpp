// 1-D Potts DP against exhaustive search over all labelings.
#include "algo/photo/potts_dp.h"

#include "model/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace fenestra {
namespace {

double bruteForceOptimum(const std::vector<double>& cost, int n, int k, double lambda) {
    std::vector<int> labels(static_cast<std::size_t>(n), 0);
    double best = std::numeric_limits<double>::infinity();
    while (true) {
        best = std::min(best, pottsEnergy(cost, k, labels, lambda));
        int i = 0;
        while (i < n && ++labels[static_cast<std::size_t>(i)] == k) labels[static_cast<std::size_t>(i++)] = 0;
        if (i == n) break;
    }
    return best;
}

TEST(PottsDp, EqualsExhaustiveSearch) {
    for (unsigned seed = 1; seed <= 400; ++seed) {
        std::mt19937 rng(seed);
        const int n = 1 + static_cast<int>(seed % 8);
        const int k = 1 + static_cast<int>((seed / 8) % 4);
        const bool integers = seed % 2 == 0;  // integer costs: ties and exact sums
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::uniform_int_distribution<int> ui(0, 3);
        std::vector<double> cost(static_cast<std::size_t>(n) * k);
        for (double& c : cost) c = integers ? ui(rng) : u(rng);
        const double lambda = integers ? static_cast<double>(seed % 3) : u(rng);
        SCOPED_TRACE(seed);
        const std::vector<int> labels = pottsLabel(cost, n, k, lambda);
        ASSERT_EQ(labels.size(), static_cast<std::size_t>(n));
        for (int l : labels) ASSERT_TRUE(l >= 0 && l < k);
        EXPECT_NEAR(pottsEnergy(cost, k, labels, lambda), bruteForceOptimum(cost, n, k, lambda), 1e-12);
    }
}

TEST(PottsDp, LambdaZeroIsPerRowArgminAndLargeLambdaIsConstant) {
    const std::vector<double> cost = {0, 1, 1, 0, 0, 1, 1, 0};  // 4 rows, 2 labels
    EXPECT_EQ(pottsLabel(cost, 4, 2, 0.0), (std::vector<int>{0, 1, 0, 1}));
    EXPECT_EQ(pottsLabel(cost, 4, 2, 100.0), (std::vector<int>{0, 0, 0, 0}));  // tie 2 vs 2 -> label 0
}

TEST(PottsDp, TiesKeepTheLabel) {
    // Switching to label 1 for the last row saves exactly lambda: no split.
    const std::vector<double> cost = {0, 5, 1, 0};
    EXPECT_EQ(pottsLabel(cost, 2, 2, 1.0), (std::vector<int>{0, 0}));
    EXPECT_EQ(pottsLabel(cost, 2, 2, 0.5), (std::vector<int>{0, 1}));
}

TEST(PottsDp, ChainsAreIndependent) {
    // Two chains; the second one on its own prefers label 1 throughout. Solving the stacked
    // problem must equal solving each chain alone (no smoothness across the boundary).
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int k = 3;
    const std::vector<int> lens = {5, 1, 7};
    std::vector<double> cost(13 * k);
    for (double& c : cost) c = u(rng);
    const std::vector<int> all = pottsLabelChains(cost, k, lens, 0.4);
    std::size_t row = 0;
    for (int len : lens) {
        std::vector<double> sub(cost.begin() + static_cast<std::ptrdiff_t>(row * k),
                                cost.begin() + static_cast<std::ptrdiff_t>((row + len) * k));
        const std::vector<int> alone = pottsLabel(sub, len, k, 0.4);
        EXPECT_EQ(std::vector<int>(all.begin() + static_cast<std::ptrdiff_t>(row),
                                   all.begin() + static_cast<std::ptrdiff_t>(row + len)),
                  alone);
        row += static_cast<std::size_t>(len);
    }
}

TEST(PottsDp, BadInput) {
    const std::vector<double> cost = {0, 1, 1, 0};
    EXPECT_THROW(pottsLabel(cost, 0, 2, 1.0), InvalidArgumentError);
    EXPECT_THROW(pottsLabel(cost, 2, 0, 1.0), InvalidArgumentError);
    EXPECT_THROW(pottsLabel(cost, 3, 2, 1.0), InvalidArgumentError);
    EXPECT_THROW(pottsLabel(cost, 2, 2, -1.0), InvalidArgumentError);
    EXPECT_THROW(pottsLabel(cost, 2, 2, std::nan("")), InvalidArgumentError);
    const std::vector<int> badLens = {1, 0};
    EXPECT_THROW(pottsLabelChains(cost, 2, badLens, 1.0), InvalidArgumentError);
    const std::vector<double> nanCost = {0, std::nan(""), 1, 0};
    EXPECT_THROW(pottsLabel(nanCost, 2, 2, 1.0), InvalidArgumentError);
}

}  // namespace
}  // namespace fenestra
