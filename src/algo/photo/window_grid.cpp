#include "algo/photo/window_grid.h"

#include "algo/photo/potts_dp.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <numeric>

namespace fenestra {
namespace {

// The profiles of one region along one axis: n units (rows for h, columns for v) of L samples.
struct Chain {
    int start = 0;  // image coordinate of unit 0
    int n = 0;
    int L = 0;
    std::vector<double> band;   // per unit: mean |d/dt| of the grey image blurred across the units
    std::vector<double> dark;   // per unit: minus the mean grey value (windows are mostly darker than the wall)
    std::vector<double> contrast;  // per unit (rows only): |mean grey inside the mask - outside|; 0 without a mask
    std::vector<double> edge;   // per boundary b (between unit b-1 and b; edge[0] = 0): mean |grey(b) - grey(b-1)| blurred along the units
    // Columns without a mask, with floorRefineV on and when the blur radii agree: the ROW profiles
    // (band, dark) of the same passes, from which the window rows are found without reading the
    // image again. Else empty.
    std::vector<double> rowBand, rowDark;
};

// Box average of radius r over [i - r, i + r] clipped to [0, n), one row.
void blurRow(const float* in, float* out, int n, int r) {
    if (r <= 0) {
        std::copy(in, in + n, out);
        return;
    }
    double sum = 0.0;
    for (int i = 0; i <= std::min(r, n - 1); ++i) sum += in[i];
    for (int i = 0; i < n; ++i) {
        const int a = std::max(0, i - r), b = std::min(n - 1, i + r);
        out[i] = static_cast<float>(sum / (b - a + 1));
        if (i + r + 1 < n) sum += in[i + r + 1];
        if (i - r >= 0) sum -= in[i - r];
    }
}

// Grey rows of a region, converted from the RGB image when asked for (no region-sized buffer: a
// one-shot CLI call would pay a page fault per 4 KiB of it, more than the profiles cost).
class GreyRows {
public:
    GreyRows(const ImageRgb8& image, const PixelRect& r) : m_image(image), m_r(r) {}
    int width() const { return m_r.w; }
    int height() const { return m_r.h; }
    void row(int y, float* dst) const {
        const std::uint8_t* px = m_image.at(m_r.x, m_r.y + y);
        for (int x = 0; x < m_r.w; ++x, px += 3) dst[x] = 0.299f * px[0] + 0.587f * px[1] + 0.114f * px[2];
    }

private:
    const ImageRgb8& m_image;
    PixelRect m_r;
};

// Rows averaged over [y - r, y + r] clipped to [0, H), one y after the other (a rolling sum:
// row-major and vectorisable). The 2r + 2 grey rows in the window are kept, so each row is
// converted once (a row leaves the sum with exactly the values it entered with).
class RollingRows {
public:
    RollingRows(const GreyRows& g, int r)
        : m_g(g), m_W(g.width()), m_H(g.height()), m_r(r), m_slots(std::min(2 * r + 2, m_H)),
          m_sum(static_cast<std::size_t>(m_W), 0.0f), m_rows(static_cast<std::size_t>(m_slots) * static_cast<std::size_t>(m_W)),
          m_out(static_cast<std::size_t>(m_W)) {
        for (int y = 0; y <= std::min(r, m_H - 1); ++y) add(y);
    }
    // The blurred row y; call with y = 0, 1, 2, ... in order.
    const float* row(int y) {
        const int a = std::max(0, y - m_r), b = std::min(m_H - 1, y + m_r);
        const float inv = 1.0f / static_cast<float>(b - a + 1);
        for (int x = 0; x < m_W; ++x) m_out[static_cast<std::size_t>(x)] = m_sum[static_cast<std::size_t>(x)] * inv;
        if (y + m_r + 1 < m_H) add(y + m_r + 1);
        if (y - m_r >= 0) {
            const float* old = slot(y - m_r);
            for (int x = 0; x < m_W; ++x) m_sum[static_cast<std::size_t>(x)] -= old[x];
        }
        return m_out.data();
    }

private:
    float* slot(int y) { return m_rows.data() + static_cast<std::size_t>(y % m_slots) * static_cast<std::size_t>(m_W); }
    void add(int y) {
        float* t = slot(y);
        m_g.row(y, t);
        for (int x = 0; x < m_W; ++x) m_sum[static_cast<std::size_t>(x)] += t[x];
    }
    const GreyRows& m_g;
    int m_W, m_H, m_r, m_slots;
    std::vector<float> m_sum, m_rows, m_out;
};

// band: edges that run ACROSS several units (window sides, mullions for h), read after blurring
// across the units (radius bandBlur·n), so short texture (brick, noise) cancels. edge: edges that
// run ALONG the unit for a while (window tops, sills for h), after blurring along the units
// (radius edgeBlur·L). dark: minus the mean grey. `mask` (length L, or null) restricts the samples
// along the unit. Everything is computed row-major from the region's grey image for both axes.
Chain regionProfiles(const ImageRgb8& image, const PixelRect& r, bool horizontal, const GridSplitParams& p, const std::vector<char>* mask,
                     bool needEdge) {
    const int W = r.w, H = r.h;
    const GreyRows g(image, r);
    std::vector<float> src(static_cast<std::size_t>(W));
    Chain c;
    c.start = horizontal ? r.y : r.x;
    c.n = horizontal ? H : W;
    c.L = horizontal ? W : H;
    std::vector<float> w(static_cast<std::size_t>(c.L), 1.0f);
    double wSum = c.L;
    if (mask) {
        wSum = 0.0;
        for (int t = 0; t < c.L; ++t) wSum += w[static_cast<std::size_t>(t)] = (*mask)[static_cast<std::size_t>(t)] ? 1.0f : 0.0f;
    }
    const double inv = 1.0 / std::max(1.0, wSum);
    c.band.assign(static_cast<std::size_t>(c.n), 0.0);
    c.edge.assign(static_cast<std::size_t>(c.n), 0.0);
    c.dark.assign(static_cast<std::size_t>(c.n), 0.0);
    c.contrast.assign(static_cast<std::size_t>(c.n), 0.0);
    const int rb = static_cast<int>(std::lround(p.bandBlur * c.n));
    const int re = static_cast<int>(std::lround(p.edgeBlur * c.L));
    std::vector<float> cur(static_cast<std::size_t>(W)), prev(static_cast<std::size_t>(W));
    if (horizontal) {
        // band[y] = sum_x w |B(y, x+1) - B(y, x)|, B = g blurred vertically by rb.
        RollingRows vb(g, rb);
        for (int y = 0; y < H; ++y) {
            const float* row = vb.row(y);
            double s = 0.0;
            for (int x = 1; x < W; ++x) s += w[static_cast<std::size_t>(x)] * std::abs(row[x] - row[x - 1]);
            c.band[static_cast<std::size_t>(y)] = s * inv;
        }
        // edge[y] = sum_x w |C(y, x) - C(y-1, x)|, C = g blurred horizontally by re.
        for (int y = 0; y < H; ++y) {
            g.row(y, src.data());
            blurRow(src.data(), cur.data(), W, re);
            double e = 0.0, d = 0.0, all = 0.0;
            for (int x = 0; x < W; ++x) d += w[static_cast<std::size_t>(x)] * src[x];
            if (mask && wSum > 0 && wSum < W) {
                for (int x = 0; x < W; ++x) all += src[x];
                c.contrast[static_cast<std::size_t>(y)] = std::abs(d / wSum - (all - d) / (W - wSum));
            }
            if (y > 0 && needEdge)
                for (int x = 0; x < W; ++x) e += w[static_cast<std::size_t>(x)] * std::abs(cur[static_cast<std::size_t>(x)] - prev[static_cast<std::size_t>(x)]);
            c.edge[static_cast<std::size_t>(y)] = e * inv;
            c.dark[static_cast<std::size_t>(y)] = -d * inv;
            cur.swap(prev);
        }
    } else {
        // band[x] = sum_y w |C(y+1, x) - C(y, x)|, C = g blurred horizontally by rb (across the columns).
        std::vector<double> band(static_cast<std::size_t>(W), 0.0), edge(static_cast<std::size_t>(W), 0.0), dark(static_cast<std::size_t>(W), 0.0);
        // The rows' band profile needs the image blurred vertically by bandBlur·H, which the edge
        // pass below has when edgeBlur·H rounds to the same radius (the defaults). Only the floors'
        // refinement reads them (floorColumnLines), so they are made only when it is on.
        const bool rows = p.floorRefineV > 0.0 && !mask && needEdge && re == static_cast<int>(std::lround(p.bandBlur * H));
        if (rows) {
            c.rowBand.assign(static_cast<std::size_t>(H), 0.0);
            c.rowDark.assign(static_cast<std::size_t>(H), 0.0);
        }
        for (int y = 0; y < H; ++y) {
            g.row(y, src.data());
            if (rows) {
                double d = 0.0;
                for (int x = 0; x < W; ++x) d += src[x];
                c.rowDark[static_cast<std::size_t>(y)] = -d / W;
            }
            blurRow(src.data(), cur.data(), W, rb);
            const float wy = w[static_cast<std::size_t>(y)];
            if (y > 0 && wy > 0.0f)
                for (int x = 0; x < W; ++x) band[static_cast<std::size_t>(x)] += wy * std::abs(cur[static_cast<std::size_t>(x)] - prev[static_cast<std::size_t>(x)]);
            if (wy > 0.0f)
                for (int x = 0; x < W; ++x) dark[static_cast<std::size_t>(x)] -= wy * src[x];
            cur.swap(prev);
        }
        // edge[x] = sum_y w |B(y, x) - B(y, x-1)|, B = g blurred vertically by re (along the columns).
        RollingRows vb(g, needEdge ? re : 0);
        for (int y = 0; y < H && needEdge; ++y) {
            const float* row = vb.row(y);
            const float wy = w[static_cast<std::size_t>(y)];
            double s = 0.0;
            if (wy > 0.0f)
                for (int x = 1; x < W; ++x) {
                    const float d = std::abs(row[x] - row[x - 1]);
                    edge[static_cast<std::size_t>(x)] += wy * d;
                    s += d;
                }
            if (rows) c.rowBand[static_cast<std::size_t>(y)] = s / W;
        }
        for (int x = 0; x < W; ++x) {
            c.band[static_cast<std::size_t>(x)] = band[static_cast<std::size_t>(x)] * inv;
            c.edge[static_cast<std::size_t>(x)] = edge[static_cast<std::size_t>(x)] * inv;
            c.dark[static_cast<std::size_t>(x)] = dark[static_cast<std::size_t>(x)] * inv;
        }
    }
    return c;
}

std::vector<double> boxSmooth(const std::vector<double>& v, int radius) {
    if (radius <= 0 || v.empty()) return v;
    const int n = static_cast<int>(v.size());
    std::vector<double> prefix(v.size() + 1, 0.0);
    for (int i = 0; i < n; ++i) prefix[static_cast<std::size_t>(i) + 1] = prefix[static_cast<std::size_t>(i)] + v[static_cast<std::size_t>(i)];
    std::vector<double> out(v.size());
    for (int i = 0; i < n; ++i) {
        const int a = std::max(0, i - radius), b = std::min(n, i + radius + 1);
        out[static_cast<std::size_t>(i)] = (prefix[static_cast<std::size_t>(b)] - prefix[static_cast<std::size_t>(a)]) / (b - a);
    }
    return out;
}

struct LevelFit {
    std::vector<int> labels;  // all chains concatenated
    std::vector<double> mu;
    double energy = 0.0;
    int changes = 0;
};

// `sortedZ`: z sorted, when the caller fits several k to the same profile (sorted here otherwise).
LevelFit fitLevels(const std::vector<double>& z, const std::vector<int>& chainLengths, int k, double lambda,
                   const std::vector<double>* sortedZ = nullptr, int rounds = 8) {
    LevelFit f;
    const std::size_t n = z.size();
    if (k == 1) {
        // One level: no label change can lower the energy, the level is the mean (what the rounds
        // below converge to after two Potts solves).
        f.labels.assign(n, 0);
        double sum = 0.0;
        for (double v : z) sum += v;
        f.mu = {sum / static_cast<double>(n)};
        for (double v : z) f.energy += (v - f.mu[0]) * (v - f.mu[0]);
        return f;
    }
    std::vector<double> own;
    if (!sortedZ) {
        own = z;
        std::sort(own.begin(), own.end());
        sortedZ = &own;
    }
    const std::vector<double>& sorted = *sortedZ;
    f.mu.resize(static_cast<std::size_t>(k));
    for (int c = 0; c < k; ++c) f.mu[static_cast<std::size_t>(c)] = sorted[std::min(n - 1, static_cast<std::size_t>((c + 0.5) / k * n))];
    std::vector<double> cost(n * static_cast<std::size_t>(k));
    for (int iter = 0; iter < rounds; ++iter) {
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < k; ++c) {
                const double d = z[i] - f.mu[static_cast<std::size_t>(c)];
                cost[i * static_cast<std::size_t>(k) + static_cast<std::size_t>(c)] = d * d;
            }
        std::vector<int> labels = pottsLabelChains(cost, k, chainLengths, lambda);
        std::vector<double> sum(static_cast<std::size_t>(k), 0.0);
        std::vector<int> cnt(static_cast<std::size_t>(k), 0);
        for (std::size_t i = 0; i < n; ++i) {
            sum[static_cast<std::size_t>(labels[i])] += z[i];
            ++cnt[static_cast<std::size_t>(labels[i])];
        }
        bool same = labels == f.labels;
        f.labels = std::move(labels);
        for (int c = 0; c < k; ++c)
            if (cnt[static_cast<std::size_t>(c)] > 0) f.mu[static_cast<std::size_t>(c)] = sum[static_cast<std::size_t>(c)] / cnt[static_cast<std::size_t>(c)];
        if (same) break;
    }
    f.energy = 0.0;
    f.changes = 0;
    std::size_t i = 0;
    for (int len : chainLengths) {
        for (int u = 0; u < len; ++u, ++i) {
            const double d = z[i] - f.mu[static_cast<std::size_t>(f.labels[i])];
            f.energy += d * d;
            if (u > 0 && f.labels[i] != f.labels[i - 1]) ++f.changes;
        }
    }
    f.energy += lambda * f.changes;
    return f;
}

// Segments shorter than minFraction of their chain (a transom, a sill, a railing's top bar) are
// merged into a neighbour, shortest first: into both when they share a label, else into the one
// whose level is nearer the segment's mean. A window band or wall band is never that short.
void mergeShortSegments(LevelFit& f, const std::vector<double>& z, const std::vector<int>& lengths, double minFraction) {
    std::size_t off = 0;
    for (int len : lengths) {
        const int minLen = static_cast<int>(std::ceil(minFraction * len));
        int* l = f.labels.data() + off;
        for (;;) {
            // Segments of this chain: [start, end).
            std::vector<std::pair<int, int>> seg;
            for (int u = 0; u < len; ++u)
                if (u == 0 || l[u] != l[u - 1]) seg.push_back({u, u + 1});
                else seg.back().second = u + 1;
            int shortest = -1;
            for (std::size_t i = 0; i < seg.size(); ++i) {
                const int sl = seg[i].second - seg[i].first;
                if (seg.size() > 1 && sl < minLen && (shortest < 0 || sl < seg[static_cast<std::size_t>(shortest)].second - seg[static_cast<std::size_t>(shortest)].first))
                    shortest = static_cast<int>(i);
            }
            if (shortest < 0) break;
            const auto [a, b] = seg[static_cast<std::size_t>(shortest)];
            const int left = shortest > 0 ? l[a - 1] : -1;
            const int right = b < len ? l[b] : -1;
            int to = left >= 0 ? left : right;
            if (left >= 0 && right >= 0 && left != right) {
                double m = 0.0;
                for (int u = a; u < b; ++u) m += z[off + static_cast<std::size_t>(u)];
                m /= (b - a);
                to = std::abs(m - f.mu[static_cast<std::size_t>(left)]) <= std::abs(m - f.mu[static_cast<std::size_t>(right)]) ? left : right;
            }
            std::fill(l + a, l + b, to);
        }
        off += static_cast<std::size_t>(len);
    }
}

// Index of the strongest edge within [b - r, b + r] (boundaries 1..n-1).
int snapToEdge(const std::vector<double>& edge, int b, int r) {
    const int n = static_cast<int>(edge.size());
    int best = b;
    double bestV = -1.0;
    for (int i = std::max(1, b - r); i <= std::min(n - 1, b + r); ++i) {
        // Prefer the nearer one on ties.
        const double v = edge[static_cast<std::size_t>(i)];
        if (v > bestV || (v == bestV && std::abs(i - b) < std::abs(best - b))) {
            bestV = v;
            best = i;
        }
    }
    return best;
}

// Snapping with the line's side known: among the local maxima within [b - r, b + r] that reach
// `frac` of the strongest one there, the one on the wall side (the first for a line where the
// window band starts, the last where it ends), so a line lands on a window's OUTER frame edge, not
// on the stronger frame/glass edge inside it.
int snapOuter(const std::vector<double>& edge, int b, int r, int type, double frac) {
    const int n = static_cast<int>(edge.size());
    const int lo = std::max(1, b - r), hi = std::min(n - 1, b + r);
    double top = 0.0;
    for (int i = lo; i <= hi; ++i) top = std::max(top, edge[static_cast<std::size_t>(i)]);
    if (top <= 0.0) return b;
    auto isPeak = [&](int i) {
        const double v = edge[static_cast<std::size_t>(i)];
        return v >= frac * top && (i == lo || v >= edge[static_cast<std::size_t>(i) - 1]) && (i == hi || v >= edge[static_cast<std::size_t>(i) + 1]);
    };
    if (type > 0) {
        for (int i = lo; i <= hi; ++i)
            if (isPeak(i)) return i;
    } else {
        for (int i = hi; i >= lo; --i)
            if (isPeak(i)) return i;
    }
    return snapToEdge(edge, b, r);
}

// The local maximum of the edge profile within [b - r, b + r] that reaches `frac` of the strongest
// one there and lies nearest to b: the profile's level change marks which of several strong edges
// (outer frame, frame/glass) bounds the band.
int snapNearestStrong(const std::vector<double>& edge, int b, int r, double frac) {
    const int n = static_cast<int>(edge.size());
    const int lo = std::max(1, b - r), hi = std::min(n - 1, b + r);
    double top = 0.0;
    for (int i = lo; i <= hi; ++i) top = std::max(top, edge[static_cast<std::size_t>(i)]);
    int best = -1;
    for (int i = lo; i <= hi; ++i) {
        const double v = edge[static_cast<std::size_t>(i)];
        const bool peak = v >= frac * top && (i == lo || v >= edge[static_cast<std::size_t>(i) - 1]) && (i == hi || v >= edge[static_cast<std::size_t>(i) + 1]);
        if (peak && (best < 0 || std::abs(i - b) < std::abs(best - b))) best = i;
    }
    return best < 0 ? snapToEdge(edge, b, r) : best;
}

// Normalised autocorrelation of a zero-mean profile at lag l (unbiased).
double autocorrelation(const double* z, int n, int l) {
    double num = 0.0, den = 0.0;
    for (int i = 0; i < n; ++i) den += z[i] * z[i];
    for (int i = 0; i + l < n; ++i) num += z[i] * z[i + l];
    if (den <= 0.0 || l >= n) return 0.0;
    return (num / (n - l)) / (den / n);
}

struct Pitch {
    int lag = 0;
    double strength = 0.0;
};

// The pitch of the band profile over all chains: the smallest strong local maximum of the mean
// autocorrelation (within 85 % of the largest), so a double period never wins over the period.
Pitch estimatePitch(const std::vector<double>& z, const std::vector<int>& lengths) {
    int shortest = *std::min_element(lengths.begin(), lengths.end());
    const int minLag = std::max(4, shortest / 40);
    const int maxLag = shortest / 2;
    Pitch best;
    if (maxLag <= minLag + 1) return best;
    std::vector<double> r(static_cast<std::size_t>(maxLag + 2), 0.0);
    std::size_t off = 0;
    std::vector<double> zc;
    for (int len : lengths) {
        zc.assign(z.begin() + static_cast<long>(off), z.begin() + static_cast<long>(off) + len);
        const double m = std::accumulate(zc.begin(), zc.end(), 0.0) / len;
        for (double& v : zc) v -= m;
        for (int l = minLag - 1; l <= maxLag + 1; ++l) r[static_cast<std::size_t>(l)] += autocorrelation(zc.data(), len, l) / lengths.size();
        off += static_cast<std::size_t>(len);
    }
    double top = 0.0;
    for (int l = minLag; l <= maxLag; ++l)
        if (r[static_cast<std::size_t>(l)] >= r[static_cast<std::size_t>(l) - 1] && r[static_cast<std::size_t>(l)] >= r[static_cast<std::size_t>(l) + 1])
            top = std::max(top, r[static_cast<std::size_t>(l)]);
    for (int l = minLag; l <= maxLag; ++l) {
        const double v = r[static_cast<std::size_t>(l)];
        if (v >= r[static_cast<std::size_t>(l) - 1] && v >= r[static_cast<std::size_t>(l) + 1] && v >= 0.85 * top && v > 0.0) {
            best = {l, v};
            break;
        }
    }
    return best;
}

struct Line {
    int pos;
    int type;  // +1: the band value rises (wall -> window), -1: it falls
};

// The median edge strength at the lines (not empty): the scale every "supported by an edge" test uses.
double medianEdgeAt(const std::vector<Line>& lines, const std::vector<double>& edge) {
    std::vector<double> e;
    for (const Line& l : lines) e.push_back(edge[static_cast<std::size_t>(l.pos)]);
    std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
    return e[e.size() / 2];
}

double circularDistance(double a, double b, double period) {
    double d = std::fmod(std::abs(a - b), period);
    return std::min(d, period - d);
}

// The lattice prior on one chain: per line type, the phase that most lines agree with; lines off
// it are dropped, lattice positions between the outermost lines (± one pitch) with edge support
// but no line are added.
std::vector<Line> latticeLines(std::vector<Line> lines, const std::vector<double>& edge, int n, int pitch, const GridSplitParams& p,
                               int snapR, int border) {
    if (pitch <= 0 || lines.size() < 3) return lines;
    const double tol = std::max(1.0, p.latticeTolerance * pitch);
    std::vector<Line> kept;
    std::vector<double> phase(2, -1.0);
    for (int t = 0; t < 2; ++t) {
        const int type = t == 0 ? 1 : -1;
        int bestCount = 0;
        double bestPhase = -1.0;
        for (const Line& c : lines) {
            if (c.type != type) continue;
            int count = 0;
            double sx = 0.0, sy = 0.0;
            for (const Line& o : lines)
                if (o.type == type && circularDistance(o.pos, c.pos, pitch) <= tol) {
                    ++count;
                    const double a = 2.0 * M_PI * o.pos / pitch;
                    sx += std::cos(a);
                    sy += std::sin(a);
                }
            if (count > bestCount) {
                bestCount = count;
                double ph = std::atan2(sy, sx) / (2.0 * M_PI) * pitch;
                if (ph < 0) ph += pitch;
                bestPhase = ph;
            }
        }
        if (bestCount >= 2) phase[static_cast<std::size_t>(t)] = bestPhase;
    }
    for (const Line& l : lines) {
        const double ph = phase[l.type > 0 ? 0 : 1];
        if (!p.latticeDrop || ph < 0 || circularDistance(l.pos, ph, pitch) <= tol) kept.push_back(l);
    }
    if (!p.latticeAdd || kept.empty()) return kept.empty() ? lines : kept;
    const double need = p.addThreshold * medianEdgeAt(kept, edge);
    const int lo = kept.front().pos - pitch, hi = kept.back().pos + pitch;
    std::vector<Line> added = kept;
    for (int t = 0; t < 2; ++t) {
        const double ph = phase[static_cast<std::size_t>(t)];
        if (ph < 0) continue;
        for (double q = ph; q < n; q += pitch) {
            if (q < lo || q > hi || q <= border || q >= n - border) continue;
            bool near = false;
            for (const Line& l : added)
                if (std::abs(l.pos - q) <= tol) near = true;
            if (near) continue;
            const int s = snapToEdge(edge, static_cast<int>(std::lround(q)), std::min(snapR, static_cast<int>(tol)));
            if (s <= border || s >= n - border || edge[static_cast<std::size_t>(s)] < need) continue;
            added.push_back({s, t == 0 ? 1 : -1});
        }
    }
    std::sort(added.begin(), added.end(), [](const Line& a, const Line& b) { return a.pos < b.pos; });
    return added;
}

// Rows: the first line must open a window band and the last one close it. A first line where the
// band value falls means the image top itself sits on a "window" level (sky texture, a roof, a
// cornice's ornament) and the line is no window's bottom; the same for a last line where it rises
// (a shop band). On CMP 1-60 such end lines were 26 false against 10 right.
void dropEndsOfWrongKind(std::vector<Line>& lines) {
    if (lines.size() < 3) return;
    if (lines.back().type > 0) lines.pop_back();
    if (lines.front().type < 0) lines.erase(lines.begin());
}

// Rows: between two consecutive lines of the same kind (two window tops in a row) one of the other
// kind is missing, usually because its edge was weaker than a sill's or a railing's nearby. Adds the
// strongest edge at least minGap from both when it reaches `need` × the median edge at the lines.
void fillBetweenSameKind(std::vector<Line>& lines, const std::vector<double>& edge, int minGap, double need) {
    if (lines.size() < 3) return;
    const double threshold = need * medianEdgeAt(lines, edge);
    std::vector<Line> out;
    for (std::size_t li = 0; li < lines.size(); ++li) {
        out.push_back(lines[li]);
        if (li + 1 >= lines.size() || lines[li].type != lines[li + 1].type) continue;
        int best = -1;
        for (int u = lines[li].pos + minGap; u <= lines[li + 1].pos - minGap; ++u)
            if (best < 0 || edge[static_cast<std::size_t>(u)] > edge[static_cast<std::size_t>(best)]) best = u;
        if (best >= 0 && edge[static_cast<std::size_t>(best)] >= threshold) out.push_back({best, -lines[li].type});
    }
    lines = std::move(out);
}

// Mirror symmetry of one chain's profile: the axis (in units, may be x.5) whose reflection
// correlates best with the profile over the overlap (at least half the chain), and that correlation.
std::pair<double, double> mirrorAxis(const double* z, int n) {
    double bestAxis = -1.0, best = -1.0;
    for (int twice = n / 2; twice <= n + n / 2; ++twice) {  // axis = twice / 2 in [n/4, 3n/4]
        const double c = twice / 2.0;
        const int reach = static_cast<int>(std::floor(std::min(c, n - 1 - c)));
        if (reach < n / 4) continue;
        double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
        int m = 0;
        for (int d = 0; d <= reach; ++d) {
            const int i = static_cast<int>(std::floor(c - d)), j = static_cast<int>(std::ceil(c + d));
            if (i < 0 || j >= n) break;
            const double a = z[i], b = z[j];
            sa += a; sb += b; saa += a * a; sbb += b * b; sab += a * b;
            ++m;
        }
        if (m < 8) continue;
        const double cov = sab / m - sa / m * sb / m, va = saa / m - sa / m * sa / m, vb = sbb / m - sb / m * sb / m;
        if (va <= 1e-12 || vb <= 1e-12) continue;
        const double r = cov / std::sqrt(va * vb);
        if (r > best) {
            best = r;
            bestAxis = c;
        }
    }
    return {bestAxis, best};
}

// Adds the mirror image of every line about the axis where no line is near and an edge supports it.
std::vector<Line> mirrorLines(std::vector<Line> lines, const std::vector<double>& edge, int n, double axis, int tol, int border,
                              double addThreshold) {
    if (lines.size() < 2) return lines;
    const double need = addThreshold * medianEdgeAt(lines, edge);
    std::vector<Line> out = lines;
    for (const Line& l : lines) {
        const int q = static_cast<int>(std::lround(2.0 * axis - l.pos));
        if (q <= border || q >= n - border) continue;
        bool near = false;
        for (const Line& o : out)
            if (std::abs(o.pos - q) <= tol) near = true;
        if (near) continue;
        const int s = snapToEdge(edge, q, tol);
        if (s <= border || s >= n - border || edge[static_cast<std::size_t>(s)] < need) continue;
        out.push_back({s, -l.type});
    }
    std::sort(out.begin(), out.end(), [](const Line& a, const Line& b) { return a.pos < b.pos; });
    return out;
}

// The parameters for one axis: the vertical-only weights replace the shared ones for columns.
GridSplitParams forAxis(const GridSplitParams& p, bool horizontal) {
    GridSplitParams q = p;
    if (!horizontal) {
        q.darkWeight = p.darkWeightV;
        q.detrend = p.detrendV;
        q.maxK = p.maxKV;
        q.lattice = p.latticeV;
        q.crossMask = p.crossMaskV;
        q.clip = p.clipV;
        q.contrastWeight = 0.0;  // the column profiles have no contrast term
        q.finerLines = p.finerLinesV;
        q.endKinds = p.endKindsV;
        q.pairFill = p.pairFillV;
    }
    return q;
}

struct Profiles {
    std::vector<Chain> chains;
    std::vector<int> lengths;
    std::vector<double> z;  // standardised band profile, all chains concatenated
    double lambda = 0.0;    // the Potts weight for these chains
};

// The standardised band profile of the chains (smoothed, detrended, with the darkness and contrast
// terms, clipped) and the Potts weight for them.
Profiles combineProfiles(std::vector<Chain> chains, const GridSplitParams& p) {
    Profiles pr;
    std::vector<double> dark, contrast;
    for (Chain& c : chains) {
        const int radius = std::max(0, static_cast<int>(std::lround(p.smoothFraction * c.n)));
        const std::vector<double> b = boxSmooth(c.band, radius);
        pr.z.insert(pr.z.end(), b.begin(), b.end());
        const std::vector<double> d = boxSmooth(c.dark, radius);
        dark.insert(dark.end(), d.begin(), d.end());
        const std::vector<double> ct = boxSmooth(c.contrast, radius);
        contrast.insert(contrast.end(), ct.begin(), ct.end());
        pr.lengths.push_back(c.n);
        pr.chains.push_back(std::move(c));
    }
    const std::size_t n = pr.z.size();
    auto standardise = [n](std::vector<double>& v) {
        const double m = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
        double q = 0.0;
        for (double x : v) q += (x - m) * (x - m);
        const double sd = q > 1e-12 * static_cast<double>(n) ? std::sqrt(q / static_cast<double>(n)) : 1.0;
        for (double& x : v) x = (x - m) / sd;
    };
    if (p.detrend > 0.0) {
        // Remove the slow trend (illumination, storeys of different material): local contrast only.
        std::size_t off = 0;
        for (int len : pr.lengths) {
            const int r = std::max(1, static_cast<int>(std::lround(p.detrend * len)));
            for (std::vector<double>* v : {&pr.z, &dark, &contrast}) {
                std::vector<double> part(v->begin() + static_cast<long>(off), v->begin() + static_cast<long>(off) + len);
                const std::vector<double> trend = boxSmooth(part, r);
                for (int u = 0; u < len; ++u) (*v)[off + static_cast<std::size_t>(u)] -= trend[static_cast<std::size_t>(u)];
            }
            off += static_cast<std::size_t>(len);
        }
    }
    if (p.darkWeight > 0.0) {
        standardise(pr.z);
        standardise(dark);
        for (std::size_t i = 0; i < n; ++i) pr.z[i] += p.darkWeight * dark[i];
    }
    if (p.contrastWeight > 0.0) {
        // 2-D consistency: in a window row the window columns differ from the piers beside them,
        // in a wall band, a shop band or the sky they do not (zero without a usable mask).
        double q = 0.0;
        for (double x : contrast) q += x * x;
        if (q > 1e-9) {
            standardise(pr.z);
            standardise(contrast);
            for (std::size_t i = 0; i < n; ++i) pr.z[i] += p.contrastWeight * contrast[i];
        }
    }
    if (p.clip > 0.0) {
        // Robust scale (median, MAD) and clip: a shop band, a cornice or the sky are a few rows of
        // extreme band values that would otherwise take a level of their own and leave the window
        // rows to share one. Standardised again below: the Potts weights are in profile variances.
        standardise(pr.z);
        std::vector<double> s = pr.z;
        std::nth_element(s.begin(), s.begin() + static_cast<long>(n / 2), s.end());
        const double med = s[n / 2];
        for (double& x : s) x = std::abs(x - med);
        std::nth_element(s.begin(), s.begin() + static_cast<long>(n / 2), s.end());
        const double mad = s[n / 2] > 1e-12 ? 1.4826 * s[n / 2] : 1.0;
        for (double& x : pr.z) x = std::clamp((x - med) / mad, -p.clip, p.clip);
    }
    const double mean = std::accumulate(pr.z.begin(), pr.z.end(), 0.0) / static_cast<double>(n);
    double var = 0.0;
    for (double v : pr.z) var += (v - mean) * (v - mean);
    var /= static_cast<double>(n);
    const double sd = var > 1e-12 ? std::sqrt(var) : 1.0;
    for (double& v : pr.z) v = (v - mean) / sd;
    pr.lambda = p.lambda * (static_cast<double>(n) / static_cast<double>(pr.lengths.size())) / 100.0;
    return pr;
}

Profiles bandProfiles(const ImageRgb8& image, std::span<const PixelRect> regions, bool horizontal, const GridSplitParams& p,
                      const std::vector<std::vector<char>>& masks, bool needEdge = true) {
    std::vector<Chain> chains;
    for (std::size_t i = 0; i < regions.size(); ++i)
        chains.push_back(regionProfiles(image, regions[i], horizontal, p, masks.empty() ? nullptr : &masks[i], needEdge));
    return combineProfiles(std::move(chains), p);
}

// The window bands of the OTHER direction (two-level fit of its band profile) as a mask over the
// units of each region: for horizontal lines, the window columns, so the row profiles are read
// where the windows are and the piers between them do not dilute them. Empty masks (all ones) when
// the bands cover too little or too much of a region to be windows.
std::vector<std::vector<char>> masksFromProfiles(const Profiles& pr, const GridSplitParams& p) {
    const LevelFit f = fitLevels(pr.z, pr.lengths, 2, pr.lambda);
    const int high = f.mu[1] > f.mu[0] ? 1 : 0;
    std::vector<std::vector<char>> masks;
    std::size_t off = 0;
    for (int len : pr.lengths) {
        std::vector<char> m(static_cast<std::size_t>(len), 0);
        int on = 0;
        for (int u = 0; u < len; ++u) on += m[static_cast<std::size_t>(u)] = f.labels[off + static_cast<std::size_t>(u)] == high;
        if (on < p.minMask * len || on > (1.0 - p.minMask) * len) std::fill(m.begin(), m.end(), 1);
        if (const int grow = static_cast<int>(std::lround(p.maskDilation * len)); grow > 0) {
            // Widen each band so the window sides themselves (the frame edges at the band's border)
            // are read too: without it a framed window's band profile is empty inside the mask.
            std::vector<char> wide(m.size(), 0);
            for (int u = 0; u < len; ++u)
                if (m[static_cast<std::size_t>(u)])
                    std::fill(wide.begin() + std::max(0, u - grow), wide.begin() + std::min(len, u + grow + 1), 1);
            m = std::move(wide);
        }
        masks.push_back(std::move(m));
        off += static_cast<std::size_t>(len);
    }
    return masks;
}

std::vector<std::vector<char>> windowMasks(const ImageRgb8& image, std::span<const PixelRect> regions, bool horizontal,
                                           const GridSplitParams& p) {
    return masksFromProfiles(bandProfiles(image, regions, horizontal, forAxis(p, horizontal), {}, false), p);
}

std::vector<GridCandidate> gridSplitWith(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
                                         const GridSplitParams& params, int levelRounds);

// Columns: the window rows of each region (from the rows' profiles of the column pass when it has
// them) as strips, split again together as one meta-image without the lattice and mirror priors,
// so every floor places its own column lines. Per region, the lines of all its strips in chain
// coordinates (regions with fewer than two strips get none).
std::vector<std::vector<int>> floorColumnLines(const ImageRgb8& image, std::span<const PixelRect> regions, const std::vector<Chain>& chains,
                                               const GridSplitParams& params) {
    std::vector<std::vector<char>> rowMasks;
    if (std::all_of(chains.begin(), chains.end(), [](const Chain& c) { return !c.rowBand.empty(); })) {
        std::vector<Chain> rows;
        for (std::size_t i = 0; i < chains.size(); ++i) {
            Chain r;
            r.start = regions[i].y;
            r.n = regions[i].h;
            r.L = regions[i].w;
            r.band = chains[i].rowBand;
            r.dark = chains[i].rowDark;
            r.contrast.assign(static_cast<std::size_t>(r.n), 0.0);
            rows.push_back(std::move(r));
        }
        rowMasks = masksFromProfiles(combineProfiles(std::move(rows), forAxis(params, true)), params);
    } else {
        rowMasks = windowMasks(image, regions, true, params);
    }
    // A window row lower than 3 % of the region is a sill or a cornice, not a floor.
    constexpr double kMinFloor = 0.03;
    std::vector<PixelRect> strips;
    std::vector<std::size_t> owner;
    for (std::size_t i = 0; i < regions.size(); ++i) {
        const PixelRect& r = regions[i];
        const std::vector<char>& m = rowMasks[i];
        const int minH = std::max(3, static_cast<int>(std::lround(kMinFloor * r.h)));
        std::vector<PixelRect> own;
        for (int y = 0; y < r.h;) {
            if (!m[static_cast<std::size_t>(y)]) {
                ++y;
                continue;
            }
            int e = y;
            while (e < r.h && m[static_cast<std::size_t>(e)]) ++e;
            if (e - y >= minH && e - y < r.h) own.push_back({r.x, r.y + y, r.w, e - y});
            y = e;
        }
        if (own.size() < 2) continue;
        strips.insert(strips.end(), own.begin(), own.end());
        owner.insert(owner.end(), own.size(), i);
    }
    std::vector<std::vector<int>> out(regions.size());
    if (strips.empty()) return out;
    GridSplitParams sp = params;
    sp.mirror = false;
    sp.latticeV = false;
    sp.floorRefineV = 0.0;
    sp.alternatives = 1;
    // Three rounds of the level fit instead of eight: the same F1 on CMP 1-60 (0.771) at half the
    // cost of the floors' fit, whose chains together are several times the region's width.
    const std::vector<GridCandidate> per = gridSplitWith(image, strips, SplitDirection::Vertical, sp, 3);
    for (std::size_t s = 0; s < strips.size(); ++s)
        for (int x : per.front().splits[s]) out[owner[s]].push_back(x - regions[owner[s]].x);
    return out;
}

std::vector<GridCandidate> gridSplitWith(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
                                         const GridSplitParams& params, int levelRounds) {
    const bool horizontal = dir == SplitDirection::Horizontal;
    const GridSplitParams p = forAxis(params, horizontal);
    std::vector<std::vector<char>> masks;
    if (p.crossMask) masks = windowMasks(image, regions, !horizontal, params);
    Profiles pr = bandProfiles(image, regions, horizontal, p, masks);
    std::vector<Chain>& chains = pr.chains;
    const std::vector<int>& lengths = pr.lengths;
    const std::vector<double>& z = pr.z;
    const std::size_t n = z.size();
    const double lambda = pr.lambda;

    std::vector<GridCandidate> out;
    std::vector<double> sortedZ = z;
    std::sort(sortedZ.begin(), sortedZ.end());
    const int kLo = p.k > 0 ? p.k : 1;
    const int kHi = p.k > 0 ? p.k : std::max(1, p.maxK);
    const Pitch pitch = p.lattice ? estimatePitch(z, lengths) : Pitch{};
    std::vector<std::pair<double, double>> symmetry(chains.size(), {-1.0, 0.0});
    if (p.mirror && !horizontal) {
        std::size_t off = 0;
        for (std::size_t ci = 0; ci < chains.size(); ++ci) {
            symmetry[ci] = mirrorAxis(z.data() + off, chains[ci].n);
            off += static_cast<std::size_t>(chains[ci].n);
        }
    }
    const bool usable = pitch.lag > 0 && pitch.strength >= p.minPeriodicity;
    // Every candidate's lines per chain, with the level fit they came from (labels are read last).
    struct Built {
        GridCandidate cand;
        bool lattice = false;
        std::shared_ptr<const LevelFit> fit;
        std::vector<int> rank;
        std::vector<std::vector<Line>> lines;  // per chain, chain coordinates
    };
    std::vector<Built> built;
    for (int k = kLo; k <= kHi; ++k) {
        if (static_cast<std::size_t>(k) > n) break;
        auto fit = std::make_shared<LevelFit>(fitLevels(z, lengths, k, lambda, &sortedZ, levelRounds));
        if (p.minSegment > 0.0) mergeShortSegments(*fit, z, lengths, p.minSegment);
        const LevelFit& f = *fit;
        for (int variant = usable ? 0 : 1; variant < 2; ++variant) {
        const bool lattice = variant == 0;
        // Labels by level: 0 = the lowest band value (wall), k-1 = the highest.
        std::vector<int> order(static_cast<std::size_t>(k));
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](int a, int b) { return f.mu[static_cast<std::size_t>(a)] < f.mu[static_cast<std::size_t>(b)]; });
        std::vector<int> rank(static_cast<std::size_t>(k));
        for (int i = 0; i < k; ++i) rank[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;
        GridCandidate cand;
        Built built1;
        cand.k = k;
        // The lattice variant ranks first for the same k (the prior), by a margin below one level.
        cand.score = f.energy + p.kPenalty * (k - 1) * std::log(static_cast<double>(n)) + (lattice ? 0.0 : 0.5 * std::log(static_cast<double>(n)));
        cand.description = "k=" + std::to_string(k) + (lattice ? ", lattice pitch " + std::to_string(pitch.lag) + " px" : "");
        std::size_t i0 = 0;
        for (std::size_t chainIndex = 0; chainIndex < chains.size(); ++chainIndex) {
            const Chain& c = chains[chainIndex];
            const int snapR = std::max(1, static_cast<int>(std::lround(p.snapFraction * c.n)));
            const int border = static_cast<int>(std::floor(p.borderFraction * c.n));
            std::vector<Line> lines;
            for (int u = 1; u < c.n; ++u) {
                const int a = f.labels[i0 + static_cast<std::size_t>(u) - 1], b = f.labels[i0 + static_cast<std::size_t>(u)];
                if (a == b) continue;
                const int type = f.mu[static_cast<std::size_t>(b)] > f.mu[static_cast<std::size_t>(a)] ? 1 : -1;
                const int s = p.outerFraction > 0.0   ? snapOuter(c.edge, u, snapR, type, p.outerFraction)
                              : p.nearFraction > 0.0  ? snapNearestStrong(c.edge, u, snapR, p.nearFraction)
                                                      : snapToEdge(c.edge, u, snapR);
                if (s <= border || s >= c.n - border) continue;
                if (!lines.empty() && s <= lines.back().pos) continue;
                lines.push_back({s, type});
            }
            if (p.minSegment > 0.0) {
                // The same after snapping: two lines closer than minSegment bound a sliver. One
                // that opens and closes a band goes with both lines, else the weaker line goes.
                const int minLen = static_cast<int>(std::ceil(p.minSegment * c.n));
                for (std::size_t li = 0; li + 1 < lines.size();) {
                    if (lines[li + 1].pos - lines[li].pos >= minLen) {
                        ++li;
                        continue;
                    }
                    if (lines[li].type != lines[li + 1].type) {
                        lines.erase(lines.begin() + static_cast<long>(li), lines.begin() + static_cast<long>(li) + 2);
                    } else {
                        const bool firstWeaker = c.edge[static_cast<std::size_t>(lines[li].pos)] < c.edge[static_cast<std::size_t>(lines[li + 1].pos)];
                        lines.erase(lines.begin() + static_cast<long>(li + (firstWeaker ? 0 : 1)));
                    }
                }
            }
            if (p.minEdge > 0.0 && lines.size() >= 2) {
                // Lines without an edge of their own (a profile level change at a shadow or a
                // slow trend) go: they must reach minEdge × the median edge of the lines.
                const double need = p.minEdge * medianEdgeAt(lines, c.edge);
                std::erase_if(lines, [&](const Line& l) { return c.edge[static_cast<std::size_t>(l.pos)] < need; });
            }
            if (lattice) lines = latticeLines(std::move(lines), c.edge, c.n, pitch.lag, p, snapR, border);
            if (p.mirror && !horizontal) {
                const auto [axis, r] = symmetry[chainIndex];
                if (axis >= 0 && r >= p.minSymmetry) lines = mirrorLines(std::move(lines), c.edge, c.n, axis, snapR, border, p.mirrorThreshold);
            }
            built1.lines.push_back(std::move(lines));
            i0 += static_cast<std::size_t>(c.n);
        }
        built1.cand = std::move(cand);
        built1.lattice = lattice;
        built1.fit = fit;
        built1.rank = rank;
        built.push_back(std::move(built1));
        }
    }
    if (p.finerLines > 0.0 && p.k == 0) {
        // A candidate also takes the lines of the next finer fit (k + 1, same prior) that lie at least
        // minSegment from its own lines and have an edge of finerLines × the median edge of its own:
        // window columns of two kinds (narrow and wide, paired and single) share a level at k and
        // get one only at k + 1, where the wall splits too.
        const std::vector<Built> coarse = built;
        for (Built& b : built) {
            const auto finer = std::find_if(coarse.begin(), coarse.end(), [&](const Built& o) { return o.cand.k == b.cand.k + 1 && o.lattice == b.lattice; });
            if (finer == coarse.end()) continue;
            for (std::size_t ci = 0; ci < chains.size(); ++ci) {
                std::vector<Line>& own = b.lines[ci];
                if (own.empty()) continue;
                const Chain& c = chains[ci];
                const double need = p.finerLines * medianEdgeAt(own, c.edge);
                const int minGap = static_cast<int>(std::ceil(p.minSegment * c.n));
                std::vector<Line> add;
                for (const Line& l : finer->lines[ci])
                    if (c.edge[static_cast<std::size_t>(l.pos)] >= need &&
                        std::all_of(own.begin(), own.end(), [&](const Line& o) { return std::abs(o.pos - l.pos) >= minGap; }))
                        add.push_back(l);
                own.insert(own.end(), add.begin(), add.end());
                std::sort(own.begin(), own.end(), [](const Line& a, const Line& l2) { return a.pos < l2.pos; });
            }
        }
    }
    if (!horizontal && params.floorRefineV > 0.0) {
        // Per-line localisation by the floors: each column line moves to the median of the lines
        // the floors placed within floorRefineV of it. One floor's casing or shutter, a balcony's
        // end or the shop band pull the line of the whole façade only when most floors agree.
        const std::vector<std::vector<int>> floors = floorColumnLines(image, regions, chains, params);
        for (std::size_t ci = 0; ci < chains.size(); ++ci) {
            if (floors[ci].empty()) continue;
            const int R = std::max(1, static_cast<int>(std::lround(params.floorRefineV * chains[ci].n)));
            for (Built& b : built) {
                std::vector<Line>& lines = b.lines[ci];
                for (Line& l : lines) {
                    std::vector<int> near;
                    for (int u : floors[ci])
                        if (std::abs(u - l.pos) <= R) near.push_back(u);
                    if (near.empty()) continue;
                    std::nth_element(near.begin(), near.begin() + static_cast<long>(near.size() / 2), near.end());
                    l.pos = near[near.size() / 2];
                }
                std::sort(lines.begin(), lines.end(), [](const Line& a, const Line& l2) { return a.pos < l2.pos; });
                lines.erase(std::unique(lines.begin(), lines.end(), [](const Line& a, const Line& l2) { return a.pos == l2.pos; }), lines.end());
            }
        }
    }
    if (p.endKinds || p.pairFill > 0.0)
        for (Built& b : built)
            for (std::size_t ci = 0; ci < chains.size(); ++ci) {
                const Chain& c = chains[ci];
                if (p.endKinds) dropEndsOfWrongKind(b.lines[ci]);
                if (p.pairFill > 0.0) fillBetweenSameKind(b.lines[ci], c.edge, static_cast<int>(std::ceil(p.minSegment * c.n)), p.pairFill);
            }
    for (Built& b : built) {
        const LevelFit& f = *b.fit;
        const int k = b.cand.k;
        std::size_t i0 = 0;
        for (std::size_t ci = 0; ci < chains.size(); ++ci) {
            const Chain& c = chains[ci];
            const std::vector<Line>& lines = b.lines[ci];
            // Segment labels: the level nearest to the segment's mean band value.
            std::vector<int> img, labs;
            int from = 0;
            for (std::size_t li = 0; li <= lines.size(); ++li) {
                const int to = li < lines.size() ? lines[li].pos : c.n;
                double m = 0.0;
                for (int u = from; u < to; ++u) m += z[i0 + static_cast<std::size_t>(u)];
                m /= std::max(1, to - from);
                int lab = 0;
                for (int l = 1; l < k; ++l)
                    if (std::abs(m - f.mu[static_cast<std::size_t>(l)]) < std::abs(m - f.mu[static_cast<std::size_t>(lab)])) lab = l;
                labs.push_back(b.rank[static_cast<std::size_t>(lab)]);
                if (li < lines.size()) img.push_back(c.start + lines[li].pos);
                from = to;
            }
            b.cand.splits.push_back(std::move(img));
            b.cand.segmentLabels.push_back(std::move(labs));
            i0 += static_cast<std::size_t>(c.n);
        }
        out.push_back(std::move(b.cand));
    }
    std::stable_sort(out.begin(), out.end(), [](const GridCandidate& a, const GridCandidate& b) { return a.score < b.score; });
    // An alternative that places exactly the lines of a better one is no alternative: drop it.
    std::vector<GridCandidate> distinct;
    for (GridCandidate& c : out)
        if (std::none_of(distinct.begin(), distinct.end(), [&](const GridCandidate& d) { return d.splits == c.splits; })) distinct.push_back(std::move(c));
    out = std::move(distinct);
    if (static_cast<int>(out.size()) > std::max(1, p.alternatives)) out.resize(static_cast<std::size_t>(std::max(1, p.alternatives)));
    return out;
}

}  // namespace

std::vector<GridCandidate> gridSplit(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
                                     const GridSplitParams& params) {
    return gridSplitWith(image, regions, dir, params, 8);
}

}  // namespace fenestra
