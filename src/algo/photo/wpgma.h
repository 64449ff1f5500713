#pragma once
// Exact WPGMA ("weighted average", McQuitty) agglomerative clustering, as used by the automatic
// façade split of Musialski et al. 2012, Sec. 4.1: when clusters s and t merge into p, the distance
// of p to any other cluster q is d(p,q) = (d(s,q) + d(t,q)) / 2.
//
// WPGMA is a reducible linkage, so the nearest-neighbour-chain algorithm yields exactly the
// dendrogram of the naive "merge the globally closest pair, then recompute" procedure, in O(n^2)
// time and O(n^2) memory.
//
// Ties are broken deterministically by a strict total order on cluster pairs: pairs compare by
// (distance, smaller leaf index, larger leaf index), where a cluster's leaf index is the smallest
// input index it contains. Under this order the naive procedure is unique, and the
// nearest-neighbour chain reproduces it (the order stays reducible because a merged cluster keeps
// the leaf index of its smaller part). The result equals the naive procedure bit for bit whenever the
// averages are exact in double precision (e.g. small integer distances); otherwise the two can only
// differ by the rounding of the order in which averages are formed.

#include <span>
#include <vector>

namespace fenestra {

/// One merge of the dendrogram. Cluster ids follow SciPy: leaves are 0..n-1, merge i creates
/// cluster n+i. `a` is the child whose smallest leaf index is smaller.
struct LinkageMerge {
    int a = 0;
    int b = 0;
    double height = 0.0;  // WPGMA distance between the two children when they merged
    int size = 0;         // number of leaves in the new cluster
    friend bool operator==(const LinkageMerge&, const LinkageMerge&) = default;
};

/// The n-1 merges in the order the naive greedy procedure performs them (non-decreasing height).
struct Linkage {
    int leafCount = 0;
    std::vector<LinkageMerge> merges;
};

/// `distances` is a full symmetric n×n matrix, row-major (the diagonal is ignored; only the upper
/// triangle j > i is read). Throws InvalidArgumentError if n < 1, if distances.size() != n*n or if
/// an entry is NaN or infinite.
Linkage wpgmaLinkage(std::span<const double> distances, int n);

/// The same, using `distances` (full symmetric n×n, both triangles filled) as the working matrix:
/// no copy, the content is destroyed. Throws like wpgmaLinkage.
Linkage wpgmaLinkageInPlace(std::span<double> distances, int n);
/// Single precision working matrix (half the memory traffic; the auto-split's distances are
/// float anyway). Same algorithm and tie rule, averages rounded to float.
Linkage wpgmaLinkageInPlace(std::span<float> distances, int n);

/// Cuts the dendrogram where exactly k clusters remain (undoes the last k-1 merges) and returns the
/// cluster label of each leaf, numbered 0..k-1 by first appearance in leaf order.
/// Throws InvalidArgumentError if k < 1 or k > leafCount.
std::vector<int> cutLinkage(const Linkage& linkage, int k);

/// Outlier-robust cut: undoes merges from the top (last merge first) until k clusters of at least
/// minSize leaves exist; leaves of the smaller clusters split off on the way get label -1. The k
/// clusters are numbered 0..k-1 by first appearance in leaf order. With minSize = 1 this is
/// cutLinkage. If k clusters of that size never appear, falls back to cutLinkage(linkage, k).
/// Throws InvalidArgumentError if k < 1, k > leafCount or minSize < 1.
std::vector<int> cutLinkageMinSize(const Linkage& linkage, int k, int minSize);

}  // namespace fenestra
