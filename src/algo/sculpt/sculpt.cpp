#include "algo/sculpt/sculpt.h"

#include "algo/sculpt/polygon_triangulation.h"
#include "algo/sculpt/sculpt_internal.h"
#include "model/error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace fenestra::sculpt {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

glm::dvec3 newell(const std::vector<glm::dvec3>& pts, const std::vector<std::uint32_t>& f) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < f.size(); ++i) {
        const glm::dvec3& a = pts[f[i]];
        const glm::dvec3& b = pts[f[(i + 1) % f.size()]];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return 0.5 * n;
}

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

// The margin is harmless where the start cap has empty space (difference) or solid (union) behind
// it — every case but a first code '-#' (solid wall behind) or '+$' (open air behind). It is only
// needed where the start cap is not bit-exactly on the face it starts from: a first code (the wall
// plane is the coarse mesh's, the cap comes from the frame) or a later code with an offset (the
// shrunk polygon is recomputed). A later code without offset starts on the previous box's face
// with the very same coordinates; a margin there would only add 1e-4 m coplanar strips along the
// previous box's side faces, whose Steiner points corefinement must round.
double marginOf(const SculptBox& b, double margin) {
    if (b.code == 0 && ((b.op == SculptOp::Difference && b.direction == SculptDirection::OutOf) ||
                        (b.op == SculptOp::Union && b.direction == SculptDirection::Into)))
        return 0.0;
    if (b.code > 0 && b.offset == 0.0) return 0.0;
    return margin;
}

// A box with its margin, prepared for the overlap tests.
struct BoxShape {
    std::vector<glm::dvec3> points;
    std::vector<glm::dvec3> axes;  // unit face normals
    glm::dvec3 lo{0.0}, hi{0.0};
};

BoxShape shapeOf(const SculptBox& b, double margin) {
    margin = marginOf(b, margin);
    BoxShape s;
    const glm::dvec3 axis = b.extrusion / b.depth();
    const glm::dvec3 back = -axis * margin;
    for (const auto& p : b.base) {
        s.points.push_back(p + back);
        s.points.push_back(p + b.extrusion);
    }
    for (const PrismFace& f : prismFaces(b))
        if (f.area > 0.0) s.axes.push_back(f.normal);
    s.lo = s.hi = s.points[0];
    for (const auto& p : s.points) {
        s.lo = glm::min(s.lo, p);
        s.hi = glm::max(s.hi, p);
    }
    return s;
}

// Separating-axis test over the face normals of both (convex hulls of the) prisms. Conservative:
// may report contact where there is none (never the opposite). `gap` > 0 asks "are they apart by
// more than gap" (touching counts as contact), gap < 0 "do their interiors overlap by more than |gap|".
bool mayMeet(const BoxShape& a, const BoxShape& b, double gap) {
    for (int k = 0; k < 3; ++k)
        if (a.hi[k] + gap < b.lo[k] || b.hi[k] + gap < a.lo[k]) return false;
    const auto separates = [&](const glm::dvec3& n) {
        double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
        for (const auto& p : a.points) {
            const double d = glm::dot(p, n);
            a0 = std::min(a0, d);
            a1 = std::max(a1, d);
        }
        for (const auto& p : b.points) {
            const double d = glm::dot(p, n);
            b0 = std::min(b0, d);
            b1 = std::max(b1, d);
        }
        return a1 + gap < b0 || b1 + gap < a0;
    };
    for (const auto& n : a.axes)
        if (separates(n)) return false;
    for (const auto& n : b.axes)
        if (separates(n)) return false;
    return true;
}

// Candidate pairs by sweep along the axis of largest extent.
template <class F>
void forCandidatePairs(const std::vector<BoxShape>& shapes, double gap, F&& f) {
    if (shapes.empty()) return;
    glm::dvec3 lo = shapes[0].lo, hi = shapes[0].hi;
    for (const auto& s : shapes) {
        lo = glm::min(lo, s.lo);
        hi = glm::max(hi, s.hi);
    }
    const glm::dvec3 ext = hi - lo;
    const int ax = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    std::vector<std::size_t> order(shapes.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return shapes[a].lo[ax] < shapes[b].lo[ax]; });
    for (std::size_t i = 0; i < order.size(); ++i) {
        const BoxShape& a = shapes[order[i]];
        for (std::size_t j = i + 1; j < order.size(); ++j) {
            const BoxShape& b = shapes[order[j]];
            if (b.lo[ax] > a.hi[ax] + std::abs(gap)) break;
            f(order[i], order[j]);
        }
    }
}

