// Exact WPGMA (nearest-neighbour chain) against the naive O(n^3) procedure it must reproduce.
#include "algo/photo/wpgma.h"

#include "model/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <tuple>
#include <vector>

namespace fenestra {
namespace {

// Reference: repeatedly merge the globally closest pair of active clusters under the documented
// strict order (distance, smaller leaf, larger leaf), recomputing the matrix naively.
Linkage naiveWpgma(const std::vector<double>& dist, int n) {
    std::vector<std::vector<double>> d(n, std::vector<double>(n));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) d[i][j] = dist[static_cast<std::size_t>(i) * n + j];
    std::vector<int> leaf(n), id(n), size(n, 1);
    std::vector<bool> active(n, true);
    for (int i = 0; i < n; ++i) leaf[i] = id[i] = i;
    Linkage out;
    out.leafCount = n;
    for (int step = 0; step < n - 1; ++step) {
        int bi = -1, bj = -1;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                if (i == j || !active[i] || !active[j] || leaf[i] > leaf[j]) continue;
                if (bi < 0 || std::make_tuple(d[i][j], leaf[i], leaf[j]) < std::make_tuple(d[bi][bj], leaf[bi], leaf[bj])) {
                    bi = i;
                    bj = j;
                }
            }
        out.merges.push_back({id[bi], id[bj], d[bi][bj], size[bi] + size[bj]});
        for (int c = 0; c < n; ++c)
            if (active[c] && c != bi && c != bj) d[bi][c] = d[c][bi] = (d[bi][c] + d[bj][c]) / 2.0;
        active[bj] = false;
        id[bi] = n + step;
        size[bi] += size[bj];
    }
    return out;
}

