#include "algo/photo/auto_split.h"

#include "algo/photo/image_filters.h"
#include "algo/photo/potts_dp.h"
#include "algo/photo/wpgma.h"
#include "model/error.h"

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace fenestra {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::string rectText(const PixelRect& r) {
    return std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.w) + "," + std::to_string(r.h);
}

// Tuned on the CMP base set (docs/autosplit.md): Paper = absolute lambda; Improved = per 1000 rows.
constexpr double kPaperLambda = 0.25;
constexpr double kImprovedLambda = 0.5;

int oddAtLeastOne(int v) { return std::max(1, v % 2 == 0 ? v + 1 : v); }

// The paper's low-frequency image G, exactly: Gaussian with kernel (w/2 × h/2, made odd) and
// sigma = max(w,h)/10, per channel, reflected borders. The full-resolution separable filter costs
// w·h·(w+h)/2 multiply-adds (≈1 s for 1024×768), hence the decimated evaluation below by default.
ImageRgbF exactLowFrequency(const ImageRgbF& src) {
    const int w = src.width;
    const int h = src.height;
    const double sigma = std::max(w, h) / 10.0;
    return gaussianBlur(src, oddAtLeastOne(w / 2), oddAtLeastOne(h / 2), sigma, sigma);
}

// Region -> P (samples wide, one row per unit being clustered: image rows for Horizontal, image
// columns for Vertical), each resampled to `samples` values per channel along the row. Reads the
// 8-bit image directly, so no full-resolution float copy of the region is ever made (for
// 2048×2048 such a copy alone costs more than the whole split).
template <typename T>
void pooledRows(const T* data, std::size_t rowStride, const PixelRect& r, bool horizontal, int samples, ImageRgbF& out) {
    const int units = horizontal ? r.h : r.w;
    const int length = horizontal ? r.w : r.h;
    const ResamplingTaps taps = resamplingTaps(length, samples, Resampling::Area);
    if (horizontal) {
        out = resampleRows(data + static_cast<std::size_t>(r.y) * rowStride + 3 * static_cast<std::size_t>(r.x), rowStride, units, taps);
    } else {
        // Along the columns without a transposed copy: whole image rows weighted into one output row.
        out = ImageRgbF(samples, units);
        std::vector<float> acc(3 * static_cast<std::size_t>(units));
        for (int j = 0; j < samples; ++j) {
            std::fill(acc.begin(), acc.end(), 0.0f);
            for (int t = taps.begin[j]; t < taps.begin[j + 1]; ++t) {
                const T* src = data + static_cast<std::size_t>(r.y + taps.index[t]) * rowStride + 3 * static_cast<std::size_t>(r.x);
                const float w = taps.weight[t];
                for (int i = 0; i < 3 * units; ++i) acc[static_cast<std::size_t>(i)] += w * src[i];
            }
            for (int x = 0; x < units; ++x) {
                float* dst = out.row(x) + 3 * j;
                dst[0] = acc[3 * static_cast<std::size_t>(x)];
                dst[1] = acc[3 * static_cast<std::size_t>(x) + 1];
                dst[2] = acc[3 * static_cast<std::size_t>(x) + 2];
            }
        }
    }
}