// Appends the prism (with margin) to `m`, caps triangulated (ear clipping: caps may be non-convex);
// `source` gets per triangle sourceBase + the prism face it belongs to (prismFaces order).
void appendBox(Mesh& m, std::vector<std::uint32_t>& source, const SculptBox& b, double margin, std::uint32_t sourceBase) {
    const Mesh box = boxMesh(b, marginOf(b, margin));
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), box.vertices.begin(), box.vertices.end());
    const std::size_t n = b.base.size();
    const glm::dvec3 axis = b.extrusion / b.depth();
    std::vector<std::array<std::uint32_t, 3>> tris;
    if (n == 3) {
        tris.push_back({0, 1, 2});
    } else if (n == 4) {
        tris.push_back({0, 1, 2});
        tris.push_back({0, 2, 3});
    } else if (!triangulatePolygon({projectToPlane(b.base, axis)}, tris)) {
        throw InvalidArgumentError("sculpt: element " + std::to_string(b.element) + ", face " + std::to_string(b.face) +
                                   ", code " + std::to_string(b.code) + ": the box base cannot be triangulated");
    }
    for (const auto& t : tris) {
        // boxMesh: vertices 0..n-1 the base, n..2n-1 the far cap.
        m.faces.push_back({base + t[2], base + t[1], base + t[0]});
        m.faces.push_back({base + static_cast<std::uint32_t>(n) + t[0], base + static_cast<std::uint32_t>(n) + t[1],
                           base + static_cast<std::uint32_t>(n) + t[2]});
        source.push_back(sourceBase);
        source.push_back(sourceBase + 1);
    }
    for (std::size_t i = 2; i < box.faces.size(); ++i) {
        const auto& q = box.faces[i];
        m.faces.push_back({base + q[0], base + q[1], base + q[2]});
        m.faces.push_back({base + q[0], base + q[2], base + q[3]});
        source.push_back(sourceBase + static_cast<std::uint32_t>(i));
        source.push_back(sourceBase + static_cast<std::uint32_t>(i));
    }
}

void validateCoarse(const Mesh& coarse) {
    if (coarse.faces.empty()) throw InvalidArgumentError("sculpt: the coarse mesh has no faces");
    for (const auto& v : coarse.vertices)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            throw InvalidArgumentError("sculpt: the coarse mesh has a non-finite vertex");
    for (std::size_t f = 0; f < coarse.faces.size(); ++f) {
        if (coarse.faces[f].size() < 3) throw InvalidArgumentError("sculpt: face " + std::to_string(f) + " of the coarse mesh has fewer than 3 vertices");
        for (auto i : coarse.faces[f])
            if (i >= coarse.vertices.size())
                throw InvalidArgumentError("sculpt: face " + std::to_string(f) + " of the coarse mesh has vertex index " + std::to_string(i) +
                                           " out of range");
    }
}

void validateBoxes(const std::vector<SculptBox>& boxes) {
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const SculptBox& b = boxes[i];
        const std::string who = "sculpt: box " + std::to_string(i) + " (element " + std::to_string(b.element) + ", face " +
                                std::to_string(b.face) + ", code " + std::to_string(b.code) + ")";
        const double d = b.depth();
        if (!(d > 0.0) || !std::isfinite(d)) throw InvalidArgumentError(who + " has zero or non-finite depth");
        if (b.base.size() < 3) throw InvalidArgumentError(who + " has a base of fewer than 3 vertices");
        for (const auto& p : b.base)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) throw InvalidArgumentError(who + " has a non-finite vertex");
        if (!(b.volume() > 0.0)) throw InvalidArgumentError(who + " has a base of zero area");
    }
}

Mesh meshOf(const detail::TriSoup& soup, const glm::dvec3& origin) {
    Mesh m;
    m.origin = origin;
    m.vertices = soup.points;
    m.faces.reserve(soup.triangles.size());
    for (const auto& t : soup.triangles) m.faces.push_back({t[0], t[1], t[2]});
    return m;
}

// Triangles of a polygon: ear clipping (faces may be non-convex after the coplanar merge), a fan when
// that fails (a degenerate face, which checkMesh reports anyway). `rotation`: the vertex the clipper
// starts from (it clips the first ear it finds, so another start gives another triangulation).
void triangulateFace(const Mesh& m, const std::vector<std::uint32_t>& f, std::size_t rotation, std::vector<std::array<std::uint32_t, 3>>& out) {
    if (f.size() == 3) {
        out.push_back({f[0], f[1], f[2]});
        return;
    }
    const std::size_t n = f.size();
    const glm::dvec3 normal = newell(m.vertices, f);
    if (glm::length(normal) > 0.0) {
        std::vector<glm::dvec3> pts;
        pts.reserve(n);
        for (std::size_t k = 0; k < n; ++k) pts.push_back(m.vertices[f[(k + rotation) % n]]);
        std::vector<std::array<std::uint32_t, 3>> tris;
        if (triangulatePolygon({projectToPlane(pts, normal)}, tris) && tris.size() == n - 2) {
            for (const auto& t : tris) out.push_back({f[(t[0] + rotation) % n], f[(t[1] + rotation) % n], f[(t[2] + rotation) % n]});
            return;
        }
    }
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({f[0], f[i], f[i + 1]});
}

