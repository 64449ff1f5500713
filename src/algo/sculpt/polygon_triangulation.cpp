#include "algo/sculpt/polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fenestra::sculpt {
namespace {

struct Node {
    glm::dvec2 p;
    std::uint32_t index;
    int prev = -1, next = -1;
    bool removed = false;
};

double cross(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double ringArea(const std::vector<glm::dvec2>& r) {
    double a = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const auto& p = r[i];
        const auto& q = r[(i + 1) % r.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

class EarClipper {
public:
    std::vector<Node> nodes;

    int addRing(const std::vector<glm::dvec2>& ring, std::uint32_t firstIndex, bool wantCcw) {
        const bool ccw = ringArea(ring) > 0.0;
        const int n = static_cast<int>(ring.size());
        const int base = static_cast<int>(nodes.size());
        for (int k = 0; k < n; ++k) {
            const int i = (ccw == wantCcw) ? k : n - 1 - k;
            nodes.push_back({ring[static_cast<std::size_t>(i)], firstIndex + static_cast<std::uint32_t>(i)});
        }
        for (int k = 0; k < n; ++k) {
            nodes[static_cast<std::size_t>(base + k)].next = base + (k + 1) % n;
            nodes[static_cast<std::size_t>(base + k)].prev = base + (k + n - 1) % n;
        }
        return base;
    }

    Node& at(int i) { return nodes[static_cast<std::size_t>(i)]; }

    bool locallyInside(int a, const glm::dvec2& b) {
        const glm::dvec2& pa = at(a).p;
        const glm::dvec2& pp = at(at(a).prev).p;
        const glm::dvec2& pn = at(at(a).next).p;
        if (cross(pp, pa, pn) >= 0.0) return cross(pa, pn, b) >= 0.0 && cross(pa, b, pp) >= 0.0;
        return !(cross(pa, pp, b) > 0.0 && cross(pa, b, pn) > 0.0);
    }

    // Joins the hole ring starting at `hole` to the outline containing `outer` (Eberly's rule).
    bool bridge(int hole, int outer) {
        // Rightmost vertex M of the hole.
        int m = hole;
        for (int i = at(hole).next; i != hole; i = at(i).next)
            if (at(i).p.x > at(m).p.x) m = i;
        const glm::dvec2 M = at(m).p;
        // Nearest edge hit by the ray M + t·(1, 0).
        double bestX = std::numeric_limits<double>::infinity();
        int bestP = -1;
        int i = outer;
        do {
            const int j = at(i).next;
            const glm::dvec2& a = at(i).p;
            const glm::dvec2& b = at(j).p;
            if ((a.y <= M.y && b.y >= M.y) || (b.y <= M.y && a.y >= M.y)) {
                double x;
                if (a.y == b.y) x = std::min(a.x, b.x);
                else x = a.x + (M.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if (x >= M.x && x < bestX) {
                    bestX = x;
                    bestP = a.x > b.x ? i : j;
                    if (x == a.x && a.y == M.y) bestP = i;
                    else if (x == b.x && b.y == M.y) bestP = j;
                }
            }
            i = j;
        } while (i != outer);
        if (bestP < 0) return false;
        const glm::dvec2 I(bestX, M.y);
        // A reflex vertex inside triangle (M, I, P) would block the view: take the one at the
        // smallest angle to the ray instead.
        int p = bestP;
        if (at(p).p != I) {
            const glm::dvec2 P = at(p).p;
            double bestAngle = std::numeric_limits<double>::infinity();
            const bool up = P.y > M.y;
            i = outer;
            do {
                const glm::dvec2& q = at(i).p;
                if (i != bestP && q.x >= M.x && q != P) {
                    const glm::dvec2 A = up ? M : M, B = up ? P : I, C = up ? I : P;
                    // Triangle (M, P, I) in either orientation.
                    const double d1 = cross(A, B, q), d2 = cross(B, C, q), d3 = cross(C, A, q);
                    const bool inside = (d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0);
                    if (inside && locallyInside(i, M)) {
                        const double angle = std::abs(q.y - M.y) / std::max(q.x - M.x, 1e-300);
                        if (angle < bestAngle || (angle == bestAngle && q.x < at(p).p.x)) {
                            bestAngle = angle;
                            p = i;
                        }
                    }
                }
                i = at(i).next;
            } while (i != outer);
        }
        // Of coincident outline vertices (earlier bridges) use the one whose wedge sees M.
        if (!locallyInside(p, M)) {
            i = outer;
            do {
                if (at(i).p == at(p).p && locallyInside(i, M)) {
                    p = i;
                    break;
                }
                i = at(i).next;
            } while (i != outer);
        }
        // Splice: p → m … (hole) … m' → p' → next(p).
        const int m2 = static_cast<int>(nodes.size());
        nodes.push_back({at(m).p, at(m).index});
        const int p2 = static_cast<int>(nodes.size());
        nodes.push_back({at(p).p, at(p).index});
        const int pn = at(p).next;
        const int mp = at(m).prev;
        at(p).next = m;
        at(m).prev = p;
        at(mp).next = m2;
        at(m2).prev = mp;
        at(m2).next = p2;
        at(p2).prev = m2;
        at(p2).next = pn;
        at(pn).prev = p2;
        return true;
    }

    bool clip(int start, std::size_t count, bool allowDegenerate, std::vector<std::array<std::uint32_t, 3>>& out) {
        // Uniform grid over the remaining nodes for the point-in-ear tests.
        glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
        for (const Node& nd : nodes) {
            lo = glm::min(lo, nd.p);
            hi = glm::max(hi, nd.p);
        }
        const double span = std::max(hi.x - lo.x, hi.y - lo.y);
        if (!(span > 0.0)) return false;
        const int cells = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(count) / 2.0)));
        const double cw = std::max((hi.x - lo.x) / cells, span * 1e-9), ch = std::max((hi.y - lo.y) / cells, span * 1e-9);
        const auto cellOf = [&](const glm::dvec2& q) {
            const int cx = std::clamp(static_cast<int>((q.x - lo.x) / cw), 0, cells - 1);
            const int cy = std::clamp(static_cast<int>((q.y - lo.y) / ch), 0, cells - 1);
            return std::pair<int, int>(cx, cy);
        };
        std::vector<std::vector<int>> grid(static_cast<std::size_t>(cells * cells));
        {
            int i = start;
            do {
                const auto [cx, cy] = cellOf(at(i).p);
                grid[static_cast<std::size_t>(cy * cells + cx)].push_back(i);
                i = at(i).next;
            } while (i != start);
        }
        const double eps = span * span * 1e-15;
        const auto isEar = [&](int e) {
            const int a = at(e).prev, c = at(e).next;
            const glm::dvec2 &A = at(a).p, &E = at(e).p, &C = at(c).p;
            if (cross(A, E, C) <= eps) return false;
            const glm::dvec2 blo = glm::min(A, glm::min(E, C)), bhi = glm::max(A, glm::max(E, C));
            const auto [x0, y0] = cellOf(blo);
            const auto [x1, y1] = cellOf(bhi);
            for (int cy = y0; cy <= y1; ++cy)
                for (int cx = x0; cx <= x1; ++cx)
                    for (int q : grid[static_cast<std::size_t>(cy * cells + cx)]) {
                        if (q == a || q == e || q == c || at(q).removed) continue;
                        const glm::dvec2& Q = at(q).p;
                        if (Q == A || Q == E || Q == C) continue;
                        if (Q.x < blo.x || Q.x > bhi.x || Q.y < blo.y || Q.y > bhi.y) continue;
                        if (cross(A, E, Q) >= 0.0 && cross(E, C, Q) >= 0.0 && cross(C, A, Q) >= 0.0) return false;
                    }
            return true;
        };
        std::size_t remaining = count;
        int e = start;
        std::size_t fails = 0;
        while (remaining > 3) {
            if (isEar(e)) {
                const int a = at(e).prev, c = at(e).next;
                out.push_back({at(a).index, at(e).index, at(c).index});
                at(e).removed = true;
                at(a).next = c;
                at(c).prev = a;
                --remaining;
                fails = 0;
                e = c;
                continue;
            }
            e = at(e).next;
            if (++fails > remaining) {
                // No strict ear: cut off a vertex that sits on a straight line (as a zero-area
                // triangle, so that a neighbour face using the vertex finds its edges: no T-junction)
                // or the tip of a spike (bridge leftovers: dropped).
                bool dropped = false;
                int i = e;
                for (std::size_t k = 0; k < remaining; ++k, i = at(i).next) {
                    const int a = at(i).prev, c = at(i).next;
                    if (std::abs(cross(at(a).p, at(i).p, at(c).p)) <= eps) {
                        if (at(a).p != at(c).p && at(a).index != at(i).index && at(c).index != at(i).index) {
                            if (!allowDegenerate) return false;
                            out.push_back({at(a).index, at(i).index, at(c).index});
                        }
                        at(i).removed = true;
                        at(a).next = c;
                        at(c).prev = a;
                        --remaining;
                        e = c;
                        dropped = true;
                        break;
                    }
                }
                if (!dropped) return false;
                fails = 0;
            }
        }
        const int a = at(e).prev, c = at(e).next;
        const glm::dvec2 &A = at(a).p, &E = at(e).p, &C = at(c).p;
        if (cross(A, E, C) > eps) out.push_back({at(a).index, at(e).index, at(c).index});
        else if (A != E && E != C && A != C) {  // three distinct collinear points: a zero-area triangle
            if (!allowDegenerate) return false;
            out.push_back({at(a).index, at(e).index, at(c).index});
        }
        return true;
    }
};

}  // namespace

bool triangulatePolygon(const std::vector<std::vector<glm::dvec2>>& rings, std::vector<std::array<std::uint32_t, 3>>& out,
                        bool allowDegenerate) {
    out.clear();
    if (rings.empty() || rings[0].size() < 3) return false;
    EarClipper ec;
    std::uint32_t first = 0;
    const int outer = ec.addRing(rings[0], first, true);
    first += static_cast<std::uint32_t>(rings[0].size());
    std::vector<std::pair<double, int>> holes;
    for (std::size_t r = 1; r < rings.size(); ++r) {
        if (rings[r].size() < 3) return false;
        const int h = ec.addRing(rings[r], first, false);
        first += static_cast<std::uint32_t>(rings[r].size());
        double maxX = -std::numeric_limits<double>::infinity();
        for (const auto& p : rings[r]) maxX = std::max(maxX, p.x);
        holes.emplace_back(maxX, h);
    }
    std::sort(holes.begin(), holes.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& h : holes)
        if (!ec.bridge(h.second, outer)) return false;
    if (!ec.clip(outer, ec.nodes.size(), true, out)) return false;
    // Zero-area triangles (three collinear vertices of different rings, or a vertex on a straight
    // stretch) are flipped away with their neighbour across the long edge: (a, b, c) with b on ac and
    // the neighbour (a, c, d) become (a, b, d) and (b, c, d).
    std::vector<glm::dvec2> pts;
    for (const auto& r : rings) pts.insert(pts.end(), r.begin(), r.end());
    double span = 0.0;
    for (const auto& p : pts) span = std::max(span, std::max(std::abs(p.x - pts[0].x), std::abs(p.y - pts[0].y)));
    const double eps = span * span * 1e-15;
    const auto area2 = [&](const std::array<std::uint32_t, 3>& t) { return cross(pts[t[0]], pts[t[1]], pts[t[2]]); };
    bool degenerate = false;
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (area2(out[i]) > eps) continue;
        bool fixed = false;
        for (int k = 0; k < 3 && !fixed; ++k) {
            // b = out[i][k] in the middle of a = out[i][k+2], c = out[i][k+1]? Try each vertex as b.
            const std::uint32_t b = out[i][static_cast<std::size_t>(k)];
            const std::uint32_t c = out[i][static_cast<std::size_t>((k + 1) % 3)];
            const std::uint32_t a = out[i][static_cast<std::size_t>((k + 2) % 3)];
            const glm::dvec2 ab = pts[b] - pts[a], ac = pts[c] - pts[a];
            const double t = glm::dot(ab, ac);
            if (!(t > 0.0 && t < glm::dot(ac, ac))) continue;
            for (std::size_t j = 0; j < out.size() && !fixed; ++j) {
                if (j == i) continue;
                for (int m = 0; m < 3; ++m) {
                    if (out[j][static_cast<std::size_t>(m)] == a && out[j][static_cast<std::size_t>((m + 1) % 3)] == c) {
                        const std::uint32_t d = out[j][static_cast<std::size_t>((m + 2) % 3)];
                        const std::array<std::uint32_t, 3> t1{a, b, d}, t2{b, c, d};
                        if (area2(t1) > eps && area2(t2) > eps) {
                            out[i] = t1;
                            out[j] = t2;
                            fixed = true;
                        }
                        break;
                    }
                }
            }
        }
        if (!fixed) degenerate = true;
    }
    return allowDegenerate || !degenerate;
}

std::vector<glm::dvec2> projectToPlane(const std::vector<glm::dvec3>& points, const glm::dvec3& n) {
    const glm::dvec3 nn = glm::normalize(n);
    const glm::dvec3 helper = std::abs(nn.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 t = glm::normalize(glm::cross(helper, nn));
    const glm::dvec3 b = glm::cross(nn, t);
    std::vector<glm::dvec2> out;
    out.reserve(points.size());
    for (const auto& p : points) out.emplace_back(glm::dot(p, t), glm::dot(p, b));
    return out;
}

}  // namespace fenestra::sculpt