// Subtracts the paper's low-frequency image from the pooled rows P of an oriented region of
// fullWidth × P.rows pixels, evaluated on a grid decimated by s ~ sigma/8: area down, Gaussian of
// matching variance and truncation, bilinear up to P's grid. The variances add up to those of the
// exact filter followed by the pooling: box s²/12 + (s·sigma_s)² + tent s²/6 = sigma² (+ p²/12
// along the row, where the pooling by p = fullWidth/samples already blurred the reference).
// Returns false (P untouched) when the Gaussian is too narrow to decimate (s <= 1).
bool subtractDecimatedLowFrequency(ImageRgbF& P, int fullWidth) {
    const int w = fullWidth;
    const int h = P.height;
    const int kx = oddAtLeastOne(w / 2);
    const int ky = oddAtLeastOne(h / 2);
    const double sigma = std::max(w, h) / 10.0;
    const int s = static_cast<int>(std::floor(sigma / 8.0));
    if (s <= 1) return false;
    const double pool = static_cast<double>(w) / P.width;
    const ImageRgbF down = resize(P, (w + s - 1) / s, (h + s - 1) / s, Resampling::Area);
    const double sigmaX = std::sqrt(std::max(sigma * sigma + pool * pool / 12.0 - s * s / 4.0, 0.25)) / s;
    const double sigmaY = std::sqrt(std::max(sigma * sigma - s * s / 4.0, 0.25)) / s;
    const int kxs = 2 * static_cast<int>(std::lround((kx / 2) / static_cast<double>(s))) + 1;
    const int kys = 2 * static_cast<int>(std::lround((ky / 2) / static_cast<double>(s))) + 1;
    const ImageRgbF up = resize(gaussianBlur(down, kxs, kys, sigmaX, sigmaY), P.width, P.height, Resampling::Linear);
    for (std::size_t i = 0; i < P.data.size(); ++i) P.data[i] -= up.data[i];
    return true;
}

// The oriented, low-pass-free, pooled rows of one region (see pooledRows).
void regionFeatures(const ImageRgb8& image, const PixelRect& r, bool horizontal, int samples, bool exact, ImageRgbF& P) {
    const std::size_t stride = 3 * static_cast<std::size_t>(image.width);
    const int fullWidth = horizontal ? r.w : r.h;
    if (!exact) {
        pooledRows(image.data.data(), stride, r, horizontal, samples, P);
        if (subtractDecimatedLowFrequency(P, fullWidth)) return;
    }
    // Exact (or too small to decimate): full-resolution filter, then pool.
    ImageRgbF f(r.w, r.h);
    for (int y = 0; y < r.h; ++y) std::copy(image.at(r.x, r.y + y), image.at(r.x, r.y + y) + 3 * r.w, f.row(y));
    if (!horizontal) f = transposed(f);
    const ImageRgbF g = exactLowFrequency(f);
    for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] -= g.data[i];
    const PixelRect all{0, 0, f.width, f.height};
    pooledRows(f.data.data(), 3 * static_cast<std::size_t>(f.width), all, true, samples, P);
}

void validate(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
              const AutoSplitParams& p) {
    if (image.empty()) throw InvalidArgumentError("auto-split: the image is empty");
    if (image.data.size() != static_cast<std::size_t>(image.width) * image.height * 3)
        throw InvalidArgumentError("auto-split: image buffer does not match its size");
    if (regions.empty()) throw InvalidArgumentError("auto-split: no region given");
    const bool grid = p.mode == AutoSplitMode::Grid;
    if (p.k < (grid ? 0 : 1))
        throw InvalidArgumentError(std::string("auto-split: k must be >= ") + (grid ? "0 (0 = automatic)" : "1") + ", got " +
                                   std::to_string(p.k));
    if (grid && (!std::isfinite(p.grid.lambda) || p.grid.lambda < 0.0))
        throw InvalidArgumentError("auto-split: lambda must be finite and >= 0, got " + std::to_string(p.grid.lambda));
    if (!std::isfinite(p.lambda) || p.lambda < 0.0)
        throw InvalidArgumentError("auto-split: lambda must be finite and >= 0, got " + std::to_string(p.lambda));
    if (p.featureSamples < 0)
        throw InvalidArgumentError("auto-split: featureSamples must be >= 0, got " + std::to_string(p.featureSamples));
    long long rows = 0;
    for (const PixelRect& r : regions) {
        if (r.w <= 0 || r.h <= 0) throw InvalidArgumentError("auto-split: region " + rectText(r) + " is empty");
        if (r.x < 0 || r.y < 0 || static_cast<long long>(r.x) + r.w > image.width ||
            static_cast<long long>(r.y) + r.h > image.height)
            throw InvalidArgumentError("auto-split: region " + rectText(r) + " is not inside the " +
                                       std::to_string(image.width) + "x" + std::to_string(image.height) + " image");
        rows += dir == SplitDirection::Horizontal ? r.h : r.w;
        if (grid && (dir == SplitDirection::Horizontal ? r.h : r.w) < 3)
            throw InvalidArgumentError("auto-split: region " + rectText(r) + " has fewer than 3 " +
                                       (dir == SplitDirection::Horizontal ? "rows" : "columns"));
    }
    const char* unit = dir == SplitDirection::Horizontal ? "rows" : "columns";
    if (p.k > rows)
        throw InvalidArgumentError("auto-split: k=" + std::to_string(p.k) + " is larger than the " +
                                   std::to_string(rows) + " " + unit + " of the region(s)");
    if (rows > kAutoSplitMaxRows)
        throw InvalidArgumentError("auto-split: " + std::to_string(rows) + " " + unit + " exceed the limit of " +
                                   std::to_string(kAutoSplitMaxRows));
}

