#include "algo/city/footprint.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fenestra::city {
namespace {

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; drops collinear points so every hull edge has a proper outward normal.
std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> pts) {
    std::sort(pts.begin(), pts.end(), [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    std::vector<glm::dvec2> h(2 * pts.size());
    std::size_t k = 0;
    for (const auto& p : pts) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
        h[k++] = p;
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    h.resize(k - 1);
    return h;
}

double segmentDistance(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

}  // namespace

double BuildingFootprint::groundDistance(const glm::dvec2& p) const {
    bool inside = true;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const glm::dvec2& a = hull[i];
        const glm::dvec2& b = hull[(i + 1) % hull.size()];
        if (cross(a, b, p) < 0.0) inside = false;
        best = std::min(best, segmentDistance(p, a, b));
    }
    return inside ? 0.0 : best;
}

bool BuildingFootprint::contains(const glm::dvec3& w, double buffer) const {
    if (w.z < zMin - buffer || w.z > zMax + buffer) return false;
    if (w.x < boxMin.x - buffer || w.x > boxMax.x + buffer || w.y < boxMin.y - buffer || w.y > boxMax.y + buffer) return false;
    return groundDistance({w.x, w.y}) <= buffer;
}

BuildingFootprint footprintOf(const std::string& id, const Mesh& mesh) {
    BuildingFootprint f;
    f.id = id;
    std::vector<glm::dvec2> plan;
    plan.reserve(mesh.vertices.size());
    f.zMin = std::numeric_limits<double>::infinity();
    f.zMax = -std::numeric_limits<double>::infinity();
    for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
        const glm::dvec3 w = mesh.world(v);
        plan.emplace_back(w.x, w.y);
        f.zMin = std::min(f.zMin, w.z);
        f.zMax = std::max(f.zMax, w.z);
    }
    f.hull = convexHull(std::move(plan));
    if (f.hull.size() < 3) throw InvalidArgumentError("building " + id + ": its model has no footprint (fewer than 3 vertices off one line in plan)");
    f.boxMin = f.boxMax = f.hull.front();
    for (const auto& p : f.hull) {
        f.boxMin = glm::min(f.boxMin, p);
        f.boxMax = glm::max(f.boxMax, p);
    }
    return f;
}

FootprintIndex::FootprintIndex(std::vector<BuildingFootprint> footprints, double buffer, double cellSize)
    : m_footprints(std::move(footprints)), m_buffer(buffer), m_cell(cellSize) {
    if (!(buffer >= 0.0)) throw InvalidArgumentError("--buffer must be ≥ 0 metres");
    if (!(cellSize > 0.0)) throw InvalidArgumentError("footprint index: cell size must be > 0");
    if (m_footprints.empty()) return;
    glm::dvec2 lo = m_footprints.front().boxMin, hi = m_footprints.front().boxMax;
    for (const auto& f : m_footprints) {
        lo = glm::min(lo, f.boxMin);
        hi = glm::max(hi, f.boxMax);
    }
    m_min = lo - glm::dvec2(buffer);
    const glm::dvec2 extent = hi + glm::dvec2(buffer) - m_min;
    // A city tile of a few km at 8 m cells is ~10^5 cells; cap the grid so a model in odd units cannot
    // allocate without bound (cells only get coarser).
    m_cell = std::max(m_cell, std::max(extent.x, extent.y) / 4096.0);
    m_nx = std::max(1, static_cast<int>(std::ceil(extent.x / m_cell)));
    m_ny = std::max(1, static_cast<int>(std::ceil(extent.y / m_cell)));
    m_cells.resize(static_cast<std::size_t>(m_nx) * m_ny);
    for (std::uint32_t i = 0; i < m_footprints.size(); ++i) {
        const auto& f = m_footprints[i];
        const int x0 = std::clamp(static_cast<int>((f.boxMin.x - buffer - m_min.x) / m_cell), 0, m_nx - 1);
        const int x1 = std::clamp(static_cast<int>((f.boxMax.x + buffer - m_min.x) / m_cell), 0, m_nx - 1);
        const int y0 = std::clamp(static_cast<int>((f.boxMin.y - buffer - m_min.y) / m_cell), 0, m_ny - 1);
        const int y1 = std::clamp(static_cast<int>((f.boxMax.y + buffer - m_min.y) / m_cell), 0, m_ny - 1);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) m_cells[static_cast<std::size_t>(y) * m_nx + x].push_back(i);
    }
}

void FootprintIndex::buildingsAt(const glm::dvec3& w, std::vector<std::uint32_t>& out) const {
    if (m_cells.empty()) return;
    const double fx = (w.x - m_min.x) / m_cell, fy = (w.y - m_min.y) / m_cell;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < m_nx && fy < m_ny)) return;  // also drops NaN
    for (const std::uint32_t i : m_cells[static_cast<std::size_t>(fy) * m_nx + static_cast<std::size_t>(fx)])
        if (m_footprints[i].contains(w, m_buffer)) out.push_back(i);
}

bool FootprintIndex::overlapsBox(const glm::dvec3& lo, const glm::dvec3& hi) const {
    for (const auto& f : m_footprints) {
        if (hi.z < f.zMin - m_buffer || lo.z > f.zMax + m_buffer) continue;
        if (hi.x < f.boxMin.x - m_buffer || lo.x > f.boxMax.x + m_buffer) continue;
        if (hi.y < f.boxMin.y - m_buffer || lo.y > f.boxMax.y + m_buffer) continue;
        return true;
    }
    return false;
}

}  // namespace fenestra::city
