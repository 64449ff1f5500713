#include "algo/lidar/facade_split.h"

#include "algo/lidar/alpha_shape.h"
#include "model/error.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace fenestra::lidar {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; counter-clockwise, no repeated first point.
std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> p) {
    std::sort(p.begin(), p.end(), [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    p.erase(std::unique(p.begin(), p.end()), p.end());
    if (p.size() < 3) return p;
    std::vector<glm::dvec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
        h[k++] = p[i - 1];
    }
    h.resize(k - 1);
    return h;
}

double segmentDistance(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

// The points of the hull band (boundary points the hull-distance rule dropped, at least alpha inside
// the hull) that continue opening o's outline towards the hull: within alpha of its sides and up to
// d + alpha beyond its ends, or the other way round. Three or more: o was cut by the rule (a door down to
// the ground), its extent is not known from the kept boundary.
std::vector<glm::dvec2> hullBandContinuation(const Opening2D& o, const std::vector<glm::dvec2>& band, double alpha, double d) {
    const double a = alpha, da = d + alpha;
    std::vector<glm::dvec2> run;
    for (const glm::dvec2& q : band) {
        const bool inX = q.x >= o.x0 - a && q.x <= o.x1 + a, inY = q.y >= o.y0 - a && q.y <= o.y1 + a;
        const bool beyondY = (q.y >= o.y0 - da && q.y < o.y0) || (q.y > o.y1 && q.y <= o.y1 + da);
        const bool beyondX = (q.x >= o.x0 - da && q.x < o.x0) || (q.x > o.x1 && q.x <= o.x1 + da);
        if ((inX && beyondY) || (inY && beyondX)) run.push_back(q);
    }
    return run.size() >= 3 ? run : std::vector<glm::dvec2>{};
}

// Occupancy grid of one floor band: cell intensity = number of points (Section 4.2.2).
struct FloorGrid {
    int cols = 0, rows = 0;
    std::vector<int> count;
    std::vector<char> shadow;  // empty, or 1 where the cell lies in an occlusion shadow
    bool shadowed(int c, int r) const { return !shadow.empty() && shadow[static_cast<std::size_t>(r) * cols + c]; }
    int at(int c, int r) const { return count[static_cast<std::size_t>(r) * cols + c]; }
};

FloorGrid floorGrid(const std::vector<glm::dvec2>& pts, double width, double y0, double y1, double cell) {
    FloorGrid g;
    g.cols = std::max(1, static_cast<int>(std::ceil(width / cell)));
    g.rows = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell)));
    g.count.assign(static_cast<std::size_t>(g.cols) * g.rows, 0);
    for (const glm::dvec2& p : pts) {
        if (p.y < y0 || p.y >= y1 || p.x < 0 || p.x >= width) continue;
        const int c = std::min(g.cols - 1, static_cast<int>(p.x / cell));
        const int r = std::min(g.rows - 1, static_cast<int>((p.y - y0) / cell));
        ++g.count[static_cast<std::size_t>(r) * g.cols + c];
    }
    return g;
}

// Translation-only alignment in y of b onto a (the paper's restricted ICP): the row shift of b, within
// ±maxShift rows, that maximises the number of cells occupied in both; the compared window is the
// lower min(rows) rows of a.
int alignRows(const FloorGrid& a, const FloorGrid& b, int maxShift) {
    const int rows = std::min(a.rows, b.rows);
    int best = 0;
    long bestScore = -1;
    for (int s = -maxShift; s <= maxShift; ++s) {
        long score = 0;
        for (int r = 0; r < rows; ++r) {
            const int rb = r + s;
            if (rb < 0 || rb >= b.rows) continue;
            for (int c = 0; c < a.cols; ++c) score += (a.at(c, r) > 0 && b.at(c, rb) > 0);
        }
        if (score > bestScore || (score == bestScore && std::abs(s) < std::abs(best))) {
            bestScore = score;
            best = s;
        }
    }
    return best;
}

// MI over the cells scanned in both floors: a shadow that neighbouring floors share must not make
// them look alike.
double pairMutualInformation(const FloorGrid& a, const FloorGrid& b, int shift) {
    const int rows = std::min(a.rows, b.rows);
    std::vector<int> va, vb;
    va.reserve(static_cast<std::size_t>(rows) * a.cols);
    vb.reserve(va.capacity());
    for (int r = 0; r < rows; ++r) {
        const int rb = r + shift;
        for (int c = 0; c < a.cols; ++c) {
            if (a.shadowed(c, r) || (rb >= 0 && rb < b.rows && b.shadowed(c, rb))) continue;
            va.push_back(a.at(c, r));
            vb.push_back(rb >= 0 && rb < b.rows ? b.at(c, rb) : 0);
        }
    }
    return mutualInformation(va, vb);
}

std::vector<Opening2D> tileOpenings(const std::vector<glm::dvec2>& boundary, double y0, double y1, const std::vector<double>& columns,
                                    double width) {
    std::vector<double> edges{0.0};
    edges.insert(edges.end(), columns.begin(), columns.end());
    edges.push_back(width);
    std::vector<Opening2D> out;
    for (std::size_t j = 0; j + 1 < edges.size(); ++j) {
        std::vector<double> xs, ys;
        for (const glm::dvec2& p : boundary)
            if (p.y >= y0 && p.y < y1 && p.x >= edges[j] && p.x < edges[j + 1]) {
                xs.push_back(p.x);
                ys.push_back(p.y);
            }
        if (xs.size() < 8) continue;
        // Percentiles instead of min/max: a stray boundary point must not stretch the opening.
        auto pct = [](std::vector<double>& v, double q) {
            const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
            std::nth_element(v.begin(), v.begin() + static_cast<long>(i), v.end());
            return v[i];
        };
        Opening2D o;
        o.x0 = pct(xs, 0.02);
        o.x1 = pct(xs, 0.98);
        o.y0 = pct(ys, 0.02);
        o.y1 = pct(ys, 0.98);
        if (o.x1 - o.x0 > 0.1 && o.y1 - o.y0 > 0.1) out.push_back(o);
    }
    return out;
}

// Bounding box of points: {x0, y0, x1, y1}.
std::array<double, 4> boundsOf(const std::vector<glm::dvec2>& points) {
    double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
    for (const auto& q : points) {
        x0 = std::min(x0, q.x);
        y0 = std::min(y0, q.y);
        x1 = std::max(x1, q.x);
        y1 = std::max(y1, q.y);
    }
    return {x0, y0, x1, y1};
}

}  // namespace

std::vector<FacadeTile> FacadeGrid::tiles() const {
    std::vector<FacadeTile> out;
    for (std::size_t i = 0; i < floors.size(); ++i) {
        const FloorRow& f = floors[i];
        std::vector<double> e{f.x0};
        for (double c : f.columnLines)
            if (c > f.x0 && c < f.x1) e.push_back(c);
        e.push_back(f.x1);
        for (std::size_t j = 0; j + 1 < e.size(); ++j) out.push_back({e[j], f.bottom, e[j + 1], f.top, f.region, static_cast<int>(i), static_cast<int>(j)});
    }
    return out;
}

std::vector<double> linesBetweenIntervals(std::vector<std::pair<double, double>> iv) {
    std::sort(iv.begin(), iv.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& i : iv) {
        if (!merged.empty() && i.first <= merged.back().second) merged.back().second = std::max(merged.back().second, i.second);
        else merged.push_back(i);
    }
    std::vector<double> out;
    for (std::size_t k = 0; k + 1 < merged.size(); ++k) out.push_back(0.5 * (merged[k].second + merged[k + 1].first));
    return out;
}

double matchedLineRmsd(const std::vector<double>& ours, const std::vector<double>& truth, int& matched, double maxDistance) {
    double s = 0;
    matched = 0;
    for (double t : truth) {
        double best = std::numeric_limits<double>::max();
        for (double o : ours) best = std::min(best, std::abs(o - t));
        if (best < maxDistance) {
            ++matched;
            s += best * best;
        }
    }
    return matched ? std::sqrt(s / matched) : 0.0;
}

double quantile(std::vector<double> v, double q) {
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(i), v.end());
    return v[i];
}

std::vector<int> tilesOfElements(const FacadeGrid& grid, const std::vector<Opening2D>& elements) {
    const std::vector<FacadeTile> tiles = grid.tiles();
    std::vector<int> out;
    for (const Opening2D& e : elements) {
        const double cx = 0.5 * (e.x0 + e.x1), cy = 0.5 * (e.y0 + e.y1);
        int k = -1;
        for (std::size_t i = 0; i < tiles.size() && k < 0; ++i)
            if (cx >= tiles[i].u0 && cx < tiles[i].u1 && cy >= tiles[i].v0 && cy < tiles[i].v1) k = static_cast<int>(i);
        out.push_back(k);
    }
    return out;
}

int elementsAloneInTiles(const FacadeGrid& grid, const std::vector<Opening2D>& elements, double inside) {
    const std::vector<FacadeTile> tiles = grid.tiles();
    const std::vector<int> of = tilesOfElements(grid, elements);
    int alone = 0;
    for (std::size_t i = 0; i < elements.size(); ++i) {
        if (of[i] < 0 || std::count(of.begin(), of.end(), of[i]) != 1) continue;
        const FacadeTile& t = tiles[static_cast<std::size_t>(of[i])];
        const Opening2D& e = elements[i];
        const double ix = std::max(0.0, std::min(t.u1, e.x1) - std::max(t.u0, e.x0)), iy = std::max(0.0, std::min(t.v1, e.y1) - std::max(t.v0, e.y0));
        alone += ix * iy >= inside * (e.x1 - e.x0) * (e.y1 - e.y0);
    }
    return alone;
}

const char* toString(FloorKind k) {
    switch (k) {
        case FloorKind::Ground: return "ground";
        case FloorKind::Top: return "top";
        default: return "regular";
    }
}

double estimateSpacing(const std::vector<glm::dvec2>& points) {
    if (points.empty()) return 0.0;
    const double cell = 0.25;
    const auto [x0, y0, x1, y1] = boundsOf(points);
    const int cols = static_cast<int>((x1 - x0) / cell) + 1, rows = static_cast<int>((y1 - y0) / cell) + 1;
    std::vector<std::uint8_t> occ(static_cast<std::size_t>(cols) * rows, 0);
    for (const auto& p : points)
        occ[static_cast<std::size_t>((p.y - y0) / cell) * cols + static_cast<std::size_t>((p.x - x0) / cell)] = 1;
    const double area = std::accumulate(occ.begin(), occ.end(), 0.0) * cell * cell;
    return std::sqrt(area / static_cast<double>(points.size()));
}