// `source` (when given) gets per triangle the index of the face it came from.
//
// The faces are triangulated one by one, yet the triangles must still form a 2-manifold: no diagonal
// of one face may be an edge of the mesh or a diagonal another face chose. That happens on a nearly
// planar polygon mesh (a coplanar merge within 1 mm / 1°, 3D BAG's LoD2.2): where a wall and its roof
// share a chain a–b–c whose middle vertex b bends slightly out of both planes, b is a convex corner of
// both polygons and both clippers may cut the same sliver ear (a, b, c); the two copies, of opposite
// orientation, make the edge a–c carry four triangles. Corefinement refuses such a soup and Nef
// polyhedra crash or loop on it. So a face whose triangulation reuses an edge is triangulated again
// from another start vertex (up to kRotations of them); if none avoids the reuse, the first one stays
// and checkMesh / the booleans report the mesh.
detail::TriSoup soupOf(const Mesh& m, std::vector<std::uint32_t>* source = nullptr) {
    constexpr std::size_t kRotations = 16;
    detail::TriSoup s;
    s.points = m.vertices;
    std::vector<char> valid(m.faces.size(), 0);
    std::unordered_set<std::uint64_t> edges;  // every polygon edge, then every diagonal chosen
    for (std::size_t fi = 0; fi < m.faces.size(); ++fi) {
        const auto& f = m.faces[fi];
        bool ok = f.size() >= 3;
        for (auto v : f) ok = ok && v < m.vertices.size();
        valid[fi] = ok;
        if (ok)
            for (std::size_t i = 0; i < f.size(); ++i) edges.insert(edgeKey(f[i], f[(i + 1) % f.size()]));
    }
    std::vector<std::array<std::uint32_t, 3>> tris, firstTris;
    std::vector<std::uint64_t> diagonals, firstDiagonals;
    std::unordered_set<std::uint64_t> own;
    for (std::size_t fi = 0; fi < m.faces.size(); ++fi) {
        if (!valid[fi]) continue;
        const auto& f = m.faces[fi];
        const std::size_t n = f.size();
        if (n == 3) {
            s.triangles.push_back({f[0], f[1], f[2]});
            if (source) source->push_back(static_cast<std::uint32_t>(fi));
            continue;
        }
        own.clear();  // the face's own edges
        for (std::size_t i = 0; i < n; ++i) own.insert(edgeKey(f[i], f[(i + 1) % n]));
        bool reused = true;
        for (std::size_t r = 0; r < std::min(n, kRotations) && reused; ++r) {
            tris.clear();
            diagonals.clear();
            triangulateFace(m, f, r, tris);
            reused = false;
            for (const auto& t : tris)
                for (std::size_t k = 0; k < 3; ++k) {
                    const std::uint64_t e = edgeKey(t[k], t[(k + 1) % 3]);
                    if (own.count(e)) continue;
                    diagonals.push_back(e);
                    reused = reused || edges.count(e) > 0;
                }
            if (r == 0) {
                firstTris = tris;
                firstDiagonals = diagonals;
            }
        }
        if (reused) {  // no start avoids it: keep the first triangulation
            tris.swap(firstTris);
            diagonals.swap(firstDiagonals);
        }
        edges.insert(diagonals.begin(), diagonals.end());
        s.triangles.insert(s.triangles.end(), tris.begin(), tris.end());
        if (source) source->resize(s.triangles.size(), static_cast<std::uint32_t>(fi));
    }
    return s;
}

struct Plan {
    std::vector<detail::Operand> operands;
    std::size_t stages = 0;
    bool sequential = false;
    std::string whySequential;
};

// Source ids (sculpt_internal.h): 0 .. coarseFaces−1 the coarse faces, then per box its prism faces
// (prismFaces order) from sourceBase[box].
struct SourceTable {
    std::size_t coarseFaces = 0;
    std::vector<std::uint32_t> boxBase;  // per box
    std::vector<std::uint32_t> boxOf;    // per box source id (index − coarseFaces) → box
    std::size_t size() const { return coarseFaces + boxOf.size(); }
};

SourceTable sourceTable(std::size_t coarseFaces, const std::vector<SculptBox>& boxes) {
    SourceTable t;
    t.coarseFaces = coarseFaces;
    for (std::size_t b = 0; b < boxes.size(); ++b) {
        t.boxBase.push_back(static_cast<std::uint32_t>(t.size()));
        t.boxOf.resize(t.boxOf.size() + boxes[b].base.size() + 2, static_cast<std::uint32_t>(b));
    }
    return t;
}

