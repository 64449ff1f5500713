// The fast path of sculpt.h: CGAL corefinement (exact predicates, constructions rounded to double),
// and the self-intersection count of checkMesh. One of the two CGAL translation units of sculpting.
#include "algo/sculpt/sculpt_internal.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <chrono>
#include <exception>

namespace fenestra::sculpt::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <class Mesh3>
bool toSurfaceMesh(const Mesh& m, Mesh3& sm, std::string& why, const char* what) {
    using P = typename Mesh3::Point;
    std::vector<P> pts;
    pts.reserve(m.vertices.size());
    for (const auto& v : m.vertices) pts.emplace_back(v.x, v.y, v.z);
    std::vector<std::vector<std::size_t>> polys;
    polys.reserve(m.faces.size());
    for (const auto& f : m.faces) polys.emplace_back(f.begin(), f.end());
    if (!PMP::is_polygon_soup_a_polygon_mesh(polys)) {
        why = std::string(what) + " is not a 2-manifold polygon mesh";
        return false;
    }
    PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
    if (!PMP::triangulate_faces(sm)) {
        why = std::string(what) + ": a face could not be triangulated";
        return false;
    }
    return true;
}

// Face provenance through corefinement (the pattern of CGAL's corefinement_mesh_union_with_attributes
// example): every face of the model and of an operand has a "f:source" property; a face that
// corefinement splits hands its source to all its pieces, and a face copied from the operand into
// the output keeps the operand face's source. The model is the output (in-place boolean), so its
// faces that survive keep theirs without a copy. CGAL copies the visitor: the maps are handles and
// the face being split lives outside, so every copy acts on the same state.
template <class SM>
struct SourceVisitor : PMP::Corefinement::Default_visitor<SM> {
    using face_descriptor = typename SM::Face_index;
    using Map = typename SM::template Property_map<face_descriptor, std::uint32_t>;
    const SM* modelMesh = nullptr;
    Map modelMap, cutterMap;
    std::uint32_t* splitting = nullptr;

    Map mapOf(const SM& tm) const { return &tm == modelMesh ? modelMap : cutterMap; }
    void before_subface_creations(face_descriptor f, SM& tm) { *splitting = mapOf(tm)[f]; }
    void after_subface_created(face_descriptor f, SM& tm) { mapOf(tm)[f] = *splitting; }
    void after_face_copy(face_descriptor from, const SM& src, face_descriptor to, SM& dst) { mapOf(dst)[to] = mapOf(src)[from]; }
};

// The face property of a mesh just built from a triangle soup: polygon_soup_to_polygon_mesh adds
// the faces in soup order and triangulate_faces leaves triangles alone, so face i is triangle i.
template <class SM>
typename SM::template Property_map<typename SM::Face_index, std::uint32_t> sourceMap(SM& sm, const std::vector<std::uint32_t>& source) {
    auto map = sm.template add_property_map<typename SM::Face_index, std::uint32_t>("f:source", kNoSource).first;
    if (source.size() == sm.number_of_faces())
        for (auto f : sm.faces()) map[f] = source[f.idx()];
    return map;
}

