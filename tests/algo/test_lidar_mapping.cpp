// Local mapping (Peethambaran & Wang 2017, Sections 3 and 4.1) and the LiDAR actions: a displaced
// coarse model is pushed back onto the scan, ICP recovers a known shift, a lone scan gets a fitted
// box, and facade-split / facade-resplit are single undo steps.

#include "algo/algo_actions.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/lidar/plane_segmentation.h"
#include "algo/lidar/wall_mapping.h"
#include "algo/synth/ground_truth.h"
#include "model/error.h"
#include "model/project_file.h"
#include "model/session.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

using namespace fenestra;
using namespace fenestra::lidar;

namespace {

synth::SynthOutput scan(std::size_t points = 80000) {
    synth::BuildingSpec b;
    b.width = 24.0;
    b.depth = 12.0;
    b.floorHeights = {3.2, 3.2, 3.2, 3.2, 3.2};
    b.walls[0].grid = {6, 1.4, 1.8, 0.7, 0.25, {}, {}};
    synth::SynthSettings s;
    s.scan.targetPoints = points;
    s.scan.sigma = 0.02;
    s.occluders = synth::OccluderPreset::None;
    return synth::synthesize(b, s);
}

}  // namespace

TEST(LidarMapping, DisplacedModelIsRectifiedOntoTheScan) {
    const auto sc = scan();
    Mesh m = sc.coarse;
    // Pull the front wall (y = 0 in the building frame, faces 0) 0.6 m back into the building.
    for (auto& v : m.vertices)
        if (std::abs(v.y - sc.coarse.vertices[0].y) < 1e-9) v.y += 0.6;
    const PipelineResult r = runFacadeSplit(sc.scan.cloud, m, PipelineParams{});
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_EQ(r.walls[0].wall.face, 0);
    EXPECT_NEAR(std::abs(r.walls[0].wall.shift), 0.6, 0.03);
    EXPECT_EQ(r.walls[0].grid.floors.size(), 5u);
    // The rectified model's front face lies on the scan's wall again.
    double y = 0;
    for (auto vi : r.mapping.rectified.faces[0]) y += r.mapping.rectified.vertices[vi].y / 4.0;
    EXPECT_NEAR(y, sc.coarse.vertices[0].y, 0.03);
}

TEST(LidarMapping, IcpRecoversAShift) {
    const auto sc = scan(40000);
    PointCloud moved = sc.scan.cloud;
    // The street scanner sees the front wall and the ground only, so x (along the wall) is not
    // observable (corner points then drift it); the shift is across the wall and up.
    for (auto& p : moved.positions) p += glm::vec3(0.0f, -0.2f, 0.1f);
    const glm::dmat4 M = registerToMesh(moved, sc.coarse);
    const glm::dvec3 t(M[3]);
    EXPECT_NEAR(M[0][0], 1.0, 1e-4) << "no yaw";
    EXPECT_NEAR(t.y, 0.2, 0.05);
    EXPECT_NEAR(t.z, -0.1, 0.05);
    EXPECT_THROW(registerToMesh(PointCloud{}, sc.coarse), InvalidArgumentError);
}

TEST(LidarMapping, LoneScanGetsAFittedBox) {
    const auto sc = scan();
    const PipelineResult r = runFacadeSplit(sc.scan.cloud, std::nullopt, PipelineParams{});
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_TRUE(r.meshFromScan);
    EXPECT_NEAR(r.walls[0].wall.frame.normal.y, -1.0, 0.01) << "outward = towards the street";
    EXPECT_EQ(r.walls[0].grid.floors.size(), 5u);
    EXPECT_EQ(r.walls[0].grid.columnLines.size(), 5u);
}

TEST(LidarActions, FacadeSplitAndResplitAreSingleUndoSteps) {
    const auto sc = scan();
    const auto dir = std::filesystem::temp_directory_path() / "fenestra_lidar_actions_test";
    std::filesystem::create_directories(dir);
    Session s;
    ScanLayer layer;
    layer.id = s.document().scans().allocateId();
    layer.name = "scan.ply";
    layer.cloud = std::make_shared<PointCloud>(sc.scan.cloud);
    s.document().scans().add(layer);
    ScanLayer mesh;
    mesh.id = s.document().scans().allocateId();
    mesh.name = "coarse.obj";
    mesh.mesh = std::make_shared<Mesh>(sc.coarse);
    s.document().scans().add(mesh);
    s.setProjectPath((dir / "p.fenestra").string());
    const ActionRegistry reg = makeStandardActions();
    ActionArgs a;
    reg.run(s, "facade-split", a, 0.0);
    ASSERT_EQ(s.document().facades().size(), 1u);
    EXPECT_EQ(s.undoStack().size(), 1u);
    const NodeId root = s.document().facades()[0].root;
    EXPECT_EQ(s.document().tree().shape(root).children.size(), 5u);
    const std::string afterSplit = canonicalDump(s.document());
    // A much larger h merges floors: the re-split replaces the tree as one step, undo restores it.
    ActionArgs b;
    b.positional = {"0"};
    b.named = {{"h", "2.0"}, {"w", "3.0"}};
    reg.run(s, "facade-resplit", b, 1.0);
    EXPECT_EQ(s.undoStack().size(), 2u);
    const auto& kids = s.document().tree().shape(root).children;
    ASSERT_FALSE(kids.empty());
    EXPECT_LT(s.document().tree().shape(kids[0]).children.size(), 6u) << "w = 3 m closes the gaps between windows";
    s.undoStack().undo();
    EXPECT_EQ(canonicalDump(s.document()), afterSplit);
    s.undoStack().redo();
    s.undoStack().undo();
    EXPECT_EQ(canonicalDump(s.document()), afterSplit);
    std::filesystem::remove_all(dir);
}

