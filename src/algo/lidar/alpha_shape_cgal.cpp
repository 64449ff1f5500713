#include "algo/lidar/alpha_shape.h"

#include "model/error.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>

namespace fenestra::lidar {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vbi = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<char, K>;  // 1 = interior face of the alpha shape
using Tds = CGAL::Triangulation_data_structure_2<Vbi, Fbi>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;

}  // namespace

std::vector<std::uint32_t> alphaShapeBoundary(const std::vector<glm::dvec2>& points, double alpha) {
    if (!(alpha > 0.0) || !std::isfinite(alpha)) throw InvalidArgumentError("alpha shape: alpha must be a positive number of metres");
    std::vector<std::uint32_t> out;
    if (points.size() < 3) {
        for (std::uint32_t i = 0; i < points.size(); ++i) out.push_back(i);
        return out;
    }
    std::vector<std::pair<K::Point_2, std::uint32_t>> pts;
    pts.reserve(points.size());
    for (std::uint32_t i = 0; i < points.size(); ++i) pts.emplace_back(K::Point_2(points[i].x, points[i].y), i);
    // The range insertion sorts spatially (Hilbert order), which is what makes millions of points fast.
    Dt dt(pts.begin(), pts.end());
    // The regularized alpha shape read straight off the Delaunay triangulation, as CGAL's
    // Alpha_shape_2 (REGULARIZED) classifies it: a face is interior when its squared circumradius is
    // at most alpha², an infinite face is exterior, and a REGULAR edge has one interior and one
    // exterior face. Alpha_shape_2 gives the same edges but first sorts every face, edge and vertex
    // into alpha-spectrum maps (std::multimap): 30 s of the 35 s split of the 4.7 M-point "fig15"
    // high-rise (≈ 1 M thinned points, bench_lidar --fig15), against ≈ 1.8 s for the triangulation plus this pass.
    const double a2 = alpha * alpha;
    const K::Compute_squared_radius_2 squaredRadius = K().compute_squared_radius_2_object();
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
        f->info() = squaredRadius(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()) <= a2 ? 1 : 0;
    auto interior = [&](Dt::Face_handle f) { return !dt.is_infinite(f) && f->info() != 0; };
    std::vector<char> mark(points.size(), 0);
    for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
        const Dt::Face_handle f = e->first;
        const int i = e->second;
        if (interior(f) == interior(f->neighbor(i))) continue;
        mark[f->vertex(Dt::cw(i))->info()] = 1;
        mark[f->vertex(Dt::ccw(i))->info()] = 1;
    }
    for (std::uint32_t i = 0; i < mark.size(); ++i)
        if (mark[i]) out.push_back(i);
    return out;
}

}  // namespace fenestra::lidar