template <class Kernel>
bool corefineWith(const Mesh& coarse, const std::vector<std::uint32_t>& coarseSource, const std::vector<Operand>& operands, TriSoup& out,
                  std::string& why, BooleanTimes& times) {
    using SM = CGAL::Surface_mesh<typename Kernel::Point_3>;
    auto t0 = std::chrono::steady_clock::now();
    SM model;
    if (!toSurfaceMesh(coarse, model, why, "the coarse mesh")) return false;
    std::uint32_t splitting = kNoSource;
    SourceVisitor<SM> visitor;
    visitor.splitting = &splitting;
    visitor.modelMesh = &model;
    visitor.modelMap = sourceMap(model, coarseSource);
    if (!CGAL::is_closed(model)) {
        why = "the coarse mesh is not closed";
        return false;
    }
    if (PMP::does_self_intersect(model)) {
        why = "the coarse mesh intersects itself";
        return false;
    }
    if (!PMP::does_bound_a_volume(model)) {
        why = "the coarse mesh does not bound a volume (orientation or nesting)";
        return false;
    }
    times.convert += msSince(t0);
    for (std::size_t i = 0; i < operands.size(); ++i) {
        const Operand& op = operands[i];
        t0 = std::chrono::steady_clock::now();
        SM cutter;
        if (!toSurfaceMesh(op.mesh, cutter, why, "a box operand")) return false;
        visitor.cutterMap = sourceMap(cutter, op.source);
        times.convert += msSince(t0);
        t0 = std::chrono::steady_clock::now();
        bool ok = false;
        try {
            const auto np = CGAL::parameters::throw_on_self_intersection(true).visitor(visitor);
            if (op.op == SculptOp::Difference)
                ok = PMP::corefine_and_compute_difference(model, cutter, model, np, CGAL::parameters::default_values(), CGAL::parameters::default_values());
            else
                ok = PMP::corefine_and_compute_union(model, cutter, model, np, CGAL::parameters::default_values(), CGAL::parameters::default_values());
        } catch (const std::exception& e) {
            why = "corefinement threw at operand " + std::to_string(i) + " (stage " + std::to_string(op.stage + 1) + "): " + e.what();
            return false;
        }
        times.boolean += msSince(t0);
        if (!ok) {
            why = "corefinement refused operand " + std::to_string(i) + " (stage " + std::to_string(op.stage + 1) +
                  "): the result would not be a 2-manifold";
            return false;
        }
    }
    t0 = std::chrono::steady_clock::now();
    out.points.clear();
    out.triangles.clear();
    out.source.clear();
    std::vector<std::uint32_t> index(model.number_of_vertices() + model.number_of_removed_vertices(), 0);
    for (auto v : model.vertices()) {
        index[v.idx()] = static_cast<std::uint32_t>(out.points.size());
        const auto& p = model.point(v);
        out.points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    for (auto f : model.faces()) {
        std::array<std::uint32_t, 3> tri{};
        int k = 0;
        for (auto v : CGAL::vertices_around_face(model.halfedge(f), model)) {
            if (k < 3) tri[static_cast<std::size_t>(k)] = index[v.idx()];
            ++k;
        }
        if (k != 3) {
            why = "corefinement produced a face with " + std::to_string(k) + " vertices";
            return false;
        }
        out.triangles.push_back(tri);
        out.source.push_back(visitor.modelMap[f]);
    }
    times.output += msSince(t0);
    return true;
}

}  // namespace

bool corefineAll(const Mesh& coarse, const std::vector<std::uint32_t>& coarseSource, const std::vector<Operand>& operands, TriSoup& out,
                 std::string& why, BooleanTimes& times, bool exactConstructions) {
    if (exactConstructions)
        return corefineWith<CGAL::Exact_predicates_exact_constructions_kernel>(coarse, coarseSource, operands, out, why, times);
    return corefineWith<K>(coarse, coarseSource, operands, out, why, times);
}

std::size_t countSelfIntersections(const TriSoup& soup) {
    if (soup.triangles.empty()) return 0;
    try {
        std::vector<K::Point_3> pts;
        pts.reserve(soup.points.size());
        for (const auto& p : soup.points) pts.emplace_back(p.x, p.y, p.z);
        std::vector<std::array<std::size_t, 3>> polys;
        polys.reserve(soup.triangles.size());
        for (const auto& t : soup.triangles) polys.push_back({t[0], t[1], t[2]});
        // Orienting a soup duplicates non-manifold vertices, so the result is a valid polygon mesh;
        // triangles touching there then count as intersecting, which they geometrically are.
        PMP::orient_polygon_soup(pts, polys);
        SM sm;
        PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
        std::vector<std::pair<SM::Face_index, SM::Face_index>> pairs;
        PMP::self_intersections(faces(sm), sm, std::back_inserter(pairs));
        return pairs.size();
    } catch (const std::exception&) {
        return soup.triangles.size();  // a soup CGAL cannot even examine is not a valid surface
    }
}

}  // namespace fenestra::sculpt::detail