Plan plan(const std::vector<SculptBox>& boxes, const SourceTable& sources, double margin, bool staged) {
    Plan p;
    std::vector<BoxShape> shapes;
    shapes.reserve(boxes.size());
    for (const auto& b : boxes) {
        shapes.push_back(shapeOf(b, margin));
        p.stages = std::max(p.stages, static_cast<std::size_t>(b.code + 1));
    }
    // Precondition of the staging (sculpt.h): boxes of different faces with different ops must not
    // share interior. Interior overlap below 1e-9 m is contact, which regularised booleans ignore.
    if (staged) forCandidatePairs(shapes, -1e-9, [&](std::size_t i, std::size_t j) {
        if (!p.whySequential.empty()) return;
        const SculptBox &a = boxes[i], &b = boxes[j];
        if (a.op == b.op || (a.element == b.element && a.face == b.face)) return;
        if (mayMeet(shapes[i], shapes[j], -1e-9))
            p.whySequential = "boxes of element " + std::to_string(a.element) + " face " + std::to_string(a.face) + " and element " +
                              std::to_string(b.element) + " face " + std::to_string(b.face) + " have different ops and may overlap";
    });
    if (!staged) p.whySequential = "staging was switched off";
    if (!p.whySequential.empty()) {
        p.sequential = true;
        for (const auto& b : boxes) {
            detail::Operand op;
            op.op = b.op;
            op.stage = static_cast<std::size_t>(b.code);
            appendBox(op.mesh, op.source, b, margin, sources.boxBase[p.operands.size()]);
            p.operands.push_back(std::move(op));
        }
        return p;
    }
    // Boxes of one operand must not even touch (one operand = one 2-manifold): neighbours found by
    // the sweep get different colours (greedy), each colour of a (stage, op) is one operand.
    std::vector<std::vector<std::size_t>> touching(boxes.size());
    forCandidatePairs(shapes, 1e-9, [&](std::size_t i, std::size_t j) {
        if (boxes[i].code != boxes[j].code || boxes[i].op != boxes[j].op) return;
        if (mayMeet(shapes[i], shapes[j], 1e-9)) {
            touching[i].push_back(j);
            touching[j].push_back(i);
        }
    });
    std::vector<int> colour(boxes.size(), -1);
    int colours = 0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        std::vector<char> used(static_cast<std::size_t>(colours) + 1, 0);
        for (auto j : touching[i])
            if (colour[j] >= 0) used[static_cast<std::size_t>(colour[j])] = 1;
        int c = 0;
        while (used[static_cast<std::size_t>(c)]) ++c;
        colour[i] = c;
        colours = std::max(colours, c + 1);
    }
    for (std::size_t k = 0; k < p.stages; ++k)
        for (SculptOp op : {SculptOp::Difference, SculptOp::Union})
            for (int c = 0; c < colours; ++c) {
                detail::Operand operand;
                operand.op = op;
                operand.stage = k;
                for (std::size_t i = 0; i < boxes.size(); ++i)
                    if (static_cast<std::size_t>(boxes[i].code) == k && boxes[i].op == op && colour[i] == c)
                        appendBox(operand.mesh, operand.source, boxes[i], margin, sources.boxBase[i]);
                if (!operand.mesh.faces.empty()) p.operands.push_back(std::move(operand));
            }
    return p;
}

// ---- face provenance and labels (sculpt.h "Face semantics") ----------------------------------------

struct InputTriangle {
    glm::dvec3 a, b, c;
    glm::dvec3 normal;  // unit, as the input face is oriented
    std::uint32_t source = detail::kNoSource;
    bool reversed = false;  // a difference operand: its faces appear turned inside out in the output
};