std::vector<double> randomMatrix(int n, std::mt19937& rng, int levels) {
    // levels > 0: integer distances in [0, levels) -> many ties, all averages exact in double.
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> ui(0, std::max(0, levels - 1));
    std::vector<double> d(static_cast<std::size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            d[static_cast<std::size_t>(i) * n + j] = d[static_cast<std::size_t>(j) * n + i] =
                levels > 0 ? ui(rng) : u(rng);
    return d;
}

void expectSame(const Linkage& a, const Linkage& b, bool exact) {
    ASSERT_EQ(a.leafCount, b.leafCount);
    ASSERT_EQ(a.merges.size(), b.merges.size());
    for (std::size_t i = 0; i < a.merges.size(); ++i) {
        EXPECT_EQ(a.merges[i].a, b.merges[i].a) << "merge " << i;
        EXPECT_EQ(a.merges[i].b, b.merges[i].b) << "merge " << i;
        EXPECT_EQ(a.merges[i].size, b.merges[i].size) << "merge " << i;
        if (exact)
            EXPECT_EQ(a.merges[i].height, b.merges[i].height) << "merge " << i;
        else
            EXPECT_NEAR(a.merges[i].height, b.merges[i].height, 1e-12) << "merge " << i;
    }
}

TEST(Wpgma, EqualsNaiveOnRandomDistances) {
    for (unsigned seed = 1; seed <= 200; ++seed) {
        std::mt19937 rng(seed);
        const int n = 1 + static_cast<int>(seed % 40);
        const auto d = randomMatrix(n, rng, 0);
        SCOPED_TRACE(seed);
        expectSame(wpgmaLinkage(d, n), naiveWpgma(d, n), false);
    }
}

TEST(Wpgma, EqualsNaiveBitForBitWithTies) {
    // Small integer distances: ties everywhere, and n <= 14 keeps every average exact in double,
    // so the two procedures must agree exactly, including the tie-breaking.
    for (unsigned seed = 1; seed <= 500; ++seed) {
        std::mt19937 rng(seed);
        const int n = 2 + static_cast<int>(seed % 13);
        const int levels = 1 + static_cast<int>(seed % 4);  // 1 level = all distances equal
        const auto d = randomMatrix(n, rng, levels);
        SCOPED_TRACE(seed);
        expectSame(wpgmaLinkage(d, n), naiveWpgma(d, n), true);
        for (int k = 1; k <= n; ++k) {
            // The cut of both dendrograms is the same partition.
            EXPECT_EQ(cutLinkage(wpgmaLinkage(d, n), k), cutLinkage(naiveWpgma(d, n), k));
        }
    }
}

TEST(Wpgma, WeightedAverageUpdateIsNotUpgma) {
    // Points 0,1 at distance 1; 2 joins {0,1} at 2; 3 is 10 from 0 and 1, 4 from 2.
    // WPGMA: d({0,1,2},3) = ((10+10)/2 + 4)/2 = 7 (UPGMA would give (10+10+4)/3 = 8).
    const int n = 4;
    std::vector<double> d = {0, 1, 2, 10,  //
                             1, 0, 2, 10,  //
                             2, 2, 0, 4,   //
                             10, 10, 4, 0};
    const Linkage l = wpgmaLinkage(d, n);
    ASSERT_EQ(l.merges.size(), 3u);
    EXPECT_EQ(l.merges[0], (LinkageMerge{0, 1, 1.0, 2}));
    EXPECT_EQ(l.merges[1], (LinkageMerge{4, 2, 2.0, 3}));
    EXPECT_EQ(l.merges[2], (LinkageMerge{5, 3, 7.0, 4}));
}

TEST(Wpgma, CutLabelsAreCanonical) {
    // Two tight groups {1,3} and {0,2}: labels by first appearance, so leaf 0 gets label 0.
    const int n = 4;
    std::vector<double> d(16, 5.0);
    for (int i = 0; i < 4; ++i) d[i * 4 + i] = 0;
    d[1 * 4 + 3] = d[3 * 4 + 1] = 0.1;
    d[0 * 4 + 2] = d[2 * 4 + 0] = 0.2;
    const Linkage l = wpgmaLinkage(d, n);
    EXPECT_EQ(cutLinkage(l, 2), (std::vector<int>{0, 1, 0, 1}));
    EXPECT_EQ(cutLinkage(l, 1), (std::vector<int>{0, 0, 0, 0}));
    EXPECT_EQ(cutLinkage(l, 4), (std::vector<int>{0, 1, 2, 3}));
}

TEST(Wpgma, MinSizeCutSkipsOutliers) {
    // Leaves 0..3 tight, 4..7 tight, 8 an outlier far from all: the plain cut at 2 isolates 8,
    // the min-size cut (3 leaves) returns the two real groups and marks 8 with -1.
    const int n = 9;
    std::vector<double> d(81, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (i == j) continue;
            const bool same = (i < 4) == (j < 4);
            d[i * n + j] = (i == 8 || j == 8) ? 9.0 : same ? 0.1 * (1 + (i + j) % 3) : 2.0;
        }
    const Linkage l = wpgmaLinkage(d, n);
    EXPECT_EQ(cutLinkage(l, 2), (std::vector<int>{0, 0, 0, 0, 0, 0, 0, 0, 1}));
    EXPECT_EQ(cutLinkageMinSize(l, 2, 3), (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, -1}));
    EXPECT_THROW(cutLinkageMinSize(l, 2, 0), InvalidArgumentError);
    // No 2 clusters of 5 leaves exist: falls back to the plain cut.
    EXPECT_EQ(cutLinkageMinSize(l, 2, 5), cutLinkage(l, 2));
    // minSize 1 is the plain cut, on random inputs too.
    for (unsigned seed = 1; seed <= 50; ++seed) {
        std::mt19937 rng(seed);
        const int m = 2 + static_cast<int>(seed % 20);
        const auto r = randomMatrix(m, rng, 0);
        const Linkage lr = wpgmaLinkage(r, m);
        for (int k = 1; k <= m; ++k) EXPECT_EQ(cutLinkageMinSize(lr, k, 1), cutLinkage(lr, k));
    }
}

TEST(Wpgma, BadInput) {
    std::vector<double> d(4, 0.0);
    EXPECT_THROW(wpgmaLinkage(d, 0), InvalidArgumentError);
    EXPECT_THROW(wpgmaLinkage(d, 3), InvalidArgumentError);
    d[1] = d[2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(wpgmaLinkage(d, 2), InvalidArgumentError);
    std::vector<double> ok = {0, 1, 1, 0};
    const Linkage l = wpgmaLinkage(ok, 2);
    EXPECT_THROW(cutLinkage(l, 0), InvalidArgumentError);
    EXPECT_THROW(cutLinkage(l, 3), InvalidArgumentError);
    EXPECT_EQ(wpgmaLinkage(std::vector<double>{0.0}, 1).merges.size(), 0u);
}

}  // namespace
}  // namespace fenestra
