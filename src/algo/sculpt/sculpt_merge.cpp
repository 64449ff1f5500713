// mergeCoplanarTriangles of sculpt.h: the corefinement and Nef outputs are triangle meshes with
// Steiner vertices on straight creases; a façade model reads (and exports) far better as polygons.
#include "algo/sculpt/polygon_triangulation.h"
#include "algo/sculpt/sculpt.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace fenestra::sculpt {
namespace {

glm::dvec3 newellOf(const Mesh& m, const std::vector<std::uint32_t>& f) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < f.size(); ++i) {
        const glm::dvec3& a = m.vertices[f[i]];
        const glm::dvec3& b = m.vertices[f[(i + 1) % f.size()]];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

std::uint64_t key(std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; }

struct Region {
    std::vector<std::size_t> faces;
    glm::dvec3 normal{0.0};
    bool clean = true;
    std::vector<std::vector<std::uint32_t>> loops;  // outer first after classification
};

}  // namespace

Mesh mergeCoplanarTriangles(const Mesh& mesh, double angleToleranceDeg, double distanceTolerance, std::vector<std::size_t>* sourceFace) {
    const std::size_t nf = mesh.faces.size();
    const bool labelled = mesh.faceLabels.size() == nf;
    if (sourceFace) {
        sourceFace->resize(nf);
        for (std::size_t f = 0; f < nf; ++f) (*sourceFace)[f] = f;
    }
    for (const auto& f : mesh.faces) {
        if (f.size() < 3) return mesh;
        for (auto i : f)
            if (i >= mesh.vertices.size()) return mesh;
    }
    std::vector<glm::dvec3> normal(nf);
    for (std::size_t f = 0; f < nf; ++f) {
        const glm::dvec3 n = newellOf(mesh, mesh.faces[f]);
        const double l = glm::length(n);
        normal[f] = l > 0.0 ? n / l : glm::dvec3(0.0);
    }
    // Directed edge → face; an undirected edge with exactly one face each way is mergeable.
    std::unordered_map<std::uint64_t, std::size_t> directed;
    std::unordered_map<std::uint64_t, int> uses;
    directed.reserve(nf * 3);
    for (std::size_t f = 0; f < nf; ++f) {
        const auto& fv = mesh.faces[f];
        for (std::size_t i = 0; i < fv.size(); ++i) {
            const std::uint32_t a = fv[i], b = fv[(i + 1) % fv.size()];
            directed[key(a, b)] = f;
            uses[key(std::min(a, b), std::max(a, b))]++;
        }
    }
    const double cosTol = std::cos(angleToleranceDeg * 3.14159265358979323846 / 180.0);
    std::vector<int> regionOf(nf, -1);
    std::vector<Region> regions;
    for (std::size_t seed = 0; seed < nf; ++seed) {
        if (regionOf[seed] >= 0) continue;
        Region r;
        r.normal = normal[seed];
        const double d = glm::dot(r.normal, mesh.vertices[mesh.faces[seed][0]]);
        const int id = static_cast<int>(regions.size());
        std::vector<std::size_t> stack{seed};
        regionOf[seed] = id;
        while (!stack.empty()) {
            const std::size_t f = stack.back();
            stack.pop_back();
            r.faces.push_back(f);
            if (glm::length(r.normal) == 0.0) continue;  // a degenerate face stays alone
            const auto& fv = mesh.faces[f];
            for (std::size_t i = 0; i < fv.size(); ++i) {
                const std::uint32_t a = fv[i], b = fv[(i + 1) % fv.size()];
                if (uses[key(std::min(a, b), std::max(a, b))] != 2) continue;
                auto it = directed.find(key(b, a));
                if (it == directed.end()) continue;
                const std::size_t g = it->second;
                const double dot = glm::dot(normal[g], r.normal);
                if (regionOf[g] >= 0 || dot < cosTol) continue;
                if (labelled && mesh.faceLabels[g] != mesh.faceLabels[seed]) continue;
                bool planar = true;
                for (auto v : mesh.faces[g]) planar = planar && std::abs(glm::dot(r.normal, mesh.vertices[v]) - d) <= distanceTolerance;
                if (!planar) continue;
                regionOf[g] = id;
                stack.push_back(g);
            }
        }
        regions.push_back(std::move(r));
    }
    // Boundary loops of each region.
    for (auto& r : regions) {
        if (r.faces.size() == 1) {
            r.loops.push_back(mesh.faces[r.faces[0]]);
            continue;
        }
        const int id = regionOf[r.faces[0]];
        std::unordered_map<std::uint32_t, std::uint32_t> next;
        for (auto f : r.faces) {
            const auto& fv = mesh.faces[f];
            for (std::size_t i = 0; i < fv.size(); ++i) {
                const std::uint32_t a = fv[i], b = fv[(i + 1) % fv.size()];
                auto it = directed.find(key(b, a));
                const bool inner = uses[key(std::min(a, b), std::max(a, b))] == 2 && it != directed.end() && regionOf[it->second] == id;
                if (inner) continue;
                if (!next.emplace(a, b).second) r.clean = false;  // the outline touches itself at a
            }
        }
        if (!r.clean) continue;
        while (!next.empty()) {
            std::vector<std::uint32_t> loop;
            const std::uint32_t start = next.begin()->first;
            std::uint32_t v = start;
            do {
                auto it = next.find(v);
                if (it == next.end()) {
                    r.clean = false;
                    break;
                }
                loop.push_back(v);
                v = it->second;
                next.erase(it);
            } while (v != start);
            if (!r.clean) break;
            r.loops.push_back(std::move(loop));
        }
        if (!r.clean) continue;
        // Outer loop first (positive area about the normal); exactly one may be positive.
        int outer = -1;
        for (std::size_t l = 0; l < r.loops.size(); ++l) {
            if (glm::dot(newellOf(mesh, r.loops[l]), r.normal) > 0.0) {
                if (outer >= 0) r.clean = false;
                outer = static_cast<int>(l);
            }
        }
        if (outer < 0) r.clean = false;
        if (r.clean && outer != 0) std::swap(r.loops[0], r.loops[static_cast<std::size_t>(outer)]);
    }

    std::vector<std::vector<std::uint32_t>> out;
    std::vector<std::size_t> outFrom;  // per output face, an input face of its region
    std::vector<char> keep;
    for (int pass = 0; pass < 4; ++pass) {
        // A vertex goes when no unclean region uses it and it sits on a straight stretch of every
        // outline it is on (corefinement's Steiner points on creases; interior vertices go anyway).
        keep.assign(mesh.vertices.size(), 0);
        std::vector<char> onLoop(mesh.vertices.size(), 0), bent(mesh.vertices.size(), 0);
        for (const auto& r : regions) {
            if (!r.clean) {
                for (auto f : r.faces)
                    for (auto v : mesh.faces[f]) keep[v] = 1;
                continue;
            }
            for (const auto& loop : r.loops)
                for (std::size_t i = 0; i < loop.size(); ++i) {
                    const std::uint32_t v = loop[i];
                    const glm::dvec3& p = mesh.vertices[loop[(i + loop.size() - 1) % loop.size()]];
                    const glm::dvec3& c = mesh.vertices[v];
                    const glm::dvec3& n = mesh.vertices[loop[(i + 1) % loop.size()]];
                    onLoop[v] = 1;
                    const glm::dvec3 dir = n - p;
                    const double len = glm::length(dir);
                    const bool straight = len > 0.0 && glm::length(glm::cross(c - p, dir)) / len <= distanceTolerance &&
                                          glm::dot(c - p, dir) > 0.0 && glm::dot(n - c, dir) > 0.0;
                    if (!straight) bent[v] = 1;
                }
        }
        for (std::size_t v = 0; v < keep.size(); ++v)
            if (onLoop[v] && bent[v]) keep[v] = 1;
        out.clear();
        outFrom.clear();
        bool retry = false;
        for (auto& r : regions) {
            if (!r.clean) {
                for (auto f : r.faces) {
                    out.push_back(mesh.faces[f]);
                    outFrom.push_back(f);
                }
                continue;
            }
            std::vector<std::vector<std::uint32_t>> rings;
            for (const auto& loop : r.loops) {
                std::vector<std::uint32_t> kept;
                for (auto v : loop)
                    if (keep[v]) kept.push_back(v);
                rings.push_back(std::move(kept));
            }
            bool ok = true;
            for (const auto& ring : rings) ok = ok && ring.size() >= 3;
            if (ok && rings.size() == 1) {
                out.push_back(rings[0]);
                outFrom.push_back(r.faces[0]);
                continue;
            }
            std::vector<std::vector<glm::dvec2>> rings2;
            std::vector<std::uint32_t> ids;
            if (ok) {
                for (const auto& ring : rings) {
                    std::vector<glm::dvec3> pts;
                    for (auto v : ring) {
                        pts.push_back(mesh.vertices[v]);
                        ids.push_back(v);
                    }
                    rings2.push_back(projectToPlane(pts, r.normal));
                }
            }
            std::vector<std::array<std::uint32_t, 3>> tris;
            if (ok && triangulatePolygon(rings2, tris, false)) {
                // Counter-clockwise triangles whose areas add up to the region's cannot overlap.
                double want = 0.0, got = 0.0, scale = 0.0;
                for (const auto& ring : rings2)
                    for (std::size_t i = 0; i < ring.size(); ++i) {
                        const auto& p = ring[i];
                        const auto& q = ring[(i + 1) % ring.size()];
                        want += 0.5 * (p.x * q.y - q.x * p.y);
                        scale += std::abs(0.5 * (p.x * q.y - q.x * p.y));
                    }
                std::vector<glm::dvec2> flat;
                for (const auto& ring : rings2) flat.insert(flat.end(), ring.begin(), ring.end());
                bool positive = true;
                for (const auto& t : tris) {
                    const glm::dvec2 &a = flat[t[0]], &b = flat[t[1]], &c = flat[t[2]];
                    const double ar = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
                    positive = positive && ar > 0.0;
                    got += ar;
                }
                if (positive && std::abs(got - want) <= 1e-9 * std::max(1.0, scale)) {
                    for (const auto& t : tris) {
                        out.push_back({ids[t[0]], ids[t[1]], ids[t[2]]});
                        outFrom.push_back(r.faces[0]);
                    }
                    continue;
                }
            }
            r.clean = false;  // keep its triangles, and the vertices they need, next pass
            retry = true;
        }
        if (!retry) break;
    }
    // Compact.
    Mesh result;
    result.origin = mesh.origin;
    std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
    for (auto& f : out)
        for (auto& v : f) {
            if (remap[v] == UINT32_MAX) {
                remap[v] = static_cast<std::uint32_t>(result.vertices.size());
                result.vertices.push_back(mesh.vertices[v]);
            }
            v = remap[v];
        }
    result.faces = std::move(out);
    if (labelled) {
        result.faceLabels.reserve(outFrom.size());
        for (auto f : outFrom) result.faceLabels.push_back(mesh.faceLabels[f]);
    }
    if (sourceFace) *sourceFace = std::move(outFrom);
    return result;
}

}  // namespace fenestra::sculpt
