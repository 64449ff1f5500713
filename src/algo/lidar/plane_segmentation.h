#pragma once
// Plane segmentation of a street-level scan into near-vertical planar segments (Peethambaran & Wang
// 2017, Section 4.1: the paper uses a Kernel Hough Transform; issue 5 allows an octree/region-growing
// method or CGAL's shape detection, chosen by measurement — docs/lidar_facade_split.md has the table).
//
// Two methods behind detectVerticalPlanes (wall_mapping.h), selected by PlaneSegmentationParams::method:
// - Ransac: sequential RANSAC for vertical planes on voxel centroids (wall_mapping.cpp).
// - RegionGrowing: region growing over the occupied cells of a voxel grid, normals from a local PCA
//   of the 3 × 3 × 3 neighbourhood, coplanar regions merged (this file).
// Both return PlaneSegment lists in the scan frame, largest first; see wall_mapping.h for the type.

#include "algo/lidar/wall_mapping.h"

#include <string>

namespace fenestra::lidar {

/// Region growing on a voxel grid (cell = params.voxel): each occupied cell holds the centroid of its
/// points; its normal and curvature (λmin / Σλ) come from the PCA of the centroids in its 3 × 3 × 3
/// neighbourhood. Cells with a near-vertical plane (normal within maxTiltDeg of horizontal, curvature
/// below growCurvature) are grown from the flattest seed over their 26 neighbours while the normal
/// stays within growAngleDeg of the region's and the centroid within growDistance of its vertical
/// least-squares plane. Regions with at least 30 cells become planes; regions on one plane (normals
/// within mergeAngleDeg, offsets within the band) are merged, because windows and occluders cut a wall
/// into pieces. A point belongs to a segment when its cell (or a neighbouring cell) does and it lies
/// within the segment's band (3 × robust σ of the cell residuals, clamped to 0.05 … 0.3 m, or
/// params.inlierTolerance). Throws InvalidArgumentError for an empty cloud or bad parameters.
std::vector<PlaneSegment> detectVerticalPlanesRegionGrowing(const PointCloud& cloud, const PlaneSegmentationParams& params);

/// "ransac" / "region-growing".
const char* toString(SegmentationMethod m);
/// Inverse of toString; throws InvalidArgumentError naming the text for anything else.
SegmentationMethod segmentationMethodFromString(const std::string& s);

/// How well one known wall plane was recovered (segmentation quality against a labelled truth).
struct SegmentationScore {
    int segment = -1;              // the segment holding most of the truth points (-1: none)
    double assignedShare = 0.0;    // share of the truth points in that segment (recall)
    double purity = 0.0;           // share of that segment's points that are truth points
    double normalErrorDeg = 0.0;   // angle between the segment's and the truth plane's normals
    double offsetError = 0.0;      // metres: |distance of the truth points' centroid to the segment plane|
};

/// Scores `segments` against one truth plane (unit normal n, offset d: n·p + d = 0, scan frame) whose
/// points are `truthPoints` (cloud indices); purity counts the segment's points that are among them.
SegmentationScore scoreSegmentation(const PointCloud& cloud, const std::vector<PlaneSegment>& segments, const glm::dvec3& truthNormal,
                                    double truthOffset, const std::vector<std::uint32_t>& truthPoints);

}  // namespace fenestra::lidar
