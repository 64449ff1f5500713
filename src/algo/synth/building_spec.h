#pragma once
// The description of a known, detailed building that the synthetic scanner samples (issue 4).
//
// Frames (all metres, right-handed, z up):
// - Building frame ("local"): the building is the box [0, width] × [0, depth] × [0, height] with
//   the main façade (wall 0) in the plane y = 0 facing −y, i.e. towards the street. Occluders and
//   the scanner path are given in this frame, so a spec stays readable when the building is moved.
// - Scan frame: scan = origin + Rz(yawDeg) · local. The point cloud, the coarse mesh and the ground
//   truth are all in the scan frame.
// - Wall frame of wall i: p = wallOrigin + u·U + v·V + n·N with U along the wall (left to right as
//   seen from outside), V = +z, N the outward normal (U × V = N). n < 0 is inside the wall, so a
//   recess of depth d has its back face at n = −d. Walls: 0 front (y = 0), 1 right (x = width),
//   2 back (y = depth), 3 left (x = 0); wall origins are their bottom-left corners seen from outside.
//
// Openings are rectangles in wall coordinates (u, v = lower-left corner, metres). Window columns and
// floors are given either explicitly or by a `grid` that is expanded by expandedWalls().

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace fenestra::synth {

enum class GlassMode {
    Open,  // rays pass through the opening into the interior and are dropped (windows appear as holes)
    Pane,  // rays hit an opaque pane at the recess depth
};

struct Opening {
    double u = 0.0, v = 0.0;           // lower-left corner on the wall, metres
    double width = 0.0, height = 0.0;  // metres
    double depth = 0.2;                // recess behind the wall plane, metres (> 0)
    int floor = -1;                    // floor index it was generated for (−1: not from a grid)
    int column = -1;                   // grid column index (−1: not from a grid)
};

/// A balcony: a slab protruding from the wall plus a closed railing (parapet) panel at its front edge.
struct Balcony {
    double u = 0.0;                // left end on the wall, metres
    double v = 0.0;                // top of the slab (walking level), metres
    double width = 2.0;            // along the wall
    double depth = 1.2;            // protrusion from the wall plane
    double thickness = 0.2;        // slab thickness (the slab spans v − thickness … v)
    double railingHeight = 1.0;    // above the slab top; 0 = no railing
    double railingThickness = 0.06;
};

/// Regular window grid: `columns` equal tiles across the wall, one window centred in each tile on
/// every listed floor (all floors when `floors` is empty).
struct WindowGrid {
    int columns = 0;
    double windowWidth = 1.4, windowHeight = 1.8;
    double sill = 0.9;  // window bottom above the floor line
    double depth = 0.25;
    std::vector<int> floors;
    std::vector<int> skipColumns;  // tiles left blank (for doors, blank fields)
};

/// A part of the wall rectangle that is not wall (wall coordinates, lower-left corner, metres): the sky
/// beside a stepped gable, a set-back's missing upper storey. Rays pass through it and give no return;
/// grid windows overlapping it are not built (explicit openings must not overlap it).
struct Cutout {
    double u = 0.0, v = 0.0, width = 0.0, height = 0.0;
};

struct WallSpec {
    WindowGrid grid;  // columns == 0: no grid
    std::vector<Cutout> cutouts;  // the wall's outline: rectangle minus these
    std::vector<Opening> windows;
    std::vector<Opening> doors;  // doors are always opaque panels at their depth; v is normally 0
    std::vector<Balcony> balconies;
};

enum class OccluderShape { Sphere, Cylinder, Box };

/// In the building frame. Sphere: centre + radius. Cylinder: vertical, base centre + radius + height.
/// Box: axis-aligned min/max corners.
struct Occluder {
    OccluderShape shape = OccluderShape::Sphere;
    glm::dvec3 center{0.0};  // sphere centre, cylinder base centre
    double radius = 1.0;
    double height = 1.0;
    glm::dvec3 min{0.0}, max{0.0};  // box
    std::string kind;               // "tree", "car", … (informational)
};

enum class ScannerMode {
    Mobile,    // a profile scanner driven along the street: vertical profiles every `spacing` metres
    Stations,  // static stations every `stationSpacing` metres, each a regular azimuth × elevation grid
};

/// The street path is the line y = −distance at z = height, from x = −extend to x = width + extend.
struct ScannerSpec {
    ScannerMode mode = ScannerMode::Mobile;
    double distance = 10.0;
    double height = 2.2;
    double extend = 8.0;
    double stationSpacing = 8.0;     // Stations mode
    double rangeMax = 60.0;          // no return beyond this range
    double elevationMinDeg = -25.0;  // profile / station elevation field of view (0 = horizontal)
    double elevationMaxDeg = 85.0;
    double maxIncidenceDeg = 86.0;   // grazing rays beyond this incidence give no return
    /// Mobile: the profile plane turned about the vertical by this angle (positive: looking ahead
    /// towards +x). 0 = perpendicular to the street, which leaves the side walls unscanned.
    double profileYawDeg = 0.0;
    /// Mobile: two profilers, at +profileYawDeg and −profileYawDeg (as on many mapping vans), so both
    /// side walls are seen obliquely.
    bool crossedProfiles = false;
};

struct BuildingSpec {
    std::string name = "building";
    glm::dvec3 origin{0.0};  // scan-frame position of the building frame origin
    double yawDeg = 0.0;
    double width = 24.0;  // along the main façade (x)
    double depth = 12.0;  // y
    std::vector<double> floorHeights;  // bottom to top; the building height is their sum + parapet
    double parapet = 0.0;
    GlassMode glass = GlassMode::Open;
    WallSpec walls[4];
    std::vector<Occluder> occluders;
    ScannerSpec scanner;

    double height() const;
    double wallWidth(int wall) const { return (wall % 2 == 0) ? width : depth; }
    /// Floor lines: 0, cumulative floor heights … (size floorHeights.size() + 1), metres along v.
    std::vector<double> floorLines() const;
};

/// The default building: 24 × 12 m, a 4 m ground floor and four 3.2 m upper floors, 0.6 m parapet;
/// a 6-column front with shop windows, a door and balconies, windows on the sides and the back.
BuildingSpec defaultBuilding();

/// Issue 11's street cases. "tall-ground": 30 × 12 m, a windowless 6.6 m ground floor under five rows
/// of ten 1.3 × 1.8 m windows (3 m pitch). "gabled-shops": 24 × 10 m, a shop front of doors down to the
/// ground and shop windows, a two-storey house on the left (wall cut out above 7.2 m for u < 9 m), a
/// three-storey gable in the middle and a set-back on the right (cut out above 10.4 m for u > 15 m),
/// 1.2 × 1.6 m windows on a 3 m pitch wherever there is wall.
BuildingSpec tallGroundFloorBuilding();
BuildingSpec gabledShopsBuilding();
/// "default", "tall-ground" or "gabled-shops"; throws InvalidArgumentError naming the others.
BuildingSpec namedBuilding(const std::string& name);

/// The spec's walls with grids expanded into windows (grid windows first, then explicit ones).
/// Throws InvalidArgumentError when a grid does not fit its wall.
std::vector<WallSpec> expandedWalls(const BuildingSpec& spec);

/// Checks sizes, overlaps and that every opening lies inside its wall with a wall strip around it.
/// `source` (a file name, or "building spec") starts every message. Throws InvalidArgumentError.
void validate(const BuildingSpec& spec, const std::string& source = "building spec");

/// JSON form, documented in docs/synthetic_scanner.md. Missing fields take the defaults above
/// (a spec without "walls" gets no openings; without "floors" throws).
/// Throws IoError (unreadable file), ParseError (malformed JSON, wrong type: names file and field),
/// InvalidArgumentError (a value out of range: names file and field).
BuildingSpec loadBuildingSpec(const std::string& path);
BuildingSpec buildingSpecFromJson(const std::string& jsonText, const std::string& source);
std::string buildingSpecToJson(const BuildingSpec& spec);

const char* toString(GlassMode g);
const char* toString(ScannerMode m);
const char* toString(OccluderShape s);

}  // namespace fenestra::synth
