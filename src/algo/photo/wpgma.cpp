#include "algo/photo/wpgma.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <queue>
#include <string>
#include <tuple>

namespace fenestra {
namespace {

// A raw merge as the chain performs it: the two merged working slots are identified by their
// smallest leaf indices (unique among active clusters), and by the chain-order merges that formed
// them (-1 for a leaf), so the dendrogram can be re-ordered without losing parent/child relations.
struct ChainMerge {
    int leafA = 0;  // smaller leaf index of the two children
    int leafB = 0;
    double height = 0.0;
    int childA = -1;  // index into the chain-merge list, -1 = leaf
    int childB = -1;
    int size = 0;
};

}  // namespace

namespace {
void checkSize(std::size_t size, int n) {
    if (n < 1) throw InvalidArgumentError("wpgma: need at least one observation, got " + std::to_string(n));
    const std::size_t N = static_cast<std::size_t>(n);
    if (size != N * N)
        throw InvalidArgumentError("wpgma: distance matrix has " + std::to_string(size) + " entries, expected " +
                                   std::to_string(N * N));
}
void checkFinite(double v, std::size_t i, std::size_t j) {
    if (!std::isfinite(v))
        throw InvalidArgumentError("wpgma: distance (" + std::to_string(i) + ", " + std::to_string(j) +
                                   ") is not finite");
}
}  // namespace

Linkage wpgmaLinkage(std::span<const double> distances, int n) {
    checkSize(distances.size(), n);
    const std::size_t N = static_cast<std::size_t>(n);
    std::vector<double> d(N * N, 0.0);
    for (std::size_t i = 0; i < N; ++i)
        for (std::size_t j = i + 1; j < N; ++j) {
            const double v = distances[i * N + j];
            checkFinite(v, i, j);
            d[i * N + j] = v;
            d[j * N + i] = v;
        }
    return wpgmaLinkageInPlace(d, n);
}

namespace {
template <typename T>
Linkage nnChain(std::span<T> d, int n) {
    checkSize(d.size(), n);
    const std::size_t N = static_cast<std::size_t>(n);
    for (std::size_t i = 0; i < N; ++i)
        for (std::size_t j = i + 1; j < N; ++j) checkFinite(d[i * N + j], i, j);
    // Slot i holds the active cluster whose smallest leaf is i; a merged cluster keeps the slot of
    // its part with the smaller leaf, so a slot index IS the cluster's tie-break leaf index.
    std::vector<int> active(N);
    std::iota(active.begin(), active.end(), 0);
    std::vector<int> position(N);  // slot -> index in `active`
    std::iota(position.begin(), position.end(), 0);
    std::vector<int> formedBy(N, -1);  // slot -> chain merge that formed it
    std::vector<int> sizes(N, 1);

    // Strict total order on pairs (a,b) of active slots: (distance, min slot, max slot).
    auto less = [&](T da, int a1, int a2, T db, int b1, int b2) {
        if (da != db) return da < db;
        return std::minmax(a1, a2) < std::minmax(b1, b2);
    };

    std::vector<ChainMerge> chainMerges;
    chainMerges.reserve(N > 0 ? N - 1 : 0);
    std::vector<int> chain;
    chain.reserve(N);
    while (active.size() > 1) {
        if (chain.empty()) chain.push_back(*std::min_element(active.begin(), active.end()));
        const int a = chain.back();
        const T* row = d.data() + static_cast<std::size_t>(a) * N;
        int best = -1;
        T bestD = 0;
        for (int c : active) {
            if (c == a) continue;
            if (best < 0 || less(row[c], a, c, bestD, a, best)) {
                best = c;
                bestD = row[c];
            }
        }
        if (chain.size() >= 2 && best == chain[chain.size() - 2]) {
            chain.pop_back();
            chain.pop_back();
            const int s = std::min(a, best);  // surviving slot keeps the smaller leaf index
            const int t = std::max(a, best);
            ChainMerge m;
            m.leafA = s;
            m.leafB = t;
            m.height = bestD;
            m.childA = formedBy[s];
            m.childB = formedBy[t];
            m.size = sizes[s] + sizes[t];
            chainMerges.push_back(m);
            // Remove t from the active list (swap with last).
            const int pt = position[t];
            active[pt] = active.back();
            position[active[pt]] = pt;
            active.pop_back();
            T* rs = d.data() + static_cast<std::size_t>(s) * N;
            const T* rt = d.data() + static_cast<std::size_t>(t) * N;
            for (int c : active) {
                if (c == s) continue;
                const T v = (rs[c] + rt[c]) / T(2);  // WPGMA update
                rs[c] = v;
                d[static_cast<std::size_t>(c) * N + s] = v;
            }
            formedBy[s] = static_cast<int>(chainMerges.size()) - 1;
            sizes[s] = m.size;
        } else {
            chain.push_back(best);
        }
    }

    // Re-order into the greedy order: smallest (height, leafA, leafB) first among the merges whose
    // children already exist. In exact arithmetic the plain sort already respects parents; the
    // topological constraint only guards against rounding in the averages.
    const std::size_t M = chainMerges.size();
    std::vector<int> pendingChildren(M, 0);
    std::vector<int> parentOf(M, -1);
    for (std::size_t i = 0; i < M; ++i) {
        for (int c : {chainMerges[i].childA, chainMerges[i].childB})
            if (c >= 0) {
                ++pendingChildren[i];
                parentOf[static_cast<std::size_t>(c)] = static_cast<int>(i);
            }
    }
    auto key = [&](int i) {
        const ChainMerge& m = chainMerges[static_cast<std::size_t>(i)];
        return std::make_tuple(m.height, m.leafA, m.leafB);
    };
    auto greater = [&](int x, int y) { return key(x) > key(y); };
    std::priority_queue<int, std::vector<int>, decltype(greater)> ready(greater);
    for (std::size_t i = 0; i < M; ++i)
        if (pendingChildren[i] == 0) ready.push(static_cast<int>(i));

    Linkage out;
    out.leafCount = n;
    out.merges.reserve(M);
    std::vector<int> clusterOfLeaf(N);  // tie-break leaf -> current SciPy cluster id
    std::iota(clusterOfLeaf.begin(), clusterOfLeaf.end(), 0);
    while (!ready.empty()) {
        const int i = ready.top();
        ready.pop();
        const ChainMerge& m = chainMerges[static_cast<std::size_t>(i)];
        LinkageMerge lm;
        lm.a = clusterOfLeaf[static_cast<std::size_t>(m.leafA)];
        lm.b = clusterOfLeaf[static_cast<std::size_t>(m.leafB)];
        lm.height = m.height;
        lm.size = m.size;
        clusterOfLeaf[static_cast<std::size_t>(m.leafA)] = n + static_cast<int>(out.merges.size());
        out.merges.push_back(lm);
        const int p = parentOf[static_cast<std::size_t>(i)];
        if (p >= 0 && --pendingChildren[static_cast<std::size_t>(p)] == 0) ready.push(p);
    }
    return out;
}
}  // namespace

Linkage wpgmaLinkageInPlace(std::span<double> d, int n) { return nnChain(d, n); }
Linkage wpgmaLinkageInPlace(std::span<float> d, int n) { return nnChain(d, n); }

std::vector<int> cutLinkage(const Linkage& linkage, int k) {
    const int n = linkage.leafCount;
    if (k < 1 || k > n)
        throw InvalidArgumentError("wpgma: cannot cut " + std::to_string(n) + " observations into " +
                                   std::to_string(k) + " clusters");
    if (linkage.merges.size() + 1 != static_cast<std::size_t>(n))
        throw InvalidArgumentError("wpgma: linkage of " + std::to_string(n) + " leaves has " +
                                   std::to_string(linkage.merges.size()) + " merges, expected n-1");
    // Union-find over cluster ids 0..2n-2; apply the first n-k merges.
    std::vector<int> parent(static_cast<std::size_t>(2 * n - 1));
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[static_cast<std::size_t>(x)] != x) {
            parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
            x = parent[static_cast<std::size_t>(x)];
        }
        return x;
    };
    for (int i = 0; i < n - k; ++i) {
        const LinkageMerge& m = linkage.merges[static_cast<std::size_t>(i)];
        parent[static_cast<std::size_t>(find(m.a))] = n + i;
        parent[static_cast<std::size_t>(find(m.b))] = n + i;
    }
    std::vector<int> labels(static_cast<std::size_t>(n), -1);
    std::vector<int> labelOfRoot(parent.size(), -1);
    int next = 0;
    for (int i = 0; i < n; ++i) {
        const int r = find(i);
        if (labelOfRoot[static_cast<std::size_t>(r)] < 0) labelOfRoot[static_cast<std::size_t>(r)] = next++;
        labels[static_cast<std::size_t>(i)] = labelOfRoot[static_cast<std::size_t>(r)];
    }
    return labels;
}

