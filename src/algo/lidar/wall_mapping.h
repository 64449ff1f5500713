#pragma once
// Local mapping of a street-level scan onto a coarse building model (Peethambaran & Wang 2017,
// Sections 3 and 4.1): vertical plane segments of the scan, their injective mapping to the vertical
// faces of the model, model rectification (push/pull of the mapped faces onto the segment planes,
// height extrusion), removal of points inside the model, and the 2-D wall frame of each segment.
//
// Coordinates: the scan's own (PointCloud::positions, i.e. relative to cloud.origin) unless a name
// says "world". The mesh is brought into the scan frame by the difference of the two origins.
// Up is +Z for both (the paper's pre-processing; readMesh / readPointCloud keep the file's axes).

#include "model/mesh.h"
#include "model/point_cloud.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace fenestra::lidar {

/// A near-vertical planar segment: points with |n·p + d| <= tolerance that form the plane's support.
struct PlaneSegment {
    glm::dvec3 normal{1.0, 0.0, 0.0};  // unit, horizontal component dominant; sign arbitrary
    double offset = 0.0;               // plane: dot(normal, p) + offset = 0 (scan frame)
    double tolerance = 0.0;            // metres, inlier band half-width used for this segment
    std::vector<std::uint32_t> points;  // indices into the cloud
};

/// Which plane segmentation detectVerticalPlanes runs (plane_segmentation.h; the default was chosen by
/// the measurements in docs/lidar_facade_split.md).
enum class SegmentationMethod { Ransac, RegionGrowing };

struct PlaneSegmentationParams {
    SegmentationMethod method = SegmentationMethod::Ransac;
    double voxel = 0.10;             // metres: both methods run on one representative per voxel
    double maxTiltDeg = 10.0;        // a plane counts as vertical when its normal is within this of horizontal
    double inlierTolerance = 0.0;    // metres; 0 = estimated from the residuals (3 × robust sigma, ≥ 0.05)
    int iterations = 400;            // RANSAC hypotheses per plane
    int maxPlanes = 8;               // segments extracted (the k largest are then used)
    std::uint64_t seed = 1;
    // Region growing only (plane_segmentation.h):
    double growAngleDeg = 20.0;      // a neighbour joins when its normal is within this of the region's
    double growDistance = 0.0;       // metres from the region plane; 0 = 1.5 × voxel
    double growCurvature = 0.2;      // cells with a larger PCA curvature (λmin / Σλ) are not planar
    double mergeAngleDeg = 3.0;      // regions this parallel and within the band are one plane
};

/// Near-vertical plane segments by params.method. Ransac: sequential RANSAC for vertical planes on a
/// voxel-thinned copy of the cloud (a vertical plane is fixed by two points, so a hypothesis is two
/// samples), each plane refined by a least-squares fit of its inliers, then all original points within
/// the inlier band collected. RegionGrowing: detectVerticalPlanesRegionGrowing (plane_segmentation.h).
/// Segments are returned largest first. Throws InvalidArgumentError for an empty cloud or bad parameters.
std::vector<PlaneSegment> detectVerticalPlanes(const PointCloud& cloud, const PlaneSegmentationParams& params = {});

/// The 2-D frame of one wall: p = origin + x·u + y·v + depth·normal (scan frame), u horizontal along
/// the wall, v = +Z, normal outward (towards the scanner), u × v = normal. x ∈ [0, width],
/// y ∈ [0, height] is the mapped face's rectangle after rectification.
struct WallFrame2D {
    glm::dvec3 origin{0.0};
    glm::dvec3 u{1.0, 0.0, 0.0};
    glm::dvec3 v{0.0, 0.0, 1.0};
    glm::dvec3 normal{0.0, -1.0, 0.0};
    double width = 0.0;
    double height = 0.0;
    glm::dvec2 project(const glm::dvec3& p) const { return {glm::dot(p - origin, u), glm::dot(p - origin, v)}; }
    double depthOf(const glm::dvec3& p) const { return glm::dot(p - origin, normal); }
    glm::dvec3 unproject(double x, double y) const { return origin + x * u + y * v; }
};