double sparseSpacing(const std::vector<glm::dvec2>& points, double quantile) {
    if (points.empty()) return 0.0;
    // 1 m cells wholly covered by wall (all sixteen 0.25 m sub-cells hold a point): openings and
    // shadows do not dilute their density.
    double x0 = std::numeric_limits<double>::max(), y0 = x0;
    for (const auto& p : points) {
        x0 = std::min(x0, p.x);
        y0 = std::min(y0, p.y);
    }
    std::map<std::pair<long, long>, std::pair<int, std::uint16_t>> cells;  // count, sub-cell mask
    for (const auto& p : points) {
        const double fx = p.x - x0, fy = p.y - y0;
        auto& c = cells[{static_cast<long>(fx), static_cast<long>(fy)}];
        ++c.first;
        c.second |= static_cast<std::uint16_t>(1u << (static_cast<int>((fy - std::floor(fy)) * 4) * 4 + static_cast<int>((fx - std::floor(fx)) * 4)));
    }
    std::vector<double> sp;
    for (const auto& [k, c] : cells)
        if (c.second == 0xFFFF) sp.push_back(1.0 / std::sqrt(static_cast<double>(c.first)));
    if (sp.size() < 10) return estimateSpacing(points);
    const std::size_t i = std::min(sp.size() - 1, static_cast<std::size_t>(quantile * static_cast<double>(sp.size() - 1)));
    std::nth_element(sp.begin(), sp.begin() + static_cast<long>(i), sp.end());
    return sp[i];
}

std::vector<double> horizontalSplittingFunction(const std::vector<double>& ys, double h, double y0, double step, std::size_t count) {
    // Eq. 1 as a histogram convolved with the weight 1 − |d|/h over |d| <= h/2: O(n + count·h/step).
    std::vector<double> hist(count, 0.0), f(count, 0.0);
    for (double y : ys) {
        const long i = std::lround((y - y0) / step);
        if (i >= 0 && i < static_cast<long>(count)) hist[static_cast<std::size_t>(i)] += 1.0;
    }
    const long half = static_cast<long>(std::floor(h / 2 / step + 1e-9));
    std::vector<double> kernel(static_cast<std::size_t>(2 * half + 1));
    for (long k = -half; k <= half; ++k) kernel[static_cast<std::size_t>(k + half)] = 1.0 - std::abs(k * step) / h;
    for (std::size_t i = 0; i < count; ++i) {
        if (hist[i] == 0.0) continue;
        const long lo = std::max(0L, static_cast<long>(i) - half), hi = std::min(static_cast<long>(count) - 1, static_cast<long>(i) + half);
        for (long j = lo; j <= hi; ++j) f[static_cast<std::size_t>(j)] += hist[i] * kernel[static_cast<std::size_t>(j - static_cast<long>(i) + half)];
    }
    return f;
}

std::vector<std::uint8_t> verticalSplittingFunction(const std::vector<double>& xs, double w, double x0, double step, std::size_t count) {
    // Eq. 2: every weight inside the window is positive, so F = 1 exactly where a point lies within w/2.
    std::vector<int> diff(count + 1, 0);
    for (double x : xs) {
        const long lo = std::max(0L, static_cast<long>(std::ceil((x - w / 2 - x0) / step - 1e-9)));
        const long hi = std::min(static_cast<long>(count) - 1, static_cast<long>(std::floor((x + w / 2 - x0) / step + 1e-9)));
        if (lo > hi) continue;
        ++diff[static_cast<std::size_t>(lo)];
        --diff[static_cast<std::size_t>(hi + 1)];
    }
    std::vector<std::uint8_t> f(count, 0);
    int run = 0;
    for (std::size_t i = 0; i < count; ++i) {
        run += diff[i];
        f[i] = run > 0;
    }
    return f;
}

std::vector<double> localMinima(const std::vector<double>& f, double x0, double step) {
    std::vector<double> out;
    std::size_t i = 1;
    while (i + 1 < f.size()) {
        if (f[i] < f[i - 1]) {
            std::size_t j = i;
            while (j + 1 < f.size() && f[j + 1] == f[i]) ++j;
            if (j + 1 < f.size() && f[j + 1] > f[i]) out.push_back(x0 + step * (static_cast<double>(i + j) / 2.0));
            i = j + 1;
        } else {
            ++i;
        }
    }
    return out;
}

double gapCentre(const std::vector<double>& hist, std::size_t i, std::size_t radius, double fraction, double x0, double step) {
    if (hist.empty()) return x0;
    i = std::min(i, hist.size() - 1);
    const std::size_t lo = i > radius ? i - radius : 0, hi = std::min(hist.size() - 1, i + radius);
    const double peak = *std::max_element(hist.begin() + static_cast<long>(lo), hist.begin() + static_cast<long>(hi) + 1);
    const double limit = fraction * peak;
    std::size_t bestA = i, bestLen = 0;
    for (std::size_t k = lo; k <= hi;) {
        if (hist[k] > limit) {
            ++k;
            continue;
        }
        std::size_t e = k;
        while (e + 1 <= hi && hist[e + 1] <= limit) ++e;
        if (e - k + 1 > bestLen) {
            bestLen = e - k + 1;
            bestA = k;
        }
        k = e + 1;
    }
    if (bestLen == 0) return x0 + step * static_cast<double>(i);
    return x0 + step * (static_cast<double>(bestA) + static_cast<double>(bestLen - 1) / 2.0);
}

std::vector<double> zeroIntervalMedians(const std::vector<std::uint8_t>& f, double x0, double step) {
    std::vector<double> out;
    std::size_t i = 0;
    while (i < f.size() && f[i] == 0) ++i;  // leading zeros: not between transitions
    while (i < f.size()) {
        if (f[i] == 1) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < f.size() && f[j] == 0) ++j;
        if (j < f.size()) out.push_back(x0 + step * (static_cast<double>(i + j - 1) / 2.0));  // 0→1 found
        i = j;
    }
    return out;
}

double mutualInformation(const std::vector<int>& a, const std::vector<int>& b) {
    if (a.size() != b.size() || a.empty()) return 0.0;
    // Intensities 0 … largest value of both grids (Section 4.2.2); above 63 they are binned so dense
    // scans do not make the joint histogram quadratic in the point count.
    const int maxV = std::max(*std::max_element(a.begin(), a.end()), *std::max_element(b.begin(), b.end()));
    const int bins = std::min(maxV, 63) + 1;
    auto bin = [&](int v) { return maxV < 64 ? v : static_cast<int>(static_cast<long>(v) * 63 / maxV); };
    std::vector<double> joint(static_cast<std::size_t>(bins) * bins, 0.0), pa(bins, 0.0), pb(bins, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        const int x = bin(a[i]), y = bin(b[i]);
        joint[static_cast<std::size_t>(x) * bins + y] += 1;
        pa[x] += 1;
        pb[y] += 1;
    }
    const double n = static_cast<double>(a.size());
    double mi = 0.0;
    for (int x = 0; x < bins; ++x)
        for (int y = 0; y < bins; ++y) {
            const double pxy = joint[static_cast<std::size_t>(x) * bins + y] / n;
            if (pxy > 0) mi += pxy * std::log(pxy / ((pa[x] / n) * (pb[y] / n)));
        }
    return mi;
}

