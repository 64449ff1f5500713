#pragma once
// Which points of a city-wide scan belong to which building (the planning step of the city-scale
// runner, `fenestra-cli city plan`).
//
// A building's footprint is the convex hull of its model's vertices projected to the ground plane,
// with the model's height range; a point belongs to a building when it lies within `buffer` metres of
// the footprint (inside counts as distance 0) and between zMin − buffer and zMax + buffer. Façade
// points of a street scan lie on or just in front of the wall plane, so a few metres of buffer take
// them, the building's recesses and its balconies, and the neighbour's wall only where two buildings
// touch (then the point goes to both: each job maps only the walls of its own model).
// World coordinates, metres, z up. Non-convex footprints (L-shapes, courtyards) are covered by their
// hull: the buffer zone may take a few extra ground or tree points, which the mapping ignores.

#include "model/mesh.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fenestra::city {

struct BuildingFootprint {
    std::string id;
    std::vector<glm::dvec2> hull;  // convex hull in world x, y, counter-clockwise; ≥ 3 points
    double zMin = 0.0, zMax = 0.0;
    glm::dvec2 boxMin{0.0}, boxMax{0.0};  // bounding box of the hull

    /// Distance in the ground plane from p to the footprint (0 inside).
    double groundDistance(const glm::dvec2& p) const;
    bool contains(const glm::dvec3& world, double buffer) const;
};

/// The footprint of one building's model (world = mesh.origin + vertex). Throws InvalidArgumentError
/// naming `id` when the model has fewer than three vertices that are not collinear in plan.
BuildingFootprint footprintOf(const std::string& id, const Mesh& mesh);

/// A uniform grid over the buffered footprints, so that assigning millions of points costs a cell
/// lookup and a few hull tests per point instead of one test per building.
class FootprintIndex {
public:
    /// `cellSize` in metres (a street's buildings are 6–40 m wide: 8 m keeps the lists short).
    FootprintIndex(std::vector<BuildingFootprint> footprints, double buffer, double cellSize = 8.0);

    const std::vector<BuildingFootprint>& footprints() const { return m_footprints; }
    double buffer() const { return m_buffer; }

    /// Indices (into footprints()) of every building whose buffer zone holds `world`, appended to `out`.
    void buildingsAt(const glm::dvec3& world, std::vector<std::uint32_t>& out) const;

    /// Whether any buffer zone overlaps the axis-aligned box (a scan tile's bounds).
    bool overlapsBox(const glm::dvec3& lo, const glm::dvec3& hi) const;

private:
    std::vector<BuildingFootprint> m_footprints;
    double m_buffer;
    double m_cell;
    glm::dvec2 m_min{0.0};
    int m_nx = 0, m_ny = 0;
    std::vector<std::vector<std::uint32_t>> m_cells;  // m_nx · m_ny lists
};

}  // namespace fenestra::city