// The source of every output triangle that has none (all of them on the Nef path): the input
// triangle whose plane it lies in and which contains its centroid. Candidates come from a hash grid
// of the input triangles' bounding boxes. Among several: orientation as expected (reversed for a
// difference operand) first, then the highest source id (the later box). Returns the number attributed.
std::size_t attributeSources(detail::TriSoup& soup, const Mesh& coarseTris, const std::vector<std::uint32_t>& coarseSource,
                             const std::vector<detail::Operand>& operands, std::size_t& withoutSource) {
    soup.source.resize(soup.triangles.size(), detail::kNoSource);
    std::vector<std::size_t> todo;
    for (std::size_t t = 0; t < soup.triangles.size(); ++t)
        if (soup.source[t] == detail::kNoSource) todo.push_back(t);
    withoutSource = 0;
    if (todo.empty()) return 0;
    std::vector<InputTriangle> in;
    const auto add = [&](const Mesh& m, const std::vector<std::uint32_t>& src, bool reversed) {
        for (std::size_t f = 0; f < m.faces.size() && f < src.size(); ++f) {
            const auto& fv = m.faces[f];
            InputTriangle t;
            t.a = m.vertices[fv[0]];
            t.b = m.vertices[fv[1]];
            t.c = m.vertices[fv[2]];
            const glm::dvec3 n = glm::cross(t.b - t.a, t.c - t.a);
            const double l = glm::length(n);
            if (!(l > 0.0)) continue;
            t.normal = n / l;
            t.source = src[f];
            t.reversed = reversed;
            in.push_back(t);
        }
    };
    add(coarseTris, coarseSource, false);
    for (const auto& op : operands) add(op.mesh, op.source, op.op == SculptOp::Difference);
    if (in.empty()) return 0;
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& t : in) {
        lo = glm::min(lo, glm::min(t.a, glm::min(t.b, t.c)));
        hi = glm::max(hi, glm::max(t.a, glm::max(t.b, t.c)));
    }
    const glm::dvec3 ext = hi - lo;
    const double cell = std::max({ext.x, ext.y, ext.z, 1e-3}) / 64.0;
    const auto cellOf = [&](const glm::dvec3& p) {
        return glm::ivec3(glm::clamp(glm::floor((p - lo) / cell), glm::dvec3(0.0), glm::dvec3(1 << 20)));
    };
    const auto keyOf = [](const glm::ivec3& c) {
        return (static_cast<std::uint64_t>(c.x) << 42) | (static_cast<std::uint64_t>(c.y) << 21) | static_cast<std::uint64_t>(c.z);
    };
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
    constexpr double kPad = 1e-6;  // metres: output points are exact results rounded to double
    for (std::uint32_t i = 0; i < in.size(); ++i) {
        const auto& t = in[i];
        const glm::ivec3 c0 = cellOf(glm::min(t.a, glm::min(t.b, t.c)) - kPad), c1 = cellOf(glm::max(t.a, glm::max(t.b, t.c)) + kPad);
        for (int x = c0.x; x <= c1.x; ++x)
            for (int y = c0.y; y <= c1.y; ++y)
                for (int z = c0.z; z <= c1.z; ++z) grid[keyOf({x, y, z})].push_back(i);
    }
    std::size_t attributed = 0;
    for (auto t : todo) {
        const auto& tri = soup.triangles[t];
        const glm::dvec3 &a = soup.points[tri[0]], &b = soup.points[tri[1]], &c = soup.points[tri[2]];
        const glm::dvec3 n = glm::cross(b - a, c - a);
        const double l = glm::length(n);
        auto it = grid.find(keyOf(cellOf((a + b + c) / 3.0)));
        if (!(l > 0.0) || it == grid.end()) {
            ++withoutSource;
            continue;
        }
        const glm::dvec3 un = n / l, centre = (a + b + c) / 3.0;
        std::uint32_t best = detail::kNoSource;
        bool bestOriented = false;
        for (auto i : it->second) {
            const InputTriangle& q = in[i];
            const double cosine = glm::dot(q.normal, un);
            if (std::abs(cosine) < 1.0 - 1e-6) continue;
            if (std::abs(glm::dot(centre - q.a, q.normal)) > kPad) continue;
            // Barycentric coordinates of the centroid in q's plane.
            const glm::dvec3 e0 = q.b - q.a, e1 = q.c - q.a, w = centre - q.a;
            const double d00 = glm::dot(e0, e0), d01 = glm::dot(e0, e1), d11 = glm::dot(e1, e1), d20 = glm::dot(w, e0), d21 = glm::dot(w, e1);
            const double den = d00 * d11 - d01 * d01;
            if (!(den > 0.0)) continue;
            const double v = (d11 * d20 - d01 * d21) / den, u = (d00 * d21 - d01 * d20) / den;
            const double eps = 1e-9;
            if (v < -eps || u < -eps || u + v > 1.0 + eps) continue;
            const bool oriented = (cosine < 0.0) == q.reversed;
            if (best == detail::kNoSource || (oriented && !bestOriented) || (oriented == bestOriented && q.source > best)) {
                best = q.source;
                bestOriented = oriented;
            }
        }
        if (best == detail::kNoSource) {
            ++withoutSource;
            continue;
        }
        soup.source[t] = best;
        ++attributed;
    }
    return attributed;
}

constexpr double kSin10 = 0.17364817766693033;  // sin 10°
constexpr double kCos10 = 0.98480775301220802;

const char* labelByNormal(const glm::dvec3& n) {
    if (n.z >= kSin10) return kRoofSurface;
    if (n.z <= -kSin10) return kGroundSurface;
    return kWallSurface;
}

// The label and origin of an output face with source `src` and unit outward normal `n`.
std::string labelOf(std::uint32_t src, const glm::dvec3& n, const Mesh& coarse, const SourceTable& table, const std::vector<SculptBox>& boxes,
                    FaceOrigin& origin) {
    origin = FaceOrigin{};
    if (src == detail::kNoSource) return labelByNormal(n);
    if (src < table.coarseFaces) {
        origin.coarseFace = static_cast<int>(src);
        if (coarse.faceLabels.size() == coarse.faces.size() && !coarse.faceLabels[src].empty()) return coarse.faceLabels[src];
        return labelByNormal(n);
    }
    const std::uint32_t b = table.boxOf[src - table.coarseFaces];
    const SculptBox& box = boxes[b];
    const std::uint32_t k = src - table.boxBase[b];  // prismFaces index
    origin.element = box.element;
    origin.box = static_cast<int>(b);
    if (box.isOpening()) {
        if (k == 1) {
            origin.kind = FaceOrigin::Kind::OpeningBack;
            return box.opening == OpeningKind::Door ? kDoor : kWindow;
        }
        origin.kind = FaceOrigin::Kind::Reveal;
        return kWallSurface;
    }
    origin.kind = FaceOrigin::Kind::Installation;
    if (n.z >= kCos10) return kOuterFloorSurface;
    if (n.z <= -kCos10) return kOuterCeilingSurface;
    return kWallSurface;
}

}  // namespace