// The paper's split (Section 4.2) of one rectangular region [0, width] × [0, height] of the wall, in
// the region's own frame: floors by F(L_H), confidence, column lines by F(L_V), replication. g holds
// the region's boundary points, alpha and spacing; comp / bigComp the empty-cell components (cells of
// ecell, ec × er, column 0 at the region's left edge); hull the convex hull of the wall's points.
static void splitRegion(const std::vector<glm::dvec2>& points, double width, double height, const SplitParams& p, FacadeGrid& g,
                 const std::vector<int>& comp, const std::vector<char>& bigComp, int ec, int er, double ecell,
                 const std::vector<glm::dvec2>& hull, const std::vector<glm::dvec2>& hullBand) {
    auto t = Clock::now();
    // ---- horizontal splitting: floors ----
    t = Clock::now();
    const std::size_t ny = static_cast<std::size_t>(std::floor(height / p.sampleStep)) + 1;
    std::vector<double> ys;
    ys.reserve(g.boundary.size());
    for (const auto& q : g.boundary) ys.push_back(q.y);
    g.functions.step = p.sampleStep;
    g.functions.horizontal = horizontalSplittingFunction(ys, p.h, 0.0, p.sampleStep, ny);
    g.functions.minima = localMinima(g.functions.horizontal, 0.0, p.sampleStep);
    {
        // Slices under minFloorHeight are meaningless: deepest minima first, a line is kept only if
        // it stays minFloorHeight away from the wall's bottom and top and from every kept line.
        std::vector<double> cand = g.functions.minima;
        // A flat stretch of F(L_H) from the bottom edge (a blank ground floor, nothing below its first
        // row) is a minimum too, though not an interior one: its middle is a candidate, which the
        // blank-bottom rule below moves under the row.
        if (p.blankBottomLine && !g.functions.horizontal.empty()) {
            const auto& f = g.functions.horizontal;
            std::size_t e = 0;
            while (e + 1 < f.size() && f[e + 1] == f[0]) ++e;
            if (f[0] == 0.0 && static_cast<double>(e) * p.sampleStep >= p.minFloorHeight && e + 1 < f.size()) cand.push_back(0.5 * static_cast<double>(e) * p.sampleStep);
        }
        auto value = [&](double y) { return g.functions.horizontal[static_cast<std::size_t>(std::lround(y / p.sampleStep))]; };
        std::stable_sort(cand.begin(), cand.end(), [&](double a, double b) { return value(a) < value(b); });
        std::vector<double> hist(ny, 0.0);
        for (double y : ys) {
            const long k = std::lround(y / p.sampleStep);
            if (k >= 0 && k < static_cast<long>(ny)) hist[static_cast<std::size_t>(k)] += 1.0;
        }
        const std::size_t radius = static_cast<std::size_t>(std::lround(p.h / 2 / p.sampleStep));
        // Boundary points within alpha of a line: an opening's outline crossing the line always has one
        // there (alpha-shape edges are shorter than 2 alpha, thinned points lie alpha/2 apart), a gap
        // between rows of elements has none. Eq. 1 cannot tell a gap from the middle of an element
        // taller than h, where only the element's side edges fall inside the window and F dips too.
        std::vector<double> prefix(ny + 1, 0.0);
        for (std::size_t k = 0; k < ny; ++k) prefix[k + 1] = prefix[k] + hist[k];
        auto crossings = [&](double y) {
            const long a = std::max(0L, std::lround((y - g.alpha) / p.sampleStep)), b = std::min(static_cast<long>(ny), std::lround((y + g.alpha) / p.sampleStep) + 1);
            return a < b ? prefix[static_cast<std::size_t>(b)] - prefix[static_cast<std::size_t>(a)] : 0.0;
        };
        for (double y0 : cand) {
            // The line where it will be (the gap's middle), then the 2 m rule on that position.
            const double y = p.gapCentre ? gapCentre(hist, static_cast<std::size_t>(std::lround(y0 / p.sampleStep)), radius, p.gapFraction, 0.0, p.sampleStep) : y0;
            if (y < p.minFloorHeight || height - y < p.minFloorHeight) continue;
            if (p.maxLineCrossings >= 0 && crossings(y) > p.maxLineCrossings) continue;
            bool ok = true;
            for (double k : g.floorLines) ok = ok && std::abs(k - y) >= p.minFloorHeight;
            if (ok) g.floorLines.push_back(y);
        }
        std::sort(g.floorLines.begin(), g.floorLines.end());
        // A blank band at the bottom (a windowless ground floor, issue 11): F(L_H) is flat there and its
        // minimum is the plateau's middle, wherever the slab is. The line goes as far below the lowest
        // row above it as the other floor lines lie below their rows (the rows' measured sill).
        // Blank: the boundary points below the line cover under a quarter of the 0.5 m stretches along
        // the wall that the median band above covers (a tree trunk's narrow shadow is no row of elements).
        auto spread = [&](double a, double b) {
            std::vector<char> bin(static_cast<std::size_t>(width / 0.5) + 2, 0);
            for (const auto& q : g.boundary)
                if (q.y >= a && q.y < b && q.x >= 0 && q.x <= width) bin[static_cast<std::size_t>(q.x / 0.5)] = 1;
            return static_cast<long>(std::count(bin.begin(), bin.end(), 1));
        };
        std::vector<long> bands;
        for (std::size_t k = 0; k + 1 < g.floorLines.size(); ++k) bands.push_back(spread(g.floorLines[k], g.floorLines[k + 1]));
        std::sort(bands.begin(), bands.end());
        const bool blank = !bands.empty() && 4 * spread(-1.0, g.floorLines.empty() ? 0.0 : g.floorLines.front()) < bands[bands.size() / 2];
        if (p.blankBottomLine && g.floorLines.size() >= 2 && blank) {
            auto lowestAbove = [&](double y) {
                double m = std::numeric_limits<double>::max();
                for (double q : ys)
                    if (q > y) m = std::min(m, q);
                return m;
            };
            std::vector<double> sills;
            for (std::size_t k = 1; k < g.floorLines.size(); ++k) sills.push_back(lowestAbove(g.floorLines[k]) - g.floorLines[k]);
            std::nth_element(sills.begin(), sills.begin() + static_cast<long>(sills.size() / 2), sills.end());
            const double lowestRow = lowestAbove(g.floorLines.front());
            double y = lowestRow - sills[sills.size() / 2];
            // Unless the band is no blank wall but hidden: a strip with no points across the region's
            // whole width (a canopy over the shop front; NUIST building 2 at 3.3-4.2 m) between the
            // bottom and the lowest row is what separates the floors, and the line lies in its middle.
            // There the shop doors and the windows above join the canopy's shadow, their outlines are
            // dropped, and the row's lowest boundary point is a window's side, not its sill (4.20 m
            // for the truth's 3.81 m).
            const double c = std::max(0.05, 2.0 * g.spacing);
            const std::size_t rows = static_cast<std::size_t>(lowestRow / c), cols = static_cast<std::size_t>(width / c) + 1;
            if (rows > 0 && rows < 100000 && cols < 100000) {
                std::vector<std::vector<char>> seen(rows, std::vector<char>(cols, 0));
                for (const auto& q : points)
                    if (q.y >= 0 && q.x >= 0 && static_cast<std::size_t>(q.y / c) < rows && static_cast<std::size_t>(q.x / c) < cols)
                        seen[static_cast<std::size_t>(q.y / c)][static_cast<std::size_t>(q.x / c)] = 1;
                std::size_t best = 0, bestEnd = 0, run = 0;
                for (std::size_t r = 0; r < rows; ++r) {
                    const bool empty = 20 * std::count(seen[r].begin(), seen[r].end(), 1) < static_cast<long>(cols);  // under 5 % of the width
                    run = empty ? run + 1 : 0;
                    if (run >= best && run > 0) {
                        best = run;
                        bestEnd = r + 1;
                    }
                }
                if (static_cast<double>(best) * c >= 0.3) y = (static_cast<double>(bestEnd) - 0.5 * static_cast<double>(best)) * c;
            }
            if (y >= p.minFloorHeight && g.floorLines[1] - y >= p.minFloorHeight) g.floorLines.front() = y;
        }
    }
    std::vector<double> edges{0.0};
    edges.insert(edges.end(), g.floorLines.begin(), g.floorLines.end());
    edges.push_back(height);
    const int nf = static_cast<int>(edges.size()) - 1;
    g.floors.resize(static_cast<std::size_t>(nf));
    for (int i = 0; i < nf; ++i) {
        g.floors[i].bottom = edges[i];
        g.floors[i].top = edges[i + 1];
    }
    if (p.groundFloor && nf > 1) g.floors.front().kind = FloorKind::Ground;
    if (p.topFloor && nf > 1) g.floors.back().kind = FloorKind::Top;
    g.ms.horizontal = msSince(t);

    // ---- floor confidence: Sim (mutual information with the neighbours) + Coverage ----
    t = Clock::now();
    const double cell = std::max(p.gridCell, 1.5 * g.spacing);
    std::vector<FloorGrid> grids;
    for (const FloorRow& f : g.floors) {
        grids.push_back(floorGrid(points, width, f.bottom, f.top, cell));
        FloorGrid& fg = grids.back();
        if (bigComp.empty()) continue;
        fg.shadow.assign(fg.count.size(), 0);
        for (int r = 0; r < fg.rows; ++r)
            for (int c = 0; c < fg.cols; ++c) {
                const int cx = std::min(ec - 1, static_cast<int>((c + 0.5) * cell / ecell));
                const int cy = std::min(er - 1, static_cast<int>((f.bottom + (r + 0.5) * cell) / ecell));
                const int k = comp[static_cast<std::size_t>(cy) * ec + cx];
                fg.shadow[static_cast<std::size_t>(r) * fg.cols + c] = k >= 0 && bigComp[k];
            }
    }
    const int maxShift = std::max(1, static_cast<int>(std::lround(0.5 / cell)));
    std::vector<double> mi(static_cast<std::size_t>(std::max(0, nf - 1)), 0.0);
    for (int i = 0; i + 1 < nf; ++i) mi[i] = pairMutualInformation(grids[i], grids[i + 1], alignRows(grids[i], grids[i + 1], maxShift));
    double maxSim = 0, maxCov = 0;
    for (int i = 0; i < nf; ++i) {
        FloorRow& f = g.floors[i];
        double s = 0;
        int n = 0;
        if (i > 0) s += mi[i - 1], ++n;
        if (i + 1 < nf) s += mi[i], ++n;
        f.sim = n ? s / n : 0.0;
        if (!bigComp.empty()) {
            // Scanned area = the band minus the occlusion shadows (and what lies outside the scan):
            // an opening is scanned — the laser went through its glass — only a shadow is not.
            long all = 0, scanned = 0;
            for (int cy = static_cast<int>(f.bottom / ecell); cy < er && cy * ecell < f.top; ++cy)
                for (int cx = 0; cx < ec && cx * ecell < width; ++cx) {
                    ++all;
                    const int c = comp[static_cast<std::size_t>(cy) * ec + cx];
                    scanned += !(c >= 0 && bigComp[c]);
                }
            f.coverage = all ? static_cast<double>(scanned) / static_cast<double>(all) : 0.0;
        } else {
            const long occupied = std::count_if(grids[i].count.begin(), grids[i].count.end(), [](int c) { return c > 0; });
            f.coverage = static_cast<double>(occupied) / static_cast<double>(grids[i].count.size());
        }
        f.size = f.coverage * width * (f.top - f.bottom);
        maxSim = std::max(maxSim, f.sim);
        maxCov = std::max(maxCov, f.coverage);
    }
    for (FloorRow& f : g.floors) {
        f.sim = maxSim > 0 ? f.sim / maxSim : 0.0;
        f.coverage = maxCov > 0 ? f.coverage / maxCov : 0.0;
        f.confidence = f.sim + f.coverage;
    }
    // A floor with a visible share of occlusion cannot be the confident floor: its column lines
    // would miss the shadowed columns, and Sim + Coverage alone let such a floor win (see the header).
    // Nor can a floor without elements (a blank ground floor is the best-covered band under trees):
    // its boundary points must spread over at least a quarter of the 0.5 m stretches the most
    // spread regular floor covers (issue 11).
    std::vector<long> spreadOf(static_cast<std::size_t>(nf), 0);
    long maxSpread = 0;
    for (int i = 0; i < nf; ++i) {
        std::vector<char> bin(static_cast<std::size_t>(width / 0.5) + 2, 0);
        for (const auto& q : g.boundary)
            if (q.y >= g.floors[i].bottom && q.y < g.floors[i].top && q.x >= 0 && q.x <= width) bin[static_cast<std::size_t>(q.x / 0.5)] = 1;
        spreadOf[static_cast<std::size_t>(i)] = static_cast<long>(std::count(bin.begin(), bin.end(), 1));
        if (g.floors[i].kind == FloorKind::Regular) maxSpread = std::max(maxSpread, spreadOf[static_cast<std::size_t>(i)]);
    }
    for (int pass = 0; pass < 3 && g.confidentFloor < 0; ++pass)
        for (int i = 0; i < nf; ++i) {
            const FloorRow& f = g.floors[i];
            if (f.kind != FloorKind::Regular || (pass == 0 && f.coverage < p.confidentMinCoverage)) continue;
            if (pass < 2 && p.replicateNeedsEvidence && 4 * spreadOf[static_cast<std::size_t>(i)] < maxSpread) continue;
            if (g.confidentFloor < 0 || f.confidence > g.floors[g.confidentFloor].confidence) g.confidentFloor = i;
        }
    g.ms.confidence = msSince(t);

    // ---- vertical splitting on the confident floor, extended over the wall ----
    t = Clock::now();
    const std::size_t nx = static_cast<std::size_t>(std::floor(width / p.sampleStep)) + 1;
    auto columnsOf = [&](const FloorRow& f, std::vector<std::uint8_t>* keep) {
        std::vector<double> xs;
        for (const auto& q : g.boundary)
            if (q.y >= f.bottom && q.y < f.top) xs.push_back(q.x);
        std::vector<std::uint8_t> fv = verticalSplittingFunction(xs, p.w, 0.0, p.sampleStep, nx);
        // A run of ones no wider than 2w comes from one or two stray boundary points (a sparse patch
        // of wall), not from an element, whose run is its width + w: it must not split a zero interval.
        const std::size_t narrow = static_cast<std::size_t>(std::lround(2 * p.w / p.sampleStep));
        for (std::size_t i = 0; i < fv.size();) {
            if (!fv[i]) {
                ++i;
                continue;
            }
            std::size_t j = i;
            while (j < fv.size() && fv[j]) ++j;
            if (i > 0 && j < fv.size() && j - i <= narrow) std::fill(fv.begin() + static_cast<long>(i), fv.begin() + static_cast<long>(j), 0);
            i = j;
        }
        std::vector<double> lines = zeroIntervalMedians(fv, 0.0, p.sampleStep);
        if (keep) *keep = std::move(fv);
        return lines;
    };
    if (g.confidentFloor >= 0) {
        g.columnLines = columnsOf(g.floors[g.confidentFloor], &g.functions.vertical);
        if (p.completeColumns && !bigComp.empty()) {
            // Where the confident floor lies in an occlusion shadow its F(L_V) is 0 for lack of
            // evidence, not because the wall is blank there: take F(L_V) of the most confident regular
            // floor that saw that stretch (balconies stacked over floors 2-4 and tree crowns over
            // floors 1-2 of the bundled sample leave no floor with every column visible).
            // enclosedOnly: a shadow cell counts only when its centre lies inside the convex hull of the
            // wall's points. Empty area outside a gabled or stepped outline is "shadow" to the flood (it
            // touches the wall rectangle's border) but hides no column: completing there invented
            // column lines on NUIST building 1 (7 for 3 true ones, docs/lidar_facade_split.md).
            auto insideHull = [&](const glm::dvec2& q) {
                if (hull.size() < 3) return false;
                for (std::size_t k = 0; k < hull.size(); ++k)
                    if (cross(hull[k], hull[(k + 1) % hull.size()], q) < 0) return false;
                return true;
            };
            auto shadowColumns = [&](const FloorRow& f, bool enclosedOnly) {
                std::vector<char> sh(static_cast<std::size_t>(ec), 0);
                for (int cx = 0; cx < ec; ++cx) {
                    int all = 0, dark = 0;
                    for (int cy = static_cast<int>(f.bottom / ecell); cy < er && cy * ecell < f.top; ++cy) {
                        ++all;
                        const bool inside = !enclosedOnly || insideHull({(cx + 0.5) * ecell, (cy + 0.5) * ecell});
                        // Blind wherever the boundary points were dropped: in a shadow cell and in its 8
                        // neighbours (splitFacade's nearShadow), where F(L_V) is 0 for lack of evidence too.
                        // A crown's slanted edge left a strip "seen" as blank wall beside each shadow, and
                        // the pitch rule then put no element there (tall-ground at 40 %: 1 of 9 columns).
                        bool blind = false;
                        for (int y = std::max(0, cy - 1); y <= std::min(er - 1, cy + 1) && !blind; ++y)
                            for (int x = std::max(0, cx - 1); x <= std::min(ec - 1, cx + 1) && !blind; ++x) {
                                const int c = comp[static_cast<std::size_t>(y) * ec + x];
                                blind = c >= 0 && bigComp[c];
                            }
                        dark += blind && inside;
                    }
                    sh[static_cast<std::size_t>(cx)] = all > 0 && 2 * dark > all;
                }
                return sh;
            };
            const std::vector<char> confShadow = shadowColumns(g.floors[g.confidentFloor], true);
            // A floor without elements (a blank ground floor: the same spread rule as for the confident
            // floor) is no donor: its F(L_V) is 0 wherever it saw wall, which says nothing about the
            // columns of the rows above it (tall-ground at 40 %: it lent its blank stretches under both
            // crowns, and 3 column lines stood for 9).
            std::vector<int> donors;
            for (int i = 0; i < nf; ++i)
                if (i != g.confidentFloor && g.floors[i].kind == FloorKind::Regular &&
                    !(p.replicateNeedsEvidence && 4 * spreadOf[static_cast<std::size_t>(i)] < maxSpread))
                    donors.push_back(i);
            std::stable_sort(donors.begin(), donors.end(), [&](int a, int b) { return g.floors[a].confidence > g.floors[b].confidence; });
            std::vector<std::vector<std::uint8_t>> donorF(donors.size());
            std::vector<std::vector<char>> donorShadow(donors.size());
            std::vector<std::uint8_t> composite = g.functions.vertical;
            std::vector<char> unknown(nx, 0);  // shadowed on the confident floor and on every donor
            bool changed = false;
            for (std::size_t i = 0; i < nx; ++i) {
                const int cx = std::min(ec - 1, static_cast<int>(static_cast<double>(i) * p.sampleStep / ecell));
                if (!confShadow[static_cast<std::size_t>(cx)]) continue;
                unknown[i] = 1;
                for (std::size_t k = 0; k < donors.size(); ++k) {
                    if (donorF[k].empty()) {
                        columnsOf(g.floors[donors[k]], &donorF[k]);
                        donorShadow[k] = shadowColumns(g.floors[donors[k]], false);
                    }
                    if (donorShadow[k][static_cast<std::size_t>(cx)]) continue;
                    changed = changed || composite[i] != donorF[k][i];
                    composite[i] = donorF[k][i];
                    unknown[i] = 0;
                    break;
                }
            }
            // Stretches no floor saw: façades repeat horizontally as they do vertically (the paper's
            // floor replication), so when the elements seen on both sides of such a stretch are a whole
            // number m ≥ 2 of the element pitch apart, the m − 1 elements between them are assumed
            // hidden in it — but only where they would lie entirely in the unseen stretch (a blank wall
            // that was scanned is evidence of no element).
            {
                struct Run {
                    std::size_t a, b;  // [a, b) samples of ones
                    bool touchA, touchB;  // an unseen stretch just before a / at b
                };
                auto runsOf = [&](const std::vector<std::uint8_t>& f, const std::vector<char>& unk) {
                    std::vector<Run> all;  // interior runs only: one at the wall's end has no known extent
                    for (std::size_t i = 0; i < nx;) {
                        if (!f[i]) {
                            ++i;
                            continue;
                        }
                        std::size_t j = i;
                        while (j < nx && f[j]) ++j;
                        if (i > 0 && j < nx) all.push_back({i, j, unk[i - 1] != 0, unk[j] != 0});
                        i = j;
                    }
                    return all;
                };
                auto centre2 = [](const Run& r) { return static_cast<double>(r.a + r.b); };
                // The pitch refined over all gaps (Σ gaps / Σ multiples); boundary-point extents are
                // ragged by about α, so each gap must match its multiple within 10 % of the pitch.
                auto regularPitch = [&](const std::vector<Run>& rs, double& pitch) {
                    if (rs.size() < 3) return false;
                    pitch = std::numeric_limits<double>::max();
                    for (std::size_t k = 0; k + 1 < rs.size(); ++k) pitch = std::min(pitch, 0.5 * (centre2(rs[k + 1]) - centre2(rs[k])));
                    double sumD = 0, sumM = 0;
                    for (std::size_t k = 0; k + 1 < rs.size(); ++k) {
                        const double d = 0.5 * (centre2(rs[k + 1]) - centre2(rs[k]));
                        sumD += d;
                        sumM += std::round(d / pitch);
                    }
                    pitch = sumD / sumM;
                    for (std::size_t k = 0; k + 1 < rs.size(); ++k) {
                        const double d = 0.5 * (centre2(rs[k + 1]) - centre2(rs[k]));
                        if (std::round(d / pitch) < 1 || std::abs(d - std::round(d / pitch) * pitch) > 0.1 * pitch) return false;
                    }
                    return true;
                };
                const std::vector<Run> allRuns = runsOf(composite, unknown);
                std::vector<Run> runs;
                for (const Run& r : allRuns)
                    if (!r.touchA && !r.touchB) runs.push_back(r);
                std::vector<double> widths;
                for (const Run& r : runs) widths.push_back(static_cast<double>(r.b - r.a));
                double pitch = 0;
                bool regular = regularPitch(runs, pitch);
                // A run that ends at an unseen stretch ends where the shadow's ragged edge left boundary
                // points (a crown's outline beside the dropped ones), not where an element ends: its far
                // edge is the element's when it is at least an element wide (the element is the median
                // run's width from there, the rest is unseen), else it is a part-hidden element or the
                // crown's outline alone, and unseen as a whole. gabled-shops under crowns: a window run
                // reaching 1.2 m into the shadow kept completion from the stretch beside it (one line at
                // 6.57 m for two at 3 and 6 m), a 0.2 m piece of a crown's outline stood between two
                // lines at 14.8 / 15.7 m for the one at 15.0 m. Taken only when the runs are then regular.
                std::vector<double> ws = widths;
                std::size_t wm = 0;
                if (!ws.empty()) {
                    std::nth_element(ws.begin(), ws.begin() + static_cast<long>(ws.size() / 2), ws.end());
                    wm = static_cast<std::size_t>(ws[ws.size() / 2]);
                }
                const std::size_t tol = static_cast<std::size_t>(std::lround(2 * g.alpha / p.sampleStep));
                // Only where the seen runs are one element each, all of a width (within 2α): runs of
                // merged elements (NUIST building 2 split as one region: runs of 3-5 m) give no width.
                const bool alike = ws.size() >= 2 && std::all_of(ws.begin(), ws.end(), [&](double x) { return std::abs(x - static_cast<double>(wm)) <= static_cast<double>(tol); });
                if (alike) {
                    std::vector<std::uint8_t> comp2 = composite;
                    std::vector<char> unk2 = unknown;
                    std::vector<Run> runs2;
                    bool edited = false;
                    for (const Run& r : allRuns) {
                        if (!r.touchA && !r.touchB) {
                            runs2.push_back(r);
                            continue;
                        }
                        const std::size_t n = r.b - r.a;
                        if (r.touchA != r.touchB && n + tol >= wm) {
                            if (n <= wm + tol) {  // an element's width: its extent as seen
                                runs2.push_back(r);
                                continue;
                            }
                            const Run e = r.touchB ? Run{r.a, r.a + wm, false, true} : Run{r.b - wm, r.b, true, false};
                            for (std::size_t i = r.a; i < r.b; ++i)
                                if (i < e.a || i >= e.b) comp2[i] = 0, unk2[i] = 1;
                            runs2.push_back(e);
                        } else {
                            for (std::size_t i = r.a; i < r.b; ++i) comp2[i] = 0, unk2[i] = 1;
                        }
                        edited = true;
                    }
                    double pitch2 = 0;
                    if (edited && regularPitch(runs2, pitch2)) {
                        composite = std::move(comp2);
                        unknown = std::move(unk2);
                        runs = std::move(runs2);
                        pitch = pitch2;
                        regular = changed = true;
                    }
                }
                if (regular) {
                    std::nth_element(widths.begin(), widths.begin() + static_cast<long>(widths.size() / 2), widths.end());
                    const double width2 = 0.5 * widths[widths.size() / 2];
                    for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
                        const double c0 = 0.5 * static_cast<double>(runs[k].a + runs[k].b), c1 = 0.5 * static_cast<double>(runs[k + 1].a + runs[k + 1].b);
                        const int m = static_cast<int>(std::lround((c1 - c0) / pitch));
                        for (int j = 1; j < m; ++j) {
                            const double c = c0 + (c1 - c0) * j / m;
                            const long a = std::lround(c - width2), b = std::lround(c + width2);
                            if (a <= 0 || b >= static_cast<long>(nx)) continue;
                            // The element itself (the run less the window w) must lie in the unseen stretch.
                            // Its extent is known to about alpha (ragged boundary points, as above).
                            const long half = std::lround((0.5 * p.w + g.alpha) / p.sampleStep);
                            bool hidden = true;
                            for (long i = a + half; i < b - half && hidden; ++i) hidden = unknown[static_cast<std::size_t>(i)] != 0;
                            if (!hidden) continue;
                            std::fill(composite.begin() + a, composite.begin() + b, 1);
                            changed = true;
                        }
                    }
                }
            }
            if (changed) {
                g.functions.vertical = composite;
                g.columnLines = zeroIntervalMedians(composite, 0.0, p.sampleStep);
            }
        }
    }
    for (FloorRow& f : g.floors) {
        if (f.kind == FloorKind::Regular) {
            f.columnLines = g.columnLines;
        } else {
            // A ground or top floor has its own column lines; where its F(L_V) is 0 (no outline within
            // w/2 in the band: a pier between shop doors whose outlines the shadow rule dropped) the
            // regular floors' lines hold too (issue 11, NUIST with --ground-floor: doors shared tiles).
            std::vector<std::uint8_t> fv;
            f.columnLines = columnsOf(f, &fv);
            if (p.replicateNeedsEvidence) {
                for (double x : g.columnLines) {
                    const std::size_t k = static_cast<std::size_t>(std::lround(x / p.sampleStep));
                    const bool near = std::any_of(f.columnLines.begin(), f.columnLines.end(), [&](double c) { return std::abs(c - x) < 0.5; });
                    if (k < fv.size() && !fv[k] && !near) f.columnLines.push_back(x);
                }
                std::sort(f.columnLines.begin(), f.columnLines.end());
            }
        }
        f.openings = tileOpenings(g.boundary, f.bottom, f.top, f.columnLines, width);
    }
    g.ms.vertical = msSince(t);

    // ---- floor replication: occluded or sparse floors become copies of the confident one ----
    auto scannedShare = [&](double x0, double x1, double y0, double y1) {
        if (bigComp.empty()) return 1.0;
        long all = 0, scanned = 0;
        for (int cy = static_cast<int>(y0 / ecell); cy < er && cy * ecell < y1; ++cy)
            for (int cx = std::max(0, static_cast<int>(x0 / ecell)); cx < ec && cx * ecell < x1; ++cx) {
                ++all;
                const int c = comp[static_cast<std::size_t>(cy) * ec + cx];
                scanned += !(c >= 0 && bigComp[c]);
            }
        return all ? static_cast<double>(scanned) / static_cast<double>(all) : 1.0;
    };
    auto pct = [](double x) { return std::to_string(static_cast<int>(std::lround(100.0 * x))) + " %"; };
    for (int i = 0; i < nf; ++i) {
        FloorRow& f = g.floors[i];
        if (f.kind != FloorKind::Regular) f.replication = std::string(toString(f.kind)) + " floor: modelled on its own, never replicated";
        else if (i == g.confidentFloor) f.replication = "confident floor (the source of replication)";
        else if (!p.replicate) f.replication = "replication off";
    }
    if (p.replicate && g.confidentFloor >= 0 && p.replicateNeedsEvidence) {
        // Replication with evidence (issue 11): a floor's visible openings stay as measured; a tile gets
        // an element only where an occluder explains the missing evidence (the tile's scanned share is
        // under replicateBelow of the source's) and the floor's own visible part shows openings (or the
        // floor has no points at all). The copy comes from the same column of the confident floor, or
        // of the most confident floor that saw an opening there (up the column), and is placed at the
        // height of its own row's visible openings (along the row) before the confident floor's offset.
        const FloorRow& conf = g.floors[g.confidentFloor];
        std::vector<double> ex{0.0};
        ex.insert(ex.end(), conf.columnLines.begin(), conf.columnLines.end());
        ex.push_back(width);
        const std::size_t nt = ex.size() - 1;
        auto tileOfX = [&](double x) { return static_cast<std::size_t>(std::upper_bound(ex.begin() + 1, ex.end() - 1, x) - (ex.begin() + 1)); };
        auto openingIn = [&](const FloorRow& f, std::size_t j) -> const Opening2D* {
            for (const Opening2D& o : f.openings)
                if (!o.replicated && tileOfX(0.5 * (o.x0 + o.x1)) == j) return &o;
            return nullptr;
        };
        std::vector<int> byConfidence;
        for (int i = 0; i < nf; ++i)
            if (g.floors[i].kind == FloorKind::Regular) byConfidence.push_back(i);
        std::stable_sort(byConfidence.begin(), byConfidence.end(), [&](int a, int b) { return g.floors[a].confidence > g.floors[b].confidence; });
        auto median = [](std::vector<double> v) {
            std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
            return v[v.size() / 2];
        };
        std::vector<FloorRow> before = g.floors;  // visible openings only: sources never chain
        // An opening next to the convex hull may have lost its outline there to the hull-distance rule
        // (a door or shop window down to the ground, an opening under the roof edge): its extent is not
        // known, so it is no evidence of a window-like opening and no source to copy (gabled-shops: the
        // two end doors, cut at 0.58 m, passed as windows and the shop band got windows in every tile).
        auto cutByHull = [&](const Opening2D& o) { return !hullBandContinuation(o, hullBand, g.alpha, p.hullDistance).empty(); };
        for (FloorRow& f : before)
            f.openings.erase(std::remove_if(f.openings.begin(), f.openings.end(), cutByHull), f.openings.end());
        // Whether any point lies in [x0, x1) × [y0, y1).
        auto scannedAt = [&](double x0, double x1, double y0, double y1) {
            return std::any_of(points.begin(), points.end(), [&](const glm::dvec2& q) { return q.y >= y0 && q.y < y1 && q.x >= x0 && q.x < x1; });
        };
        for (int i = 0; i < nf; ++i) {
            FloorRow& f = g.floors[i];
            if (f.kind != FloorKind::Regular) continue;  // the confident floor too: its occluded tiles
            const bool floorLevel = f.size < p.replicateBelow * conf.size;
            long inBand = 0;
            for (const auto& q : points) inBand += q.y >= f.bottom && q.y < f.top;
            const bool noPoints = inBand == 0;
            // Tiles whose scan is occluded, and the visible openings of the tiles that are not.
            std::vector<char> occluded(nt, 0);
            std::vector<double> d0, d1;
            int visible = 0;
            for (std::size_t j = 0; j < nt; ++j) {
                const double mine = scannedShare(ex[j], ex[j + 1], f.bottom, f.top), ref = scannedShare(ex[j], ex[j + 1], conf.bottom, conf.top);
                // A shadow with no wall scanned in the tile's upper quarter or anywhere above it may be sky
                // (beside a gable, above a set-back, a crown over the wall's top): no evidence of wall there.
                const double yq = f.bottom + 0.75 * (f.top - f.bottom);
                // Nor is it sky where wall was scanned in the band's upper quarter on both sides of the tile: a
                // crown hiding whole columns up to the wall's top (tall-ground at 40 %: 10 of 50 windows were
                // left out). Beside a gable or above a hidden step one side is sky.
                // "Above the tile" is its middle half: a sliver of the neighbouring wall inside the tile
                // (its column line 2 cm left of a set-back's step) is no wall over the tile.
                const double quarter = 0.25 * (ex[j + 1] - ex[j]);
                auto wallAbove = [&] {
                    return scannedAt(ex[j] + quarter, ex[j + 1] - quarter, yq, std::numeric_limits<double>::max()) ||
                           (scannedAt(-1.0, ex[j], yq, f.top) && scannedAt(ex[j + 1], width + 1.0, yq, f.top));
                };
                // Relative to the confident floor's tile, unless that is occluded itself (a crown over every
                // floor of the column): then, as for the confident floor, to a fully scanned tile. The
                // point scans of wallAbove only for a tile that is short of points.
                const bool shadowed = mine < p.replicateBelow * (i == g.confidentFloor || ref < p.replicateBelow ? 1.0 : ref);
                occluded[j] = noPoints || (shadowed && wallAbove());
                const Opening2D* o = openingIn(before[i], j);
                if (!o || occluded[j]) continue;
                // Window-like: about the size (±35 %) of one of the confident floor's openings.
                bool like = false;
                for (const Opening2D& c : conf.openings)
                    like = like || (std::abs((o->x1 - o->x0) - (c.x1 - c.x0)) <= 0.35 * (c.x1 - c.x0) &&
                                     std::abs((o->y1 - o->y0) - (c.y1 - c.y0)) <= 0.35 * (c.y1 - c.y0));
                if (!like) continue;
                ++visible;
                if (const Opening2D* c = openingIn(conf, j)) {
                    d0.push_back(o->y0 - c->y0);
                    d1.push_back(o->y1 - c->y1);
                }
            }
            const long nOcc = std::count(occluded.begin(), occluded.end(), 1);
            if (nOcc == 0) {
                if (i == g.confidentFloor) continue;
                f.replication = floorLevel ? "not replicated: size " + pct(f.size / conf.size) + " of the confident floor's, but no tile is occluded"
                                           : "scanned: size " + pct(f.size / conf.size) + " of the confident floor's";
                continue;
            }
            // A row of its own kind (shop windows under windows): its visible openings repeat (sizes within
            // 15 % of their median) and sit centred in their tiles. It is evidence for its own row only.
            std::vector<const Opening2D*> seen;
            std::vector<double> sw, sh, soff;
            for (std::size_t j = 0; j < nt; ++j) {
                const Opening2D* o = openingIn(before[i], j);
                if (!o || occluded[j]) continue;
                seen.push_back(o);
                sw.push_back(o->x1 - o->x0);
                sh.push_back(o->y1 - o->y0);
                soff.push_back(std::abs(0.5 * (o->x0 + o->x1) - 0.5 * (ex[j] + ex[j + 1])));
            }
            bool rowRepeats = seen.size() >= 2 && median(soff) <= 0.15;
            if (rowRepeats) {
                const double mw = median(sw), mh = median(sh);
                for (const Opening2D* o : seen) rowRepeats = rowRepeats && std::abs((o->x1 - o->x0) - mw) <= 0.15 * mw && std::abs((o->y1 - o->y0) - mh) <= 0.15 * mh;
            }
            const bool rowOnly = !noPoints && visible == 0 && rowRepeats;
            if (!noPoints && visible == 0 && !rowRepeats) {
                f.replication = "not replicated: " + std::to_string(nOcc) + " occluded tile(s), but its visible part (" + pct(f.coverage) +
                                " covered) shows no window-like openings";
                continue;
            }
            // The row's own visible window-like openings: their median size and height, and whether they
            // sit centred in their tiles (then an occluded tile that no floor saw is implied by the row).
            std::vector<double> rw, ry0, ry1, roff;
            for (std::size_t j = 0; j < nt; ++j) {
                const Opening2D* o = openingIn(before[i], j);
                if (!o || occluded[j]) continue;
                if (rowOnly) {
                    rw.push_back(o->x1 - o->x0);
                    ry0.push_back(o->y0);
                    ry1.push_back(o->y1);
                    roff.push_back(std::abs(0.5 * (o->x0 + o->x1) - 0.5 * (ex[j] + ex[j + 1])));
                    continue;
                }
                for (const Opening2D& c : conf.openings)
                    if (std::abs((o->x1 - o->x0) - (c.x1 - c.x0)) <= 0.35 * (c.x1 - c.x0) && std::abs((o->y1 - o->y0) - (c.y1 - c.y0)) <= 0.35 * (c.y1 - c.y0)) {
                        rw.push_back(o->x1 - o->x0);
                        ry0.push_back(o->y0);
                        ry1.push_back(o->y1);
                        roff.push_back(std::abs(0.5 * (o->x0 + o->x1) - 0.5 * (ex[j] + ex[j + 1])));
                        break;
                    }
            }
            const std::vector<double>& rowLike = rw;
            const bool rowCentred = !roff.empty() && median(roff) <= 0.15;
            const double rowW = rw.empty() ? 0.0 : median(rw), rowY0 = ry0.empty() ? 0.0 : median(ry0), rowY1 = ry1.empty() ? 0.0 : median(ry1);
            // Along the row: the visible openings' heights; else the floor offset refined by the y alignment.
            const double fallback = (f.bottom - conf.bottom) + alignRows(grids[g.confidentFloor], grids[i], maxShift) * cell;
            const double dy0 = d0.empty() ? fallback : median(d0), dy1 = d1.empty() ? fallback : median(d1);
            int done = 0;
            for (std::size_t j = 0; j < nt; ++j) {
                if (!occluded[j]) continue;
                // Source: the confident floor's opening in this column, else the most confident floor's
                // visible one (up the column).
                int src = -1;
                const Opening2D* so = rowOnly ? nullptr : openingIn(before[g.confidentFloor], j);
                if (so) src = g.confidentFloor;
                for (std::size_t k = 0; !so && !rowOnly && k < byConfidence.size(); ++k) {
                    const int fi = byConfidence[k];
                    if (fi == i) continue;
                    const double share = scannedShare(ex[j], ex[j + 1], g.floors[fi].bottom, g.floors[fi].top);
                    if (share < p.replicateBelow) continue;
                    if ((so = openingIn(before[fi], j))) src = fi;
                }
                Opening2D implied;
                if (!so && rowLike.size() >= 2 && rowCentred) {
                    // Along the row: no floor saw this column, but the row's visible window-like openings
                    // sit centred in their tiles: the occluded tile gets the row's median opening, centred.
                    const double cx = 0.5 * (ex[j] + ex[j + 1]);
                    implied = {cx - 0.5 * rowW, rowY0, cx + 0.5 * rowW, rowY1, true, i};
                    if (implied.x0 > ex[j] && implied.x1 < ex[j + 1]) {
                        so = &implied;
                        src = i;
                    }
                }
                if (!so) continue;
                const FloorRow& sf = g.floors[src];
                Opening2D o = *so;
                // The source floor's opening relative to the confident floor's row, then this row's offset.
                const double r0 = src == g.confidentFloor ? 0.0 : (sf.bottom - conf.bottom), r1 = r0;
                o.y0 = std::clamp(src == i ? so->y0 : so->y0 - r0 + dy0, f.bottom, f.top);
                o.y1 = std::clamp(src == i ? so->y1 : so->y1 - r1 + dy1, f.bottom, f.top);
                o.replicated = true;
                o.sourceFloor = src;
                if (!(o.y1 > o.y0)) continue;
                auto inTile = [&](const Opening2D& q) { return tileOfX(0.5 * (q.x0 + q.x1)) == j; };
                f.openings.erase(std::remove_if(f.openings.begin(), f.openings.end(), inTile), f.openings.end());
                f.openings.push_back(o);
                ++done;
            }
            std::sort(f.openings.begin(), f.openings.end(), [](const Opening2D& a, const Opening2D& b) { return a.x0 < b.x0; });
            f.replicatedTiles = done;
            f.replicated = floorLevel && done > 0;
            f.replication = std::string(i == g.confidentFloor ? "confident floor; " : "") + (done > 0 ? "replicated " + std::to_string(done) + " of " + std::to_string(nOcc) + " occluded tile(s)"
                                      : "not replicated: " + std::to_string(nOcc) + " occluded tile(s), no column shows an opening there") +
                            (noPoints ? " (no points in the band)"
                             : rowOnly ? ", evidence: " + std::to_string(seen.size()) + " repeated openings of the row's own kind, implied along the row"
                                      : ", evidence: " + std::to_string(visible) + " visible opening(s) in the row" +
                                            (d0.empty() ? ", aligned by the floor offset" : ", aligned to them"));
        }
        return;
    }
    if (p.replicate && g.confidentFloor >= 0) {
        const FloorRow& conf = g.floors[g.confidentFloor];
        for (int i = 0; i < nf; ++i) {
            FloorRow& f = g.floors[i];
            if (i == g.confidentFloor || f.kind != FloorKind::Regular || f.size >= p.replicateBelow * conf.size) continue;
            // Translate by the floor offset, refined by the same y alignment used for Sim.
            const double dy = (f.bottom - conf.bottom) + alignRows(grids[g.confidentFloor], grids[i], maxShift) * cell;
            f.openings.clear();
            for (Opening2D o : conf.openings) {
                o.y0 = std::clamp(o.y0 + dy, f.bottom, f.top);
                o.y1 = std::clamp(o.y1 + dy, f.bottom, f.top);
                o.replicated = true;
                if (o.y1 > o.y0) f.openings.push_back(o);
            }
            f.columnLines = conf.columnLines;
            f.replicated = true;
            f.replication = "replicated: size " + pct(f.size / conf.size) + " of the confident floor's (the paper's rule)";
        }
        if (p.replicateTiles && !bigComp.empty()) {
            std::vector<double> ex{0.0};
            ex.insert(ex.end(), conf.columnLines.begin(), conf.columnLines.end());
            ex.push_back(width);
            for (int i = 0; i < nf; ++i) {
                FloorRow& f = g.floors[i];
                if (i == g.confidentFloor || f.kind != FloorKind::Regular || f.replicated) continue;
                const double dy = (f.bottom - conf.bottom) + alignRows(grids[g.confidentFloor], grids[i], maxShift) * cell;
                for (std::size_t j = 0; j + 1 < ex.size(); ++j) {
                    const double mine = scannedShare(ex[j], ex[j + 1], f.bottom, f.top);
                    const double ref = scannedShare(ex[j], ex[j + 1], conf.bottom, conf.top);
                    if (mine >= p.replicateBelow * ref) continue;
                    auto inTile = [&](const Opening2D& o) { const double c = 0.5 * (o.x0 + o.x1); return c >= ex[j] && c < ex[j + 1]; };
                    f.openings.erase(std::remove_if(f.openings.begin(), f.openings.end(), inTile), f.openings.end());
                    for (Opening2D o : conf.openings) {
                        if (!inTile(o)) continue;
                        o.y0 = std::clamp(o.y0 + dy, f.bottom, f.top);
                        o.y1 = std::clamp(o.y1 + dy, f.bottom, f.top);
                        o.replicated = true;
                        if (o.y1 > o.y0) f.openings.push_back(o);
                    }
                    ++f.replicatedTiles;
                }
                if (f.replicatedTiles > 0) f.replication = std::to_string(f.replicatedTiles) + " occluded tile(s) replicated";
                else if (f.replication.empty()) f.replication = "scanned: size " + pct(f.size / conf.size) + " of the confident floor's";
            }
        }
    }
}