/// One mapped wall: the paper's map entry Z_i = (face, 2-D segment, frame P_i).
struct MappedWall {
    int face = -1;               // index into MappingResult::rectified.faces
    int segment = -1;            // index into the segments given to mapSegments
    double misalignment = 0.0;   // normal deviation (radians) + proximity (metres)
    double shift = 0.0;          // metres the face was pushed (+, outward) or pulled (−) by rectification
    double raised = 0.0;         // metres the model's top was raised to the segment's top (height extrusion)
    WallFrame2D frame;
    std::vector<glm::dvec2> points;  // 2-D wall points (x, y) after inside-model and outlier removal
    std::vector<std::uint32_t> pointIndices;  // the cloud index of each 2-D point
};

struct MappingParams {
    int walls = 1;                  // k: how many of the largest segments are mapped
    // Rectification always moves a mapped face exactly onto its segment plane (push/pull) — the
    // paper's 0.2 m threshold only decides whether to bother, and the frame must lie on the plane.
    double insideTolerance = 0.0;   // metres behind the wall plane still kept; 0 = the segment's tolerance
    double polygonMargin = 0.1;     // metres: point-in-polygon test against the face grown by this
    /// A segment may only be mapped to a face within this normal deviation and whose plane its points
    /// come this close to (5th percentile). A segment with no such face is not a wall of the model
    /// (a car side, a second plane of a wall already mapped) and the next largest is taken instead.
    double maxDeviationDeg = 25.0;
    double maxDistance = 3.0;
};

struct MappingResult {
    Mesh rectified;  // the model after rectification, in the scan frame (origin = cloud.origin)
    std::vector<MappedWall> walls;  // in segment order (largest first)
};

/// Maps the k largest segments that match a vertical face of `mesh` (see MappingParams) injectively
/// onto those faces (largest segment first, each to its least misaligned free face), rectifies, drops points inside the model and converts each wall to
/// 2-D. Throws InvalidArgumentError when the mesh has fewer vertical faces than k or fewer than k
/// segments were found.
MappingResult mapSegments(const PointCloud& cloud, const Mesh& mesh, const std::vector<PlaneSegment>& segments,
                          const MappingParams& params);

/// The stand-in model when no mesh is given: a closed box whose vertical faces lie on the largest
/// segment's plane and (if present) the largest segments orthogonal to it, extended over the
/// bounding box of the segment points in the other directions; bottom and top from the points' z
/// range. Scan frame, origin = cloud.origin. Throws InvalidArgumentError without segments.
Mesh boxFromSegments(const PointCloud& cloud, const std::vector<PlaneSegment>& segments);

/// The 2-D points of a wall known only by its frame (a façade's WallFrame, e.g. for a re-split): points
/// of `cloud` whose projection lies in [0, width] × [0, height] and whose depth lies in the band
/// around the plane (3 × the robust sigma of the depths within 0.5 m, clamped to 0.05 … 0.3 m;
/// points behind it are inside the model). `frame` in the scan frame. Hidden points: pass a filtered
/// cloud. Returns the indices too when `indices` is given.
std::vector<glm::dvec2> wallPointsFromFrame(const PointCloud& cloud, const WallFrame2D& frame, std::vector<std::uint32_t>* indices = nullptr);

/// Point-to-plane ICP of the scan against the faces of `mesh` (the paper's pre-registration, Section
/// 3): returns the rigid translation + rotation about Z (yaw only: both are already up = Z) that
/// moves the scan onto the model, as a 4×4 matrix for scan-frame positions. Uses at most
/// `maxPoints` points, points farther than `maxDistance` metres from every face are ignored.
/// Throws InvalidArgumentError for an empty cloud or mesh.
glm::dmat4 registerToMesh(const PointCloud& cloud, const Mesh& mesh, int iterations = 20, double maxDistance = 1.0,
                          std::size_t maxPoints = 50000);

}  // namespace fenestra::lidar
