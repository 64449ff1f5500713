#pragma once
// The analytic scene the synthetic scanner casts rays into: the building box with recessed
// openings, balconies, the ground plane z = 0 and the occluders, all axis-aligned in the building
// frame (see building_spec.h). Rays are cast in the building frame; WallFrame maps to the scan frame.

#include "algo/synth/building_spec.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace fenestra::synth {

/// Per-point class written to the cloud's "class" scalar.
enum class SurfaceClass : std::uint8_t {
    Wall = 0,      // the wall plane outside openings
    Window = 1,    // pane (GlassMode::Pane) or reveal (side faces of the recess) of a window
    Door = 2,      // door panel or door reveal
    Balcony = 3,   // slab or railing
    Ground = 4,    // the plane z = 0
    Occluder = 5,  // trees, cars
    Roof = 6,      // the top face of the building box
};
const char* toString(SurfaceClass c);

/// Wall i's frame (see building_spec.h), in whichever frame it was built for.
struct WallFrame {
    glm::dvec3 origin{0.0};
    glm::dvec3 u{1, 0, 0}, v{0, 0, 1}, normal{0, -1, 0};
    double width = 0.0, height = 0.0;

    glm::dvec3 toFrame(double wu, double wv, double wn = 0.0) const { return origin + u * wu + v * wv + normal * wn; }
    /// (u, v, n) coordinates of a point, n > 0 outside the wall.
    glm::dvec3 toWall(const glm::dvec3& p) const {
        const glm::dvec3 d = p - origin;
        return {glm::dot(d, u), glm::dot(d, v), glm::dot(d, normal)};
    }
};

/// Rigid transform between the building frame and the scan frame: scan = origin + R(yaw) · local.
struct BuildingPlacement {
    glm::dvec3 origin{0.0};
    double cosYaw = 1.0, sinYaw = 0.0;
    explicit BuildingPlacement(const BuildingSpec& spec);
    glm::dvec3 rotate(const glm::dvec3& l) const { return {cosYaw * l.x - sinYaw * l.y, sinYaw * l.x + cosYaw * l.y, l.z}; }
    glm::dvec3 rotateBack(const glm::dvec3& s) const { return {cosYaw * s.x + sinYaw * s.y, -sinYaw * s.x + cosYaw * s.y, s.z}; }
    glm::dvec3 toScan(const glm::dvec3& local) const { return origin + rotate(local); }
    glm::dvec3 toLocal(const glm::dvec3& scan) const { return rotateBack(scan - origin); }
};

/// Wall `wall` (0..3) in the building frame.
WallFrame localWallFrame(const BuildingSpec& spec, int wall);
/// Wall `wall` in the scan frame.
WallFrame scanWallFrame(const BuildingSpec& spec, int wall);

struct RayHit {
    double t = 0.0;  // ray parameter; the direction is unit length, so t is the range in metres
    SurfaceClass cls = SurfaceClass::Wall;
    int wall = -1;     // wall index for wall/window/door/balcony/roof(−1)/ground(−1)/occluder(−1)
    int element = -1;  // index into the wall's windows / doors / balconies, or the occluder index
    glm::dvec3 normal{0.0};  // unit surface normal facing the ray origin (building frame)
};

class SynthScene {
public:
    /// Throws InvalidArgumentError for an invalid spec (see validate()).
    SynthScene(const BuildingSpec& spec, GlassMode glass);

    /// First surface hit by the ray o + t·d, 0 < t <= tMax, d unit length, building frame. Returns
    /// false when nothing is hit or the ray passes through an open window into the interior.
    bool cast(const glm::dvec3& o, const glm::dvec3& d, double tMax, RayHit& hit) const;

    /// True when an occluder intersects the open segment a → b (building frame).
    bool occludersBlock(const glm::dvec3& a, const glm::dvec3& b) const;

    const BuildingSpec& spec() const { return m_spec; }
    const std::vector<WallSpec>& walls() const { return m_walls; }
    GlassMode glass() const { return m_glass; }

private:
    struct Box {
        glm::dvec3 lo, hi;
    };
    struct Recess {
        double u0, u1, v0, v1;
        Box box;        // the carved volume, building frame
        int depthAxis;  // the axis of the wall normal
        SurfaceClass cls;
        int element;
        bool pane;  // back face is opaque
    };
    struct WallCells {
        double cellSize = 1.0;
        int cols = 0, rows = 0;
        std::vector<std::uint32_t> start;  // CSR: recesses of cell c are index[start[c] .. start[c+1])
        std::vector<std::uint32_t> index;
    };
    struct BalconyBox {
        Box box;
        int element;
    };

    bool castOccluders(const glm::dvec3& o, const glm::dvec3& d, double tMax, RayHit& hit) const;
    bool castBuilding(const glm::dvec3& o, const glm::dvec3& d, double tMax, RayHit& hit, bool& dropped) const;
    const Recess* findRecess(int wall, double u, double v) const;

    BuildingSpec m_spec;
    GlassMode m_glass;
    std::vector<WallSpec> m_walls;
    double m_height = 0.0;
    Box m_building;
    std::vector<Recess> m_recesses[4];
    WallCells m_cells[4];
    std::vector<BalconyBox> m_balconies[4];
    Box m_balconyBounds[4];
    WallFrame m_frames[4];
};

}  // namespace fenestra::synth
