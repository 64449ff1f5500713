// mergeCoplanarFaces: the pre-processing of Peethambaran & Wang (2017, Section 3), which wants each
// planar part of a coarse model as one polygon, whereas files triangulate them or split them per
// storey. Region growing compares against the seed face (never the neighbour) so tolerances do not
// accumulate along a gently curved roof.

#include "io/mesh_io.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <unordered_map>

namespace fenestra {
namespace {

glm::dvec3 newellNormal(const Mesh& m, const std::vector<std::uint32_t>& f) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < f.size(); ++i) {
        const glm::dvec3& a = m.vertices[f[i]];
        const glm::dvec3& b = m.vertices[f[(i + 1) % f.size()]];
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return n;
}

struct CellKey {
    long long x, y, z;
    bool operator==(const CellKey&) const = default;
};
struct CellHash {
    std::size_t operator()(const CellKey& k) const {
        return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
    }
};

}  // namespace

Mesh mergeCoplanarFaces(const Mesh& input, double angleToleranceDeg, double distanceTolerance) {
    const double tol = std::max(distanceTolerance, 0.0);
    Mesh m;
    m.origin = input.origin;
    const bool labelled = input.faceLabels.size() == input.faces.size();

    // 1. Weld vertices closer than the tolerance (grid of cell size tol, 27 neighbour cells).
    std::vector<std::uint32_t> weld(input.vertices.size());
    if (tol > 0) {
        std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
        auto cell = [&](const glm::dvec3& p) {
            return CellKey{static_cast<long long>(std::floor(p.x / tol)), static_cast<long long>(std::floor(p.y / tol)),
                           static_cast<long long>(std::floor(p.z / tol))};
        };
        for (std::size_t i = 0; i < input.vertices.size(); ++i) {
            const glm::dvec3& p = input.vertices[i];
            const CellKey c = cell(p);
            std::uint32_t found = UINT32_MAX;
            for (long long dx = -1; dx <= 1 && found == UINT32_MAX; ++dx)
                for (long long dy = -1; dy <= 1 && found == UINT32_MAX; ++dy)
                    for (long long dz = -1; dz <= 1 && found == UINT32_MAX; ++dz) {
                        const auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
                        if (it == grid.end()) continue;
                        for (auto r : it->second)
                            if (glm::length(m.vertices[r] - p) <= tol) {
                                found = r;
                                break;
                            }
                    }
            if (found == UINT32_MAX) {
                found = static_cast<std::uint32_t>(m.vertices.size());
                m.vertices.push_back(p);
                grid[c].push_back(found);
            }
            weld[i] = found;
        }
    } else {
        m.vertices = input.vertices;
        for (std::size_t i = 0; i < weld.size(); ++i) weld[i] = static_cast<std::uint32_t>(i);
    }

    // 2. Faces on welded vertices; degenerate ones (fewer than 3 distinct corners) are removed.
    std::vector<std::vector<std::uint32_t>> faces;
    std::vector<std::string> labels;
    for (std::size_t fi = 0; fi < input.faces.size(); ++fi) {
        std::vector<std::uint32_t> f;
        for (auto v : input.faces[fi]) {
            if (v >= weld.size()) continue;
            const auto w = weld[v];
            if (f.empty() || f.back() != w) f.push_back(w);
        }
        while (f.size() > 1 && f.front() == f.back()) f.pop_back();
        if (f.size() < 3) continue;
        faces.push_back(std::move(f));
        labels.push_back(labelled ? input.faceLabels[fi] : std::string());
    }
    const std::size_t nf = faces.size();
    std::vector<glm::dvec3> normal(nf);
    std::vector<bool> valid(nf);
    for (std::size_t f = 0; f < nf; ++f) {
        const glm::dvec3 n = newellNormal(m, faces[f]);
        const double len = glm::length(n);
        valid[f] = len > 1e-12;
        normal[f] = valid[f] ? n / len : glm::dvec3(0.0);
    }

    // 3. Edge adjacency (undirected).
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
    for (std::uint32_t f = 0; f < nf; ++f)
        for (std::size_t i = 0; i < faces[f].size(); ++i) {
            auto a = faces[f][i], b = faces[f][(i + 1) % faces[f].size()];
            edges[{std::min(a, b), std::max(a, b)}].push_back(f);
        }
    std::vector<std::vector<std::uint32_t>> vertexFaces(m.vertices.size());
    for (std::uint32_t f = 0; f < nf; ++f)
        for (auto v : faces[f]) vertexFaces[v].push_back(f);

    // 4. Region growing from seeds.
    const double cosTol = std::cos(angleToleranceDeg * M_PI / 180.0);
    std::vector<std::int64_t> region(nf, -1);
    std::vector<std::vector<std::uint32_t>> regions;
    for (std::uint32_t seed = 0; seed < nf; ++seed) {
        if (region[seed] >= 0) continue;
        const auto r = static_cast<std::int64_t>(regions.size());
        regions.push_back({seed});
        region[seed] = r;
        if (!valid[seed]) continue;
        const glm::dvec3 n0 = normal[seed];
        const double d0 = glm::dot(n0, m.vertices[faces[seed][0]]);
        std::deque<std::uint32_t> queue{seed};
        while (!queue.empty()) {
            const auto f = queue.front();
            queue.pop_front();
            for (std::size_t i = 0; i < faces[f].size(); ++i) {
                auto a = faces[f][i], b = faces[f][(i + 1) % faces[f].size()];
                const auto& adj = edges[{std::min(a, b), std::max(a, b)}];
                if (adj.size() != 2) continue;  // boundary or non-manifold edge: never merge across
                const auto g = adj[0] == f ? adj[1] : adj[0];
                if (region[g] >= 0 || !valid[g] || labels[g] != labels[seed]) continue;
                if (glm::dot(normal[g], n0) < cosTol) continue;
                bool onPlane = true;
                for (auto v : faces[g])
                    if (std::abs(glm::dot(n0, m.vertices[v]) - d0) > tol) {
                        onPlane = false;
                        break;
                    }
                if (!onPlane) continue;
                region[g] = r;
                regions.back().push_back(g);
                queue.push_back(g);
            }
        }
    }

    // 5. Outline of each region: directed edges whose reverse is not in the region.
    Mesh out;
    out.origin = m.origin;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const auto& rf = regions[r];
        auto keepOriginals = [&] {
            for (auto f : rf) {
                out.faces.push_back(faces[f]);
                out.faceLabels.push_back(labels[f]);
            }
        };
        if (rf.size() == 1) {
            keepOriginals();
            continue;
        }
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
        for (auto f : rf)
            for (std::size_t i = 0; i < faces[f].size(); ++i) ++directed[{faces[f][i], faces[f][(i + 1) % faces[f].size()]}];
        std::unordered_map<std::uint32_t, std::uint32_t> next;
        bool simple = true;
        std::size_t boundaryCount = 0;
        for (const auto& [e, count] : directed) {
            const auto rev = directed.find({e.second, e.first});
            const int revCount = rev == directed.end() ? 0 : rev->second;
            if (count == 1 && revCount == 1) continue;  // interior edge
            if (count != 1 || revCount != 0) {
                simple = false;  // inconsistent orientation or repeated edge
                break;
            }
            if (!next.emplace(e.first, e.second).second) {
                simple = false;  // the outline touches itself at a vertex
                break;
            }
            ++boundaryCount;
        }
        if (!simple || next.empty()) {
            keepOriginals();
            continue;
        }
        std::vector<std::uint32_t> loop;
        std::uint32_t v = next.begin()->first;
        const std::uint32_t start = v;
        do {
            loop.push_back(v);
            const auto it = next.find(v);
            if (it == next.end()) {
                simple = false;
                break;
            }
            v = it->second;
        } while (v != start && loop.size() <= boundaryCount);
        if (!simple || loop.size() != boundaryCount) {  // several loops: a hole or separate pieces
            keepOriginals();
            continue;
        }
        // Drop collinear outline vertices that no face outside the region uses (so no T-junction
        // appears in a neighbouring polygon).
        auto privateVertex = [&](std::uint32_t x) {
            for (auto f : vertexFaces[x])
                if (region[f] != static_cast<std::int64_t>(r)) return false;
            return true;
        };
        bool changed = true;
        while (changed && loop.size() > 3) {
            changed = false;
            for (std::size_t i = 0; i < loop.size() && loop.size() > 3; ++i) {
                const glm::dvec3& a = m.vertices[loop[(i + loop.size() - 1) % loop.size()]];
                const glm::dvec3& b = m.vertices[loop[i]];
                const glm::dvec3& c = m.vertices[loop[(i + 1) % loop.size()]];
                const glm::dvec3 ac = c - a;
                const double len = glm::length(ac);
                if (len <= 0) continue;
                const double dist = glm::length(glm::cross(b - a, ac)) / len;
                if (dist <= tol && glm::dot(b - a, ac) > 0 && glm::dot(c - b, ac) > 0 && privateVertex(loop[i])) {
                    loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(i));
                    changed = true;
                }
            }
        }
        out.faces.push_back(std::move(loop));
        out.faceLabels.push_back(labels[rf.front()]);
    }

    // 6. Compact the vertices the faces still use.
    std::vector<std::uint32_t> remap(m.vertices.size(), UINT32_MAX);
    for (auto& f : out.faces)
        for (auto& v : f) {
            if (remap[v] == UINT32_MAX) {
                remap[v] = static_cast<std::uint32_t>(out.vertices.size());
                out.vertices.push_back(m.vertices[v]);
            }
            v = remap[v];
        }
    if (!labelled) out.faceLabels.clear();
    return out;
}

}  // namespace fenestra