// Where the top of the wall's outline steps (a gable beside a lower house, a set-back): cut positions
// in wall metres, left to right. The top of a column of ecell-wide cells is its highest occupied cell
// with an occupied cell below (a stray point is no wall); a step is a change of at least regionStep
// between the medians of the 0.8 m on either side. The cut goes into the nearest vertical gap of the
// boundary points below the lower top (at most 2 points within ±w/2), at the gap's middle.
static std::vector<double> regionCuts(const std::vector<glm::dvec2>& points, const std::vector<glm::dvec2>& boundary, double width,
                                      double height, double ecell, const SplitParams& p, std::vector<double>* tops) {
    std::vector<double> cuts;
    if (!(p.regionStep > 0)) return cuts;
    const int ec = static_cast<int>(std::ceil(width / ecell)) + 1, er = static_cast<int>(std::ceil(height / ecell)) + 1;
    std::vector<char> occ(static_cast<std::size_t>(ec) * er, 0);
    for (const auto& q : points) {
        const int cx = static_cast<int>(q.x / ecell), cy = static_cast<int>(q.y / ecell);
        if (cx >= 0 && cy >= 0 && cx < ec && cy < er) occ[static_cast<std::size_t>(cy) * ec + cx] = 1;
    }
    std::vector<double> top(static_cast<std::size_t>(ec), 0.0);
    for (int cx = 0; cx < ec; ++cx)
        for (int cy = er - 1; cy >= 1; --cy)
            if (occ[static_cast<std::size_t>(cy) * ec + cx] && occ[static_cast<std::size_t>(cy - 1) * ec + cx]) {
                top[static_cast<std::size_t>(cx)] = std::min(height, (cy + 1) * ecell);
                break;
            }
    if (tops) *tops = top;
    const int side = std::max(2, static_cast<int>(std::lround(0.8 / ecell)));
    auto median = [&](int a, int b) {  // of the non-empty columns in [a, b)
        std::vector<double> v;
        for (int c = std::max(0, a); c < std::min(ec, b); ++c)
            if (top[static_cast<std::size_t>(c)] > 0) v.push_back(top[static_cast<std::size_t>(c)]);
        if (v.size() < 2) return -1.0;
        std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    struct Step {
        int b;
        double strength, low;
    };
    std::vector<Step> steps;
    for (int b = side; b + side <= ec; ++b) {
        const double l = median(b - side, b), r = median(b, b + side);
        if (l < 0 || r < 0 || std::abs(l - r) < p.regionStep) continue;
        if (!steps.empty() && b - steps.back().b <= side) {
            if (std::abs(l - r) > steps.back().strength) steps.back() = {b, std::abs(l - r), std::min(l, r)};
            continue;
        }
        steps.push_back({b, std::abs(l - r), std::min(l, r)});
    }
    // The medians tie over a few columns around a step: the step is where adjacent columns differ most.
    for (Step& st : steps) {
        int best = st.b;
        for (int b = std::max(1, st.b - side); b <= std::min(ec - 1, st.b + side); ++b)
            if (std::abs(top[static_cast<std::size_t>(b)] - top[static_cast<std::size_t>(b - 1)]) >
                std::abs(top[static_cast<std::size_t>(best)] - top[static_cast<std::size_t>(best - 1)]))
                best = b;
        st.b = best;
    }
    const double step = 0.01, half = 0.5 * p.w;
    for (const Step& st : steps) {
        // An outline is straight: the lower side's top stays flat (±0.3 m) over 1.6 m from the step. The
        // round lower edge of a tree crown hiding the wall's top is no set-back.
        {
            const bool leftLow = median(st.b - side, st.b) < median(st.b, st.b + side);
            double lo = 1e9, hi = -1e9;
            for (int k = 0; k < 2 * side; ++k) {
                const int c = leftLow ? st.b - 1 - k : st.b + k;
                if (c < 0 || c >= ec || top[static_cast<std::size_t>(c)] <= 0) continue;
                lo = std::min(lo, top[static_cast<std::size_t>(c)]);
                hi = std::max(hi, top[static_cast<std::size_t>(c)]);
            }
            if (!(hi - lo <= 0.3)) continue;
        }
        const double xs = st.b * ecell;
        const long n = std::lround(2 * p.regionSearch / step);
        std::vector<int> count(static_cast<std::size_t>(n + 1), 0);
        for (const auto& q : boundary) {
            if (q.y >= st.low - half) continue;
            const long a = std::max(0L, std::lround((q.x - half - (xs - p.regionSearch)) / step));
            const long b = std::min(n, std::lround((q.x + half - (xs - p.regionSearch)) / step));
            for (long i = a; i <= b; ++i) ++count[static_cast<std::size_t>(i)];
        }
        // A cut goes through wall (a pier between doors), not through an opening whose outline the
        // shadow rule dropped: every empty cell on the line below the lower top counts as 3 points.
        for (long i = 0; i <= n; ++i) {
            const int cx = static_cast<int>((xs - p.regionSearch + static_cast<double>(i) * step) / ecell);
            if (cx < 0 || cx >= ec) continue;
            for (int cy = 0; (cy + 1) * ecell <= st.low; ++cy) count[static_cast<std::size_t>(i)] += 3 * !occ[static_cast<std::size_t>(cy) * ec + cx];
        }
        long best = -1;
        for (long i = 0; i <= n; ++i) {
            const double x = xs - p.regionSearch + i * step;
            if (x < 1.0 || x > width - 1.0 || count[static_cast<std::size_t>(i)] > 2) continue;
            if (best < 0 || count[static_cast<std::size_t>(i)] < count[static_cast<std::size_t>(best)] ||
                (count[static_cast<std::size_t>(i)] == count[static_cast<std::size_t>(best)] && std::abs(i - n / 2) < std::abs(best - n / 2)))
                best = i;
        }
        if (best < 0) continue;
        long a = best, b = best;
        while (a > 0 && count[static_cast<std::size_t>(a - 1)] <= count[static_cast<std::size_t>(best)]) --a;
        while (b < n && count[static_cast<std::size_t>(b + 1)] <= count[static_cast<std::size_t>(best)]) ++b;
        const double x = xs - p.regionSearch + 0.5 * static_cast<double>(a + b) * step;
        if (cuts.empty() || x - cuts.back() >= 1.0) cuts.push_back(x);
    }
    return cuts;
}

// Splits each region on its own (splitRegion) and gathers the regions' floors into g.
static void splitRegions(const std::vector<glm::dvec2>& points, double width, double height, const SplitParams& p, FacadeGrid& g,
                         const std::vector<int>& comp, const std::vector<char>& bigComp, int ec, int er, double ecell,
                         const std::vector<glm::dvec2>& hull, const std::vector<glm::dvec2>& hullBand) {
    std::vector<double> tops;
    const std::vector<double> cuts = regionCuts(points, g.boundary, width, height, ecell, p, &tops);
    std::vector<double> edges{0.0};
    edges.insert(edges.end(), cuts.begin(), cuts.end());
    edges.push_back(width);
    if (edges.size() == 2) {
        splitRegion(points, width, height, p, g, comp, bigComp, ec, er, ecell, hull, hullBand);
        FacadeRegion r;
        r.x0 = 0.0;
        r.x1 = width;
        r.top = height;
        r.floorCount = static_cast<int>(g.floors.size());
        r.confidentFloor = g.confidentFloor;
        r.floorLines = g.floorLines;
        r.columnLines = g.columnLines;
        for (FloorRow& f : g.floors) f.x1 = width;
        g.regions.push_back(std::move(r));
        return;
    }
    std::vector<double> allColumns;
    double bestArea = -1;
    for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
        const double xa = edges[k], xb = edges[k + 1];
        double top = 0;
        // Columns at least 0.4 m inside the region's cuts: the cut lies in a gap between the elements
        // below, which need not be where the outline steps.
        const double ia = k > 0 ? xa + 0.4 : xa, ib = k + 2 < edges.size() ? xb - 0.4 : xb;
        for (int cx = static_cast<int>(std::ceil(ia / ecell)); cx < static_cast<int>(tops.size()) && (cx + 1) * ecell <= ib; ++cx)
            top = std::max(top, tops[static_cast<std::size_t>(cx)]);
        top = std::clamp(top, std::min(height, 2.0 * p.minFloorHeight), height);
        std::vector<glm::dvec2> pts;
        for (const auto& q : points)
            if (q.x >= xa && q.x < xb && q.y <= top) pts.push_back({q.x - xa, q.y});
        FacadeGrid r;
        r.width = xb - xa;
        r.height = top;
        r.alpha = g.alpha;
        r.spacing = g.spacing;
        // A region lower than the wall has its top edge inside the wall's convex hull: that outline is
        // no opening, so it is dropped as the hull's neighbourhood is (SplitParams::hullDistance).
        const double outline = top < height - ecell ? top - p.hullDistance : std::numeric_limits<double>::max();
        for (const auto& q : g.boundary)
            if (q.x >= xa && q.x < xb && q.y <= top && q.y < outline) r.boundary.push_back({q.x - xa, q.y});
        if (pts.size() < 10) continue;
        // The region's empty-cell components: the wall's, resampled at the region's cell centres.
        const int rec = static_cast<int>(std::ceil(r.width / ecell)) + 1, rer = static_cast<int>(std::ceil(top / ecell)) + 1;
        std::vector<int> rcomp;
        if (!bigComp.empty()) {
            rcomp.assign(static_cast<std::size_t>(rec) * rer, -2);
            for (int cy = 0; cy < rer && cy < er; ++cy)
                for (int cx = 0; cx < rec; ++cx) {
                    const int wx = static_cast<int>((xa + (cx + 0.5) * ecell) / ecell);
                    if (wx >= 0 && wx < ec) rcomp[static_cast<std::size_t>(cy) * rec + cx] = comp[static_cast<std::size_t>(cy) * ec + wx];
                }
        }
        std::vector<glm::dvec2> rhull = hull, rband;
        for (auto& q : rhull) q.x -= xa;
        for (const auto& q : hullBand)
            if (q.x >= xa && q.x < xb && q.y <= top) rband.push_back({q.x - xa, q.y});
        splitRegion(pts, r.width, top, p, r, rcomp, bigComp, rec, rer, ecell, rhull, rband);
        FacadeRegion reg;
        reg.x0 = xa;
        reg.x1 = xb;
        reg.top = top;
        reg.firstFloor = static_cast<int>(g.floors.size());
        reg.floorCount = static_cast<int>(r.floors.size());
        reg.confidentFloor = r.confidentFloor >= 0 ? reg.firstFloor + r.confidentFloor : -1;
        reg.floorLines = r.floorLines;
        for (double c : r.columnLines) reg.columnLines.push_back(c + xa);
        for (FloorRow f : r.floors) {
            f.x0 = xa;
            f.x1 = xb;
            f.region = static_cast<int>(g.regions.size());
            for (double& c : f.columnLines) c += xa;
            for (Opening2D& o : f.openings) {
                o.x0 += xa;
                o.x1 += xa;
                if (o.sourceFloor >= 0) o.sourceFloor += reg.firstFloor;
            }
            g.floors.push_back(std::move(f));
        }
        allColumns.insert(allColumns.end(), reg.columnLines.begin(), reg.columnLines.end());
        if (k > 0) allColumns.push_back(xa);
        const double area = r.width * top;
        if (area > bestArea) {
            bestArea = area;
            g.floorLines = reg.floorLines;
            g.confidentFloor = reg.confidentFloor;
            g.functions = r.functions;
            g.functions.x0 += xa;
        }
        g.ms.horizontal += r.ms.horizontal;
        g.ms.vertical += r.ms.vertical;
        g.ms.confidence += r.ms.confidence;
        g.regions.push_back(std::move(reg));
    }
    std::sort(allColumns.begin(), allColumns.end());
    g.columnLines = allColumns;
}

