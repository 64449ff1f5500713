// Polygons with holes as single faces: Fenestra's Mesh faces are simple index loops, but CityGML
// ground and roof surfaces of buildings with courtyards have inner rings. Each inner ring is joined
// to the outline by a zero-width bridge (a "keyhole" polygon), which keeps one face per semantic
// surface; area (Newell), even-odd point-in-polygon and ear-clipping triangulation all treat the
// doubled bridge edges correctly.

#include "io/formats.h"

#include <algorithm>
#include <cmath>

namespace fenestra::io_detail {
namespace {

struct P2 {
    double x, y;
};

double cross(P2 o, P2 a, P2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

/// True when segments ab and cd cross at a point interior to both (touching at ends does not count).
bool properlyIntersect(P2 a, P2 b, P2 c, P2 d) {
    const double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

double signedArea(const std::vector<std::size_t>& ring, const std::vector<P2>& p) {
    double a = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const P2 u = p[ring[i]], v = p[ring[(i + 1) % ring.size()]];
        a += u.x * v.y - v.x * u.y;
    }
    return a / 2;
}

}  // namespace

std::vector<std::size_t> bridgeHoles(const std::vector<glm::dvec3>& points, const std::vector<std::size_t>& outer,
                                     std::vector<std::vector<std::size_t>> holes) {
    if (holes.empty()) return outer;
    // Project onto the plane's dominant axes.
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < outer.size(); ++i) {
        const glm::dvec3& a = points[outer[i]];
        const glm::dvec3& b = points[outer[(i + 1) % outer.size()]];
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    const glm::dvec3 an = glm::abs(n);
    const int drop = an.x >= an.y && an.x >= an.z ? 0 : (an.y >= an.z ? 1 : 2);
    const int u = drop == 0 ? 1 : 0, v = drop == 2 ? 1 : 2;
    std::vector<P2> p(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) p[i] = {points[i][u], points[i][v]};

    std::vector<std::size_t> loop = outer;
    const double outerSign = signedArea(outer, p);
    for (auto& h : holes)
        if ((signedArea(h, p) > 0) == (outerSign > 0)) std::reverse(h.begin(), h.end());
    // Rightmost holes first, the classic order that keeps later bridges from crossing earlier ones.
    std::sort(holes.begin(), holes.end(), [&](const auto& a, const auto& b) {
        auto maxX = [&](const auto& r) {
            double m = -INFINITY;
            for (auto i : r) m = std::max(m, p[i].x);
            return m;
        };
        return maxX(a) > maxX(b);
    });
    for (std::size_t hi = 0; hi < holes.size(); ++hi) {
        const auto& hole = holes[hi];
        struct Cand {
            double d2;
            std::size_t li, hj;
        };
        std::vector<Cand> cands;
        for (std::size_t li = 0; li < loop.size(); ++li)
            for (std::size_t hj = 0; hj < hole.size(); ++hj) {
                const P2 a = p[loop[li]], b = p[hole[hj]];
                cands.push_back({(a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y), li, hj});
            }
        std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.d2 < b.d2; });
        auto clear = [&](const Cand& c) {
            const std::size_t A = loop[c.li], B = hole[c.hj];
            auto blocks = [&](const std::vector<std::size_t>& r) {
                for (std::size_t i = 0; i < r.size(); ++i) {
                    const std::size_t s = r[i], t = r[(i + 1) % r.size()];
                    if (s == A || t == A || s == B || t == B) continue;
                    if (properlyIntersect(p[A], p[B], p[s], p[t])) return true;
                }
                return false;
            };
            if (blocks(loop)) return false;
            for (std::size_t k = hi; k < holes.size(); ++k)
                if (blocks(holes[k])) return false;
            return true;
        };
        Cand chosen = cands.front();  // degenerate input: fall back to the closest pair
        for (const auto& c : cands)
            if (clear(c)) {
                chosen = c;
                break;
            }
        std::vector<std::size_t> next(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(chosen.li) + 1);
        for (std::size_t k = 0; k <= hole.size(); ++k) next.push_back(hole[(chosen.hj + k) % hole.size()]);
        next.push_back(loop[chosen.li]);
        next.insert(next.end(), loop.begin() + static_cast<std::ptrdiff_t>(chosen.li) + 1, loop.end());
        loop = std::move(next);
    }
    return loop;
}

}  // namespace fenestra::io_detail