// ---- plane segmentation: both methods against the scanner's labels --------------------------------

TEST(LidarSegmentation, BothMethodsRecoverTheLabelledWall) {
    const auto sc = scan();
    const PointCloud& c = sc.scan.cloud;
    const ScalarField* cls = c.scalar("class");
    const ScalarField* wall = c.scalar("wall");
    ASSERT_TRUE(cls && wall);
    std::vector<std::uint32_t> truth;
    for (std::uint32_t i = 0; i < c.size(); ++i)
        if (cls->values[i] == 0.0f && wall->values[i] == 0.0f) truth.push_back(i);
    // Wall 0 of the building frame: the plane y = 0, normal −y (the scanner is in front, y < 0).
    for (SegmentationMethod m : {SegmentationMethod::Ransac, SegmentationMethod::RegionGrowing}) {
        PlaneSegmentationParams p;
        p.method = m;
        const auto segs = detectVerticalPlanes(c, p);
        const SegmentationScore s = scoreSegmentation(c, segs, glm::dvec3(0, -1, 0), -glm::dot(glm::dvec3(0, -1, 0), -c.origin), truth);
        std::printf("[ lidar    ] %s: recall %.3f purity %.3f normal %.3f deg offset %.4f m\n", toString(m), s.assignedShare, s.purity, s.normalErrorDeg,
                    s.offsetError);
        EXPECT_EQ(s.segment, 0) << toString(m) << ": the wall is the largest segment";
        EXPECT_GT(s.assignedShare, 0.97) << toString(m);
        EXPECT_GT(s.purity, 0.95) << toString(m);
        EXPECT_LT(s.normalErrorDeg, 0.5) << toString(m);
        EXPECT_LT(s.offsetError, 0.02) << toString(m);
    }
    EXPECT_EQ(segmentationMethodFromString("region-growing"), SegmentationMethod::RegionGrowing);
    EXPECT_EQ(segmentationMethodFromString(toString(SegmentationMethod::Ransac)), SegmentationMethod::Ransac);
    EXPECT_THROW(segmentationMethodFromString("hough"), InvalidArgumentError);
    PlaneSegmentationParams bad;
    bad.method = SegmentationMethod::RegionGrowing;
    bad.growAngleDeg = 0;
    EXPECT_THROW(detectVerticalPlanes(c, bad), InvalidArgumentError);
    EXPECT_THROW(detectVerticalPlanes(PointCloud{}, bad), InvalidArgumentError);
}

TEST(LidarSegmentation, RegionGrowingPipelineFindsEveryFloor) {
    const auto sc = scan();
    PipelineParams p;
    p.segmentation.method = SegmentationMethod::RegionGrowing;
    const PipelineResult r = runFacadeSplit(sc.scan.cloud, sc.coarse, p);
    ASSERT_EQ(r.walls.size(), 1u);
    EXPECT_EQ(r.segmentation, SegmentationMethod::RegionGrowing);
    EXPECT_EQ(r.walls[0].grid.floors.size(), 5u);
    EXPECT_EQ(r.walls[0].grid.columnLines.size(), 5u);
}

// A large vertical plane that is no wall of the model (a parked car's side 5 m in front of the
// façade, a second plane of a wall already mapped) is skipped, and the next largest segment that
// lies on a model face is mapped instead. Before, the first k segments were mapped whatever they
// were, and injectivity forced the car onto a perpendicular face (a 0.1 m-wide "wall" in bench_enhance).
TEST(LidarMapping, ASegmentOnNoModelFaceIsSkipped) {
    // The model: the box [0, 10] × [0, 6] × [0, 5], CCW from outside.
    Mesh box;
    box.vertices = {{0, 0, 0}, {10, 0, 0}, {10, 6, 0}, {0, 6, 0}, {0, 0, 5}, {10, 0, 5}, {10, 6, 5}, {0, 6, 5}};
    box.faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    PointCloud cloud;
    std::vector<PlaneSegment> segments(3);
    auto add = [&](PlaneSegment& seg, glm::dvec3 n, double offset, auto point) {
        seg.normal = n;
        seg.offset = offset;
        seg.tolerance = 0.05;
        for (int i = 0; i < 40; ++i)
            for (int j = 0; j < 20; ++j) {
                seg.points.push_back(static_cast<std::uint32_t>(cloud.positions.size()));
                cloud.positions.push_back(glm::vec3(point(i / 39.0, j / 19.0)));
            }
    };
    add(segments[0], {0, -1, 0}, 0.0, [](double a, double b) { return glm::dvec3(10 * a, 0, 5 * b); });         // the front
    add(segments[1], {0, -1, 0}, -5.0, [](double a, double b) { return glm::dvec3(2 + 4 * a, -5, 1.5 * b); });  // a car side
    add(segments[2], {1, 0, 0}, -10.0, [](double a, double b) { return glm::dvec3(10, 6 * a, 5 * b); });        // the right wall
    MappingParams prm;
    prm.walls = 2;
    const MappingResult r = mapSegments(cloud, box, segments, prm);
    ASSERT_EQ(r.walls.size(), 2u);
    EXPECT_EQ(r.walls[0].segment, 0);
    EXPECT_EQ(r.walls[0].face, 2);
    EXPECT_EQ(r.walls[1].segment, 2) << "the car side must be skipped";
    EXPECT_EQ(r.walls[1].face, 3);
    EXPECT_NEAR(r.walls[1].frame.width, 6.0, 1e-9);
    prm.walls = 3;  // only two segments lie on the model: a clear refusal, not a strip of a wall
    EXPECT_THROW(mapSegments(cloud, box, segments, prm), InvalidArgumentError);
}