FacadeGrid splitFacade(const std::vector<glm::dvec2>& points, double width, double height, const SplitParams& p) {
    if (!(p.h > 0) || !(p.w > 0) || !(p.sampleStep > 0) || !(p.gridCell > 0) || p.alpha < 0 || p.hullDistance < 0)
        throw InvalidArgumentError("façade split: h, w, the sample step and the grid cell must be positive, alpha and d not negative");
    if (!(width > 0) || !(height > 0)) throw InvalidArgumentError("façade split: the wall rectangle is empty");
    if (points.size() < 10) throw InvalidArgumentError("façade split: the wall has only " + std::to_string(points.size()) + " points");
    FacadeGrid g;
    g.width = width;
    g.height = height;

    // ---- boundary points (alpha shape minus those near the convex hull) ----
    auto t = Clock::now();
    g.spacing = estimateSpacing(points);
    // The default alpha also covers the sparsest well-scanned part of the wall (issue 11): a street
    // scan's spacing grows with height (0.05 m at the ground, 0.13 m at 22 m on the tall-ground
    // building: sparse 10 % at 0.12 m, 1.9 × the mean), and an alpha of 2 × the MEAN spacing opens
    // false holes all over the upper floors, whose outlines then fill F(L_V) with ones.
    // Only where the density really varies (the sparse 10 % over 1.5 × the mean): elsewhere the mean
    // speaks for the wall, and a larger alpha would only blunt the outlines.
    const double sparse = p.alpha > 0 ? 0.0 : sparseSpacing(points);
    g.alpha = p.alpha > 0 ? p.alpha : std::max({0.1, 2.0 * g.spacing, sparse > 1.5 * g.spacing ? 2.0 * sparse : 0.0});
    // One point per alpha/2 cell: the alpha disc cannot slip between such points, so the holes the
    // alpha shape sees are unchanged, while dense scans (4.7 M points) shrink to what the wall area
    // needs — the Delaunay triangulation dominates otherwise.
    std::vector<glm::dvec2> thin;
    {
        const double cell = g.alpha / 2;
        const auto [x0, y0, x1, y1] = boundsOf(points);
        const std::size_t cols = static_cast<std::size_t>((x1 - x0) / cell) + 1, rows = static_cast<std::size_t>((y1 - y0) / cell) + 1;
        if (cols * rows < 64u * 1024 * 1024) {
            std::vector<std::uint8_t> taken(cols * rows, 0);
            for (const auto& q : points) {
                const std::size_t k = static_cast<std::size_t>((q.y - y0) / cell) * cols + static_cast<std::size_t>((q.x - x0) / cell);
                if (!taken[k]) {
                    taken[k] = 1;
                    // A tiny deterministic jitter (1e-3 of a cell): scanners sample on regular angular
                    // grids, and co-circular points send the Delaunay predicates to exact arithmetic.
                    const std::uint64_t hsh = (k + 1) * 0x9E3779B97F4A7C15ull;
                    const double jx = (static_cast<double>(hsh >> 40) / 16777216.0 - 0.5) * 1e-3 * cell;
                    const double jy = (static_cast<double>((hsh >> 16) & 0xFFFFFF) / 16777216.0 - 0.5) * 1e-3 * cell;
                    thin.push_back({q.x + jx, q.y + jy});
                }
            }
        } else {
            thin = points;
        }
    }
    const std::vector<std::uint32_t> bidx = alphaShapeBoundary(thin, g.alpha);
    const std::vector<glm::dvec2> hull = convexHull(thin);
    // Occlusion shadows: 4-connected empty cells (cell = 2 alpha: the alpha shape sees no hole much
    // smaller, and at ~16 points per cell neither random gaps nor the scan-line pattern of a solid
    // wall leave empty cells) forming a region larger than maxHoleArea, or touching the wall
    // rectangle's border (outside the scanned wall).
    const double ecell = 2.0 * g.alpha;
    const int ec = static_cast<int>(std::ceil(width / ecell)) + 1, er = static_cast<int>(std::ceil(height / ecell)) + 1;
    std::vector<int> comp(static_cast<std::size_t>(ec) * er, -1);  // -2 occupied, else component id
    std::vector<char> bigComp;
    if (p.maxHoleArea > 0) {
        for (const auto& q : points) {
            const int cx = static_cast<int>(q.x / ecell), cy = static_cast<int>(q.y / ecell);
            if (cx >= 0 && cy >= 0 && cx < ec && cy < er) comp[static_cast<std::size_t>(cy) * ec + cx] = -2;
        }
        std::vector<int> stack;
        for (int start = 0; start < ec * er; ++start) {
            if (comp[start] != -1) continue;
            const int id = static_cast<int>(bigComp.size());
            bool border = false;
            long cells = 0;
            stack.assign(1, start);
            comp[start] = id;
            while (!stack.empty()) {
                const int k = stack.back();
                stack.pop_back();
                ++cells;
                const int x = k % ec, y = k / ec;
                // With groundOpenings a region reaching only the bottom edge is judged by its area.
                border = border || x == 0 || x == ec - 1 || y == er - 1 || (y == 0 && !p.groundOpenings);
                const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
                for (const auto& n : nb) {
                    if (n[0] < 0 || n[1] < 0 || n[0] >= ec || n[1] >= er) continue;
                    const int kk = n[1] * ec + n[0];
                    if (comp[kk] == -1) {
                        comp[kk] = id;
                        stack.push_back(kk);
                    }
                }
            }
            bigComp.push_back(border || static_cast<double>(cells) * ecell * ecell > p.maxHoleArea);
        }
    }
    auto nearShadow = [&](const glm::dvec2& q) {
        if (bigComp.empty()) return false;
        const int cx = static_cast<int>(q.x / ecell), cy = static_cast<int>(q.y / ecell);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int x = cx + dx, y = cy + dy;
                if (x < 0 || y < 0 || x >= ec || y >= er) continue;
                const int c = comp[static_cast<std::size_t>(y) * ec + x];
                if (c >= 0 && bigComp[c]) return true;
            }
        return false;
    };
    // The hull band: boundary points dropped by the hull rule that lie at least alpha inside the hull (not
    // the wall's own edge): outlines of openings next to it, which replication must not take as whole.
    std::vector<glm::dvec2> hullBand;
    for (std::uint32_t i : bidx) {
        const glm::dvec2& q = thin[i];
        if (nearShadow(q)) continue;
        double d = std::numeric_limits<double>::max();
        for (std::size_t k = 0; k < hull.size(); ++k) d = std::min(d, segmentDistance(q, hull[k], hull[(k + 1) % hull.size()]));
        if (d > p.hullDistance) g.boundary.push_back(q);
        else if (d >= g.alpha) hullBand.push_back(q);
    }
    g.ms.boundary = msSince(t);

    splitRegions(points, width, height, p, g, comp, bigComp, ec, er, ecell, hull, hullBand);
    // An opening cut by the hull rule (a door down to the ground) stopped d short of the hull: its box
    // now reaches as far as its outline does (down to the wall's bottom edge when that reaches it), and
    // those outline points are boundary again, so the fitting sees the door's whole height
    // (gabled-shops: the end doors took the window template at 0.9-2.5 m; tall-ground: a trunk's shadow
    // took the small one). Replication has already treated such openings as of unknown extent.
    for (FloorRow& f : g.floors)
        for (Opening2D& o : f.openings) {
            if (o.replicated) continue;
            // Downwards only: at the wall's top and sides the band also holds the noisy outline of the wall
            // itself (the typed building at sigma 0.1: a top-floor window's box ran up to the wall's top).
            std::vector<glm::dvec2> run = hullBandContinuation(o, hullBand, g.alpha, p.hullDistance);
            run.erase(std::remove_if(run.begin(), run.end(), [&](const glm::dvec2& q) { return q.y >= o.y0 || q.x < o.x0 - g.alpha || q.x > o.x1 + g.alpha; }),
                      run.end());
            if (run.size() < 3) continue;
            for (const glm::dvec2& q : run) o.y0 = std::max(f.bottom, std::min(o.y0, q.y));
            // Its outline ran down through the band to the wall's own edge (within 2 alpha of the bottom: a
            // door's sides do; a sill just under d only dips into the band, the typed building's tall windows).
            if (f.bottom <= 0.0 && o.y0 - f.bottom <= 2.0 * g.alpha) o.y0 = f.bottom;
            g.boundary.insert(g.boundary.end(), run.begin(), run.end());
        }
    return g;
}

}  // namespace fenestra::lidar