SplitResult gridAutoSplit(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
                          const AutoSplitParams& params) {
    const auto t0 = Clock::now();
    GridSplitParams gp = params.grid;
    gp.k = params.k;
    std::vector<GridCandidate> cands = gridSplit(image, regions, dir, gp);
    SplitResult result;
    for (GridCandidate& c : cands) {
        SplitAlternative a;
        a.k = c.k;
        a.score = c.score;
        a.description = std::move(c.description);
        for (std::size_t r = 0; r < regions.size(); ++r) a.regions.push_back({std::move(c.splits[r]), std::move(c.segmentLabels[r])});
        result.alternatives.push_back(std::move(a));
    }
    // Labels numbered by first appearance over the meta-image, as in the other modes.
    for (SplitAlternative& a : result.alternatives) {
        std::vector<int> canon(static_cast<std::size_t>(std::max(1, a.k)) + 1, -1);
        int next = 0;
        for (RegionSplit& rs : a.regions)
            for (int& l : rs.segmentLabels) {
                if (static_cast<std::size_t>(l) >= canon.size()) canon.resize(static_cast<std::size_t>(l) + 1, -1);
                if (canon[static_cast<std::size_t>(l)] < 0) canon[static_cast<std::size_t>(l)] = next++;
                l = canon[static_cast<std::size_t>(l)];
            }
        a.k = std::max(a.k, next);
    }
    result.regions = result.alternatives.front().regions;
    const bool horizontal = dir == SplitDirection::Horizontal;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const int start = horizontal ? regions[r].y : regions[r].x;
        const int len = horizontal ? regions[r].h : regions[r].w;
        const RegionSplit& rs = result.regions[r];
        std::size_t seg = 0;
        for (int i = 0; i < len; ++i) {
            while (seg < rs.splits.size() && start + i >= rs.splits[seg]) ++seg;
            result.rowLabels.push_back(rs.segmentLabels[seg]);
        }
    }
    result.ms.dpMs = msSince(t0);
    result.ms.totalMs = result.ms.dpMs;
    return result;
}

}  // namespace

std::vector<float> lowFrequencyImage(const ImageRgb8& image, bool exact) {
    if (image.empty() || image.data.size() != static_cast<std::size_t>(image.width) * image.height * 3)
        throw InvalidArgumentError("low-pass: the image is empty or its buffer does not match its size");
    // G = I - (I - G), through the same code autoSplit runs (pooling to the full width = identity).
    ImageRgbF P;
    regionFeatures(image, {0, 0, image.width, image.height}, true, image.width, exact, P);
    std::vector<float> out(static_cast<std::size_t>(image.width) * image.height * 3);
    for (int y = 0; y < image.height; ++y) {
        const float* row = P.row(y);
        const std::uint8_t* src = image.at(0, y);
        float* dst = out.data() + static_cast<std::size_t>(3) * image.width * y;
        for (int i = 0; i < 3 * image.width; ++i) dst[i] = src[i] - row[i];
    }
    return out;
}

AutoSplitParams defaultAutoSplitParams(AutoSplitMode mode) {
    AutoSplitParams p;
    p.mode = mode;
    if (mode == AutoSplitMode::Paper) {
        p.lambda = kPaperLambda;
    } else if (mode == AutoSplitMode::Improved) {
        p.lambda = kImprovedLambda;
    } else {
        p.k = 0;  // automatic
        p.lambda = p.grid.lambda;
    }
    return p;
}

