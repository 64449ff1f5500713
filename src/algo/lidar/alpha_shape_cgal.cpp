#include "algo/lidar/alpha_shape.h"

#include "model/error.h"

#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>

namespace fenestra::lidar {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vbi = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Vb = CGAL::Alpha_shape_vertex_base_2<K, Vbi>;
using Fb = CGAL::Alpha_shape_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;
using AlphaShape = CGAL::Alpha_shape_2<Dt>;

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
    AlphaShape shape(dt, alpha * alpha, AlphaShape::REGULARIZED);
    std::vector<char> mark(points.size(), 0);
    for (auto e = shape.alpha_shape_edges_begin(); e != shape.alpha_shape_edges_end(); ++e) {
        const auto face = e->first;
        const int i = e->second;
        mark[face->vertex(AlphaShape::cw(i))->info()] = 1;
        mark[face->vertex(AlphaShape::ccw(i))->info()] = 1;
    }
    for (std::uint32_t i = 0; i < mark.size(); ++i)
        if (mark[i]) out.push_back(i);
    return out;
}

}  // namespace fenestra::lidar