double meshVolume(const Mesh& mesh) {
    double v = 0.0;
    for (const auto& f : mesh.faces) {
        if (f.size() < 3) continue;
        const glm::dvec3& a = mesh.vertices[f[0]];
        for (std::size_t i = 1; i + 1 < f.size(); ++i) v += glm::dot(a, glm::cross(mesh.vertices[f[i]], mesh.vertices[f[i + 1]]));
    }
    return v / 6.0;
}

std::string MeshCheck::summary() const {
    char buf[480];
    std::snprintf(buf, sizeof buf,
                  "%zu vertices, %zu faces: %s, %s, %s, %zu degenerate faces, %zu self-intersections, %zu non-planar faces (max %.3g m), "
                  "%zu duplicate vertices, volume %.6g m3",
                  vertices, faces,
                  closed() ? "closed" : (std::to_string(boundaryEdges) + " boundary edges").c_str(),
                  manifold() ? "2-manifold" : (std::to_string(nonManifoldEdges) + " non-manifold edges, " + std::to_string(nonManifoldVertices) + " non-manifold vertices").c_str(),
                  oriented() ? "oriented" : (std::to_string(misorientedEdges) + " misoriented edges").c_str(), degenerateFaces, selfIntersections,
                  nonPlanarFaces, maxPlaneDistance, duplicateVertices, volume);
    return buf;
}

MeshCheck checkMesh(const Mesh& mesh, bool selfIntersections) {
    MeshCheckOptions o;
    o.selfIntersections = selfIntersections;
    return checkMesh(mesh, o);
}