SplitResult autoSplit(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
                      const AutoSplitParams& params) {
    validate(image, regions, dir, params);
    if (params.mode == AutoSplitMode::Grid) return gridAutoSplit(image, regions, dir, params);
    const auto tStart = Clock::now();
    SplitResult result;
    const bool horizontal = dir == SplitDirection::Horizontal;
    const bool improved = params.mode == AutoSplitMode::Improved;

    // ---- 1. regions -> oriented float images (rows = the units being clustered), low-pass removed.
    auto t0 = Clock::now();
    int widest = 0;
    std::vector<int> chainLengths;
    for (const PixelRect& r : regions) {
        widest = std::max(widest, horizontal ? r.w : r.h);
        chainLengths.push_back(horizontal ? r.h : r.w);
    }
    const int samples = params.featureSamples > 0 ? std::min(params.featureSamples, widest) : widest;
    int n = 0;
    for (int len : chainLengths) n += len;
    const int dim = 3 * samples;
    // Column-major dim × n: each image row is one contiguous feature column (interleaved RGB: the
    // paper's concatenated colour vector, in another order, which NCC does not see).
    Eigen::MatrixXf features(dim, n);
    {
        int col = 0;
        ImageRgbF P;
        for (const PixelRect& r : regions) {
            regionFeatures(image, r, horizontal, samples, params.exactLowpass, P);
            for (int y = 0; y < P.height; ++y, ++col) {
                const float* src = P.row(y);
                std::copy(src, src + dim, features.col(col).data());
            }
        }
    }
    result.ms.lowpassMs = msSince(t0);

    // ---- 2. distances d = 1 - |NCC| via one symmetric Gram product of normalised rows.
    t0 = Clock::now();
    std::vector<char> flat(static_cast<std::size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
        auto c = features.col(i);
        c.array() -= c.mean();
        const double norm = c.norm();
        // A row without variance has no defined NCC: 1 away from everything but another flat row.
        if (norm < 1e-3 * std::sqrt(static_cast<double>(dim))) {
            c.setZero();
            flat[static_cast<std::size_t>(i)] = 1;
        } else {
            c /= static_cast<float>(norm);
        }
    }
    Eigen::MatrixXf gram = Eigen::MatrixXf::Zero(n, n);
    gram.selfadjointView<Eigen::Lower>().rankUpdate(features.transpose());
    features.resize(0, 0);
    const std::size_t N = static_cast<std::size_t>(n);
    // Distances from the lower triangle of the Gram matrix, written back into it, column by column
    // (contiguous), then mirrored tile by tile into the upper triangle: a plain element-wise mirror
    // writes across rows and misses the cache on every element for 2048 rows.
    for (int j = 0; j < n; ++j) {
        float* col = gram.col(j).data();
        col[j] = 0.0f;
        const bool flatJ = flat[static_cast<std::size_t>(j)] != 0;
        for (int i = j + 1; i < n; ++i) {
            float v = std::clamp(1.0f - std::abs(col[i]), 0.0f, 1.0f);
            if (flatJ && flat[static_cast<std::size_t>(i)]) v = 0.0f;
            col[i] = v;
        }
    }
    constexpr int kTile = 64;
    for (int j0 = 0; j0 < n; j0 += kTile)
        for (int i0 = j0; i0 < n; i0 += kTile)
            for (int j = j0; j < std::min(n, j0 + kTile); ++j)
                for (int i = std::max(i0, j + 1); i < std::min(n, i0 + kTile); ++i) gram(j, i) = gram(i, j);
    const Eigen::MatrixXf& dist = gram;  // symmetric: dist(i, j) = 1 - |NCC(row i, row j)|
    std::vector<float> work(gram.data(), gram.data() + N * N);  // WPGMA consumes its own copy
    result.ms.distancesMs = msSince(t0);

    // ---- 3. exact WPGMA, cut at k, one medoid per cluster as its representative.
    t0 = Clock::now();
    const Linkage linkage = wpgmaLinkageInPlace(work, n);
    std::vector<float>().swap(work);
    const int k = params.k;
    const int minSize = improved ? std::max(1, static_cast<int>(std::ceil(params.minClusterFraction * n))) : 1;
    // Label -1: rows of small clusters split off above the cut (Improved only); they take part
    // in the DP like every row but represent no kind of row.
    const std::vector<int> clusterLabels = cutLinkageMinSize(linkage, k, minSize);
    // Medoid: the member with the smallest summed distance to its cluster (ties: lowest row), so
    // the data term uses the paper's distance to an actual row; a mean of |NCC|-normalised rows is
    // ill-defined because NCC ignores the sign.
    std::vector<int> medoid(static_cast<std::size_t>(k), -1);
    {
        std::vector<double> best(static_cast<std::size_t>(k), std::numeric_limits<double>::infinity());
        for (int i = 0; i < n; ++i) {
            const int c = clusterLabels[static_cast<std::size_t>(i)];
            if (c < 0) continue;
            double sum = 0.0;
            const float* col = dist.col(i).data();
            for (int j = 0; j < n; ++j)
                if (clusterLabels[static_cast<std::size_t>(j)] == c) sum += col[j];
            if (sum < best[static_cast<std::size_t>(c)]) {
                best[static_cast<std::size_t>(c)] = sum;
                medoid[static_cast<std::size_t>(c)] = i;
            }
        }
    }
    result.ms.clusteringMs = msSince(t0);

    // ---- 4. Potts DP per region chain: data term d(x, medoid of the label).
    t0 = Clock::now();
    std::vector<double> cost(N * static_cast<std::size_t>(k), 0.0);
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < k; ++c)
            cost[static_cast<std::size_t>(i) * k + c] = dist(i, medoid[static_cast<std::size_t>(c)]);
    double lambda = params.lambda;
    if (improved && params.lambdaPerKilorow) lambda *= static_cast<double>(n) / chainLengths.size() / 1000.0;
    std::vector<int> labels = pottsLabelChains(cost, k, chainLengths, lambda);
    if (improved && params.borderFraction > 0.0) {
        // Merge a too-short first/last segment of each chain into its neighbour.
        std::size_t start = 0;
        for (int len : chainLengths) {
            const int minLen = static_cast<int>(std::floor(params.borderFraction * len));
            int* l = labels.data() + start;
            int first = 0;
            while (first + 1 < len && l[first + 1] == l[0]) ++first;  // last row of the first segment
            if (first + 1 < len && first + 1 < minLen) std::fill(l, l + first + 1, l[first + 1]);
            int last = len - 1;
            while (last > 0 && l[last - 1] == l[len - 1]) --last;  // first row of the last segment
            if (last > 0 && len - last < minLen) std::fill(l + last, l + len, l[last - 1]);
            start += static_cast<std::size_t>(len);
        }
    }
    // Canonical numbering: by first appearance over the meta-image.
    std::vector<int> canon(static_cast<std::size_t>(k), -1);
    int next = 0;
    for (int& l : labels) {
        if (canon[static_cast<std::size_t>(l)] < 0) canon[static_cast<std::size_t>(l)] = next++;
        l = canon[static_cast<std::size_t>(l)];
    }
    std::size_t row = 0;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const int start = horizontal ? regions[r].y : regions[r].x;
        RegionSplit rs;
        for (int i = 0; i < chainLengths[r]; ++i, ++row) {
            if (i == 0 || labels[row] != labels[row - 1]) {
                if (i > 0) rs.splits.push_back(start + i);
                rs.segmentLabels.push_back(labels[row]);
            }
        }
        result.regions.push_back(std::move(rs));
    }
    result.rowLabels = std::move(labels);
    result.alternatives.push_back({result.regions, k, 0.0, "k=" + std::to_string(k)});
    result.ms.dpMs = msSince(t0);
    result.ms.totalMs = msSince(tStart);
    return result;
}

}  // namespace fenestra