std::vector<int> cutLinkageMinSize(const Linkage& linkage, int k, int minSize) {
    const int n = linkage.leafCount;
    if (minSize < 1) throw InvalidArgumentError("wpgma: minimum cluster size must be >= 1, got " + std::to_string(minSize));
    std::vector<int> plain = cutLinkage(linkage, k);  // validates k and the linkage
    if (minSize == 1 || n == 1) return plain;
    auto sizeOf = [&](int c) { return c < n ? 1 : linkage.merges[static_cast<std::size_t>(c - n)].size; };
    // Current clusters: undo merges from the top while fewer than k of them are big.
    std::vector<char> current(static_cast<std::size_t>(2 * n - 1), 0);
    current[static_cast<std::size_t>(2 * n - 2)] = 1;
    int big = sizeOf(2 * n - 2) >= minSize ? 1 : 0;
    for (int m = n - 2; m >= 0 && big < k; --m) {
        const int c = n + m;
        if (!current[static_cast<std::size_t>(c)]) continue;  // inside a small cluster: stays merged
        if (sizeOf(c) < minSize) continue;
        current[static_cast<std::size_t>(c)] = 0;
        --big;
        for (int child : {linkage.merges[static_cast<std::size_t>(m)].a, linkage.merges[static_cast<std::size_t>(m)].b}) {
            current[static_cast<std::size_t>(child)] = 1;
            if (sizeOf(child) >= minSize) ++big;
        }
    }
    if (big < k) return plain;
    // Label the leaves: walk down from each big current cluster.
    std::vector<int> owner(static_cast<std::size_t>(2 * n - 1), -1);  // cluster -> big current ancestor
    for (int c = 2 * n - 2; c >= 0; --c) {
        if (current[static_cast<std::size_t>(c)] && sizeOf(c) >= minSize) owner[static_cast<std::size_t>(c)] = c;
        if (c >= n && owner[static_cast<std::size_t>(c)] >= 0) {
            const LinkageMerge& m = linkage.merges[static_cast<std::size_t>(c - n)];
            owner[static_cast<std::size_t>(m.a)] = owner[static_cast<std::size_t>(c)];
            owner[static_cast<std::size_t>(m.b)] = owner[static_cast<std::size_t>(c)];
        }
    }
    std::vector<int> labels(static_cast<std::size_t>(n), -1);
    std::vector<int> labelOf(static_cast<std::size_t>(2 * n - 1), -1);
    int next = 0;
    for (int i = 0; i < n; ++i) {
        const int o = owner[static_cast<std::size_t>(i)];
        if (o < 0) continue;
        if (labelOf[static_cast<std::size_t>(o)] < 0) labelOf[static_cast<std::size_t>(o)] = next++;
        labels[static_cast<std::size_t>(i)] = labelOf[static_cast<std::size_t>(o)];
    }
    return labels;
}

}  // namespace fenestra