MeshCheck checkMesh(const Mesh& mesh, const MeshCheckOptions& options) {
    const bool selfIntersections = options.selfIntersections;
    MeshCheck c;
    c.vertices = mesh.vertices.size();
    c.faces = mesh.faces.size();
    // Directed-edge counts per undirected edge: (a<b uses, a>b uses).
    std::unordered_map<std::uint64_t, std::pair<int, int>> edges;
    edges.reserve(mesh.faces.size() * 4);
    double scale = 0.0;
    for (const auto& v : mesh.vertices) scale = std::max(scale, glm::length(v));
    const double minArea = std::max(1e-300, 1e-20 * scale * scale);
    for (const auto& f : mesh.faces) {
        bool bad = f.size() < 3;
        for (std::size_t i = 0; i < f.size() && !bad; ++i) {
            if (f[i] >= mesh.vertices.size() || f[i] == f[(i + 1) % f.size()]) bad = true;
        }
        if (bad) {
            ++c.degenerateFaces;
            continue;
        }
        if (glm::length(newell(mesh.vertices, f)) <= minArea) ++c.degenerateFaces;
        c.triangles += f.size() - 2;
        for (std::size_t i = 0; i < f.size(); ++i) {
            const std::uint32_t a = f[i], b = f[(i + 1) % f.size()];
            auto& e = edges[edgeKey(a, b)];
            (a < b ? e.first : e.second)++;
        }
    }
    for (const auto& [k, e] : edges) {
        const int n = e.first + e.second;
        if (n == 1) ++c.boundaryEdges;
        else if (n > 2) ++c.nonManifoldEdges;
        else if (e.first != 1) ++c.misorientedEdges;
    }
    // Vertex fans: the corners at a vertex must form one chain through shared edges.
    {
        std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> corners(mesh.vertices.size());  // (prev, next)
        for (const auto& f : mesh.faces) {
            if (f.size() < 3) continue;
            bool okFace = true;
            for (auto i : f) okFace = okFace && i < mesh.vertices.size();
            if (!okFace) continue;
            for (std::size_t i = 0; i < f.size(); ++i) corners[f[i]].push_back({f[(i + f.size() - 1) % f.size()], f[(i + 1) % f.size()]});
        }
        std::vector<int> parent;
        const auto find = [&](int x) {
            while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
            return x;
        };
        for (const auto& cs : corners) {
            if (cs.size() < 2) continue;
            parent.resize(cs.size());
            std::iota(parent.begin(), parent.end(), 0);
            std::unordered_map<std::uint32_t, int> seen;  // neighbour vertex → a corner using the edge
            int groups = static_cast<int>(cs.size());
            for (std::size_t i = 0; i < cs.size(); ++i)
                for (std::uint32_t nb : {cs[i].first, cs[i].second}) {
                    auto [it, inserted] = seen.emplace(nb, static_cast<int>(i));
                    if (!inserted) {
                        const int a = find(it->second), b = find(static_cast<int>(i));
                        if (a != b) {
                            parent[static_cast<std::size_t>(a)] = b;
                            --groups;
                        }
                    }
                }
            if (groups > 1) ++c.nonManifoldVertices;
        }
    }
    // Planarity: distance of every vertex to the plane through the face's centroid with its Newell
    // normal (val3dity fits a least-squares plane; for the near-planar faces in question both agree
    // far below the 1 cm tolerance).
    for (const auto& f : mesh.faces) {
        if (f.size() < 4) continue;
        bool okFace = true;
        for (auto i : f) okFace = okFace && i < mesh.vertices.size();
        if (!okFace) continue;
        const glm::dvec3 n = newell(mesh.vertices, f);
        const double len = glm::length(n);
        if (!(len > 0.0)) continue;  // degenerate, counted above
        glm::dvec3 centre(0.0);
        for (auto i : f) centre += mesh.vertices[i];
        centre /= static_cast<double>(f.size());
        double worst = 0.0;
        for (auto i : f) worst = std::max(worst, std::abs(glm::dot(mesh.vertices[i] - centre, n / len)));
        c.maxPlaneDistance = std::max(c.maxPlaneDistance, worst);
        if (worst > options.planarityTolerance) ++c.nonPlanarFaces;
    }
    // Duplicate vertices: a hash grid of cells of the snap tolerance; neighbours in the 27 cells.
    if (options.snapTolerance > 0.0 && !mesh.vertices.empty()) {
        const double cell = options.snapTolerance;
        const auto keyOf = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
            return (static_cast<std::uint64_t>(x & 0x1fffff) << 42) | (static_cast<std::uint64_t>(y & 0x1fffff) << 21) |
                   static_cast<std::uint64_t>(z & 0x1fffff);
        };
        std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
        grid.reserve(mesh.vertices.size());
        const double tol2 = options.snapTolerance * options.snapTolerance;
        for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
            const glm::dvec3& p = mesh.vertices[v];
            const auto ix = static_cast<std::int64_t>(std::floor(p.x / cell)), iy = static_cast<std::int64_t>(std::floor(p.y / cell)),
                       iz = static_cast<std::int64_t>(std::floor(p.z / cell));
            for (std::int64_t dx = -1; dx <= 1; ++dx)
                for (std::int64_t dy = -1; dy <= 1; ++dy)
                    for (std::int64_t dz = -1; dz <= 1; ++dz) {
                        auto it = grid.find(keyOf(ix + dx, iy + dy, iz + dz));
                        if (it == grid.end()) continue;
                        for (auto w : it->second) {
                            const glm::dvec3 d = mesh.vertices[w] - p;
                            if (glm::dot(d, d) < tol2) ++c.duplicateVertices;
                        }
                    }
            grid[keyOf(ix, iy, iz)].push_back(v);
        }
    }
    if (selfIntersections) c.selfIntersections = detail::countSelfIntersections(soupOf(mesh));
    c.volume = meshVolume(mesh);
    return c;
}

SemanticSummary summarizeSemantics(const SculptResult& r) {
    SemanticSummary s;
    std::set<int> windows, doors;
    for (std::size_t f = 0; f < r.mesh.faces.size(); ++f) {
        const std::string& label = f < r.mesh.faceLabels.size() ? r.mesh.faceLabels[f] : std::string();
        if (r.mesh.faces[f].size() >= 3) s.area[label] += glm::length(newell(r.mesh.vertices, r.mesh.faces[f]));  // newell() is half the cross sum: the area
        if (f < r.origins.size() && r.origins[f].kind == FaceOrigin::Kind::OpeningBack) (label == kDoor ? doors : windows).insert(r.origins[f].element);
    }
    s.windows = windows.size();
    s.doors = doors.size();
    return s;
}

SculptResult sculpt(const Mesh& coarse, const std::vector<PlacedElement>& elements, const SculptOptions& options) {
    return sculpt(coarse, buildSculptBoxes(elements), options);
}

