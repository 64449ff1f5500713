// The exact path of sculpt.h: Nef_polyhedron_3 over an exact kernel, as in the paper (Section 4.4).
// One of the two CGAL translation units of sculpting.
#include "algo/sculpt/sculpt_internal.h"

#include "model/error.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <chrono>
#include <exception>

namespace fenestra::sculpt::detail {
namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using ESM = CGAL::Surface_mesh<EK::Point_3>;
using Nef = CGAL::Nef_polyhedron_3<EK>;
namespace PMP = CGAL::Polygon_mesh_processing;

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Fan triangles of each polygon: a Nef facet must be exactly planar, and polygons whose double
// vertices are only nearly coplanar (a rotated wall) are not. Fans suit the convex and
// near-convex faces of coarse models and prisms; a non-convex cap would need ear clipping (TODO
// when non-convex templates appear: sculpt.cpp passes triangulated operands already).
void soupOf(const Mesh& m, std::vector<EK::Point_3>& pts, std::vector<std::vector<std::size_t>>& polys) {
    pts.clear();
    polys.clear();
    pts.reserve(m.vertices.size());
    for (const auto& v : m.vertices) pts.emplace_back(v.x, v.y, v.z);
    for (const auto& f : m.faces)
        for (std::size_t i = 1; i + 1 < f.size(); ++i) polys.push_back({f[0], f[i], f[i + 1]});
}

// Nef_polyhedron_3's constructor assumes a closed 2-manifold that bounds a volume; given a surface
// that intersects itself (two copies of one triangle, faces crossing) it builds an inconsistent
// structure on which the next boolean crashes or never ends (found on 3D BAG buildings). So such a
// surface is refused here, by name, before CGAL sees it.
Nef closedNef(ESM& sm, const std::string& what, bool checkSelfIntersections) {
    if (!CGAL::is_closed(sm)) throw InvalidArgumentError("sculpt (exact path): " + what + " is not closed");
    if (checkSelfIntersections && PMP::does_self_intersect(sm))
        throw InvalidArgumentError("sculpt (exact path): " + what + " intersects itself (not the boundary of a solid)");
    if (!PMP::is_outward_oriented(sm)) PMP::reverse_face_orientations(sm);
    return Nef(sm);
}

}  // namespace

TriSoup nefAll(const Mesh& coarse, const std::vector<Operand>& operands, BooleanTimes& times) {
    auto t0 = std::chrono::steady_clock::now();
    std::vector<EK::Point_3> pts;
    std::vector<std::vector<std::size_t>> polys;
    soupOf(coarse, pts, polys);
    // A coarse model may be several blocks that touch or overlap (one mesh would not be a
    // 2-manifold): orient the soup (duplicating non-manifold vertices), split it into components,
    // and unite their Nef polyhedra.
    PMP::orient_polygon_soup(pts, polys);
    ESM all;
    PMP::polygon_soup_to_polygon_mesh(pts, polys, all);
    std::vector<ESM> parts;
    PMP::split_connected_components(all, parts);
    if (parts.empty()) throw InvalidArgumentError("sculpt (exact path): the coarse mesh has no faces");
    Nef model;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        Nef part = closedNef(parts[i], "component " + std::to_string(i) + " of the coarse mesh", true);
        model = i == 0 ? part : model + part;
    }
    times.convert += msSince(t0);
    for (const Operand& op : operands) {
        t0 = std::chrono::steady_clock::now();
        soupOf(op.mesh, pts, polys);
        ESM sm;
        PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
        Nef cutter = closedNef(sm, "a box operand", false);  // our own prisms, disjoint by construction
        times.convert += msSince(t0);
        t0 = std::chrono::steady_clock::now();
        if (op.op == SculptOp::Difference)
            model -= cutter;
        else
            model += cutter;
        times.boolean += msSince(t0);
    }
    t0 = std::chrono::steady_clock::now();
    ESM result;
    CGAL::convert_nef_polyhedron_to_polygon_mesh(model, result, true);
    TriSoup out;
    std::vector<std::uint32_t> index(result.number_of_vertices() + result.number_of_removed_vertices(), 0);
    for (auto v : result.vertices()) {
        index[v.idx()] = static_cast<std::uint32_t>(out.points.size());
        const auto& p = result.point(v);
        out.points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    for (auto f : result.faces()) {
        std::vector<std::uint32_t> poly;
        for (auto v : CGAL::vertices_around_face(result.halfedge(f), result)) poly.push_back(index[v.idx()]);
        for (std::size_t i = 1; i + 1 < poly.size(); ++i) out.triangles.push_back({poly[0], poly[i], poly[i + 1]});
    }
    times.output += msSince(t0);
    return out;
}

}  // namespace fenestra::sculpt::detail