SculptResult sculpt(const Mesh& coarse, const std::vector<SculptBox>& boxes, const SculptOptions& options) {
    const auto tStart = Clock::now();
    validateCoarse(coarse);
    validateBoxes(boxes);
    if (!(options.margin >= 0.0) || !std::isfinite(options.margin)) throw InvalidArgumentError("sculpt: the margin must be a finite number >= 0");
    SculptResult result;
    SculptStats& st = result.stats;
    st.boxCount = boxes.size();

    auto t0 = Clock::now();
    const SourceTable sources = sourceTable(coarse.faces.size(), boxes);
    Plan pl = plan(boxes, sources, options.margin, options.staged);
    st.stageCount = pl.stages;
    st.operandCount = pl.operands.size();
    st.msPlan = msSince(t0);
    const std::string mode = pl.sequential ? "sequential: " + pl.whySequential : "staged";
    std::vector<std::uint32_t> coarseSource;
    const Mesh coarseTris = meshOf(soupOf(coarse, &coarseSource), coarse.origin);

    detail::TriSoup soup;
    detail::BooleanTimes times;
    // Labels the boolean's triangles (sources missing from the path are found geometrically), checks
    // the triangles (if asked) and merges coplanar faces of one label (if asked). The full check runs
    // on the boolean's own triangles (well shaped, so the self-intersection test is fast); the merge
    // only re-triangulates planar regions inside their outlines (and verifies their areas), so the
    // merged mesh gets the topological, planarity and duplicate checks and must keep the volume. A
    // merge that fails them is dropped. Returns false with `why` when the triangles are not a solid.
    const auto finish = [&](detail::TriSoup& s, std::string& why) {
        auto t1 = Clock::now();
        st.facesAttributedGeometrically = attributeSources(s, coarseTris, coarseSource, pl.operands, st.facesWithoutSource);
        Mesh raw = meshOf(s, coarse.origin);
        std::vector<FaceOrigin> rawOrigins(raw.faces.size());
        raw.faceLabels.resize(raw.faces.size());
        for (std::size_t f = 0; f < raw.faces.size(); ++f) {
            const auto& t = s.triangles[f];
            const glm::dvec3 n = glm::cross(s.points[t[1]] - s.points[t[0]], s.points[t[2]] - s.points[t[0]]);
            const double l = glm::length(n);
            raw.faceLabels[f] = labelOf(s.source[f], l > 0.0 ? n / l : n, coarse, sources, boxes, rawOrigins[f]);
        }
        st.msOutput += msSince(t1);
        t1 = Clock::now();
        MeshCheck chk;
        if (options.checkOutput) {
            chk = checkMesh(raw);
            st.msCheck += msSince(t1);
            if (!chk.solid()) {
                why = "the output fails the checks: " + chk.summary();
                return false;
            }
        }
        if (!options.mergeCoplanar) {
            result.mesh = std::move(raw);
            result.origins = std::move(rawOrigins);
            return true;
        }
        t1 = Clock::now();
        std::vector<std::size_t> from;
        Mesh out = mergeCoplanarTriangles(raw, 1e-3, 1e-7, &from);
        st.msOutput += msSince(t1);
        if (options.checkOutput) {
            t1 = Clock::now();
            const MeshCheck m = checkMesh(out, false);
            st.msCheck += msSince(t1);
            const bool same = std::abs(m.volume - chk.volume) <= 1e-9 * std::abs(chk.volume);
            if (!m.closed() || !m.manifold() || !m.oriented() || m.degenerateFaces > 0 || !m.planar() || !same) {
                st.note = "coplanar merge dropped (it gave: " + m.summary() + ")";
                result.mesh = std::move(raw);
                result.origins = std::move(rawOrigins);
                return true;
            }
        }
        result.origins.clear();
        for (auto f : from) result.origins.push_back(rawOrigins[f]);
        result.mesh = std::move(out);
        return true;
    };

    bool done = false;
    if (options.path != SculptOptions::Path::Nef) {
        std::string why;
        if (detail::corefineAll(coarseTris, coarseSource, pl.operands, soup, why, times, options.exactConstructions)) {
            done = finish(soup, why);
            if (!done) why = "corefinement: " + why;
        }
        if (done) {
            st.path = "corefinement (" + mode + ")";
        } else {
            st.fallbackReason = why;
            if (options.path == SculptOptions::Path::Corefinement) throw InvalidArgumentError("sculpt: " + why);
        }
    } else {
        st.fallbackReason = "the exact path was requested";
    }
    if (!done) {
        try {
            soup = detail::nefAll(coarseTris, pl.operands, times);
        } catch (const InvalidArgumentError& e) {
            throw InvalidArgumentError(std::string(e.what()) + (st.fallbackReason.empty() ? "" : "; the fast path refused: " + st.fallbackReason));
        } catch (const std::exception& e) {
            throw InvalidArgumentError("sculpt (exact path): " + std::string(e.what()) +
                                       (st.fallbackReason.empty() ? "" : "; the fast path refused: " + st.fallbackReason));
        }
        st.path = "nef (" + mode + ")";
        std::string why;
        // The exact result is the answer even when it is not a 2-manifold (boxes touching along an
        // edge make a non-manifold solid): keep it, say so.
        if (!finish(soup, why)) st.note += (st.note.empty() ? "" : "; ") + ("exact path: " + why);
    }
    st.msConvert = times.convert;
    st.msBoolean = times.boolean;
    st.msOutput += times.output;
    st.msTotal = msSince(tStart);
    return result;
}

}  // namespace fenestra::sculpt
