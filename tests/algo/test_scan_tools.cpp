// Scan-layer geometry with known answers: spacing of a grid, LOD prefixes cover the cloud,
// rectangle/lasso selection picks the right indices, plane fit and measurements.
#include "algo/scan_tools.h"

#include "model/error.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>

namespace fenestra {
namespace {

constexpr glm::dvec3 kOrigin{650000.0, 5800000.0, 30.0};

// 50 x 50 grid in the plane z = 0, spacing 0.2 m; index = iy * 50 + ix.
ScanLayer gridLayer() {
    auto c = std::make_shared<PointCloud>();
    c->origin = kOrigin;
    for (int iy = 0; iy < 50; ++iy)
        for (int ix = 0; ix < 50; ++ix) c->positions.emplace_back(ix * 0.2f, iy * 0.2f, 0.0f);
    ScanLayer l;
    l.id = 1;
    l.name = "grid";
    l.cloud = c;
    return l;
}

// Looking straight down at the grid centre from 20 m, 400 x 400 px, orthographic 12 m wide, so
// pixel = ((x - 4.9) / 12 + 0.5) * 400 across and y flipped.
ScreenProjection topDown() {
    ScreenProjection p;
    p.origin = kOrigin;
    const glm::dmat4 view = glm::lookAt(glm::dvec3(4.9, 4.9, 20.0), glm::dvec3(4.9, 4.9, 0.0), glm::dvec3(0, 1, 0));
    const glm::dmat4 proj = glm::ortho(-6.0, 6.0, -6.0, 6.0, 1.0, 50.0);
    p.viewProjection = proj * view;
    p.width = p.height = 400.0;
    return p;
}

glm::dvec2 pixelOf(double x, double y) { return {((x - 4.9) / 12.0 + 0.5) * 400.0, (0.5 - (y - 4.9) / 12.0) * 400.0}; }

TEST(ScanTools, SpacingOfGrid) {
    const ScanLayer l = gridLayer();
    EXPECT_NEAR(estimatePointSpacing(*l.cloud, 1, 500), 0.2, 1e-4);
    EXPECT_NEAR(estimatePointSpacing(*l.cloud, 4, 500), 0.2, 1e-4);  // 4 direct neighbours
    EXPECT_NEAR(estimatePointSpacing(*l.cloud, 6, 500), 0.2 * std::sqrt(2.0), 1e-4);
}

TEST(ScanTools, LodOrderIsAPermutationWhosePrefixesCoverTheCloud) {
    const ScanLayer l = gridLayer();
    const auto order = lodOrder(*l.cloud);
    ASSERT_EQ(order.size(), l.cloud->size());
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
    // The first 10% must touch every 2 m x 2 m block of the 10 m grid (25 blocks), which a
    // storage-order prefix (the first 5 rows) would not.
    std::set<int> blocks;
    for (std::size_t k = 0; k < order.size() / 10; ++k) {
        const glm::vec3 p = l.cloud->positions[order[k]];
        blocks.insert(int(p.x / 2.0f) * 5 + int(p.y / 2.0f));
    }
    EXPECT_EQ(blocks.size(), 25u);
}

TEST(ScanTools, RectangleAndLassoSelectTheRightIndices) {
    ScanLayer l = gridLayer();
    const ScreenProjection proj = topDown();
    glm::dvec2 px;
    ASSERT_TRUE(proj.project(kOrigin + glm::dvec3(1.0, 2.0, 0.0), px));
    EXPECT_NEAR(px.x, pixelOf(1.0, 2.0).x, 1e-6);
    EXPECT_NEAR(px.y, pixelOf(1.0, 2.0).y, 1e-6);

    // x in [0.9, 1.5], y in [1.9, 2.3] -> ix 5..7, iy 10..11 (corners given in reverse order).
    auto sel = selectPointsInRect(l, proj, pixelOf(1.5, 2.3), pixelOf(0.9, 1.9));
    std::sort(sel.begin(), sel.end());
    EXPECT_EQ(sel, (std::vector<std::uint32_t>{505, 506, 507, 555, 556, 557}));

    // Hidden points are not selected.
    l.ensureStates();
    l.pointStates[506] = kPointHidden;
    sel = selectPointsInRect(l, proj, pixelOf(1.5, 2.3), pixelOf(0.9, 1.9));
    EXPECT_EQ(sel.size(), 5u);

    // A triangle lasso with corners (0,0), (2.1,0), (0,2.1): points with ix + iy <= 10 (66 points).
    const std::vector<glm::dvec2> lasso{pixelOf(-0.05, -0.05), pixelOf(2.15, -0.05), pixelOf(-0.05, 2.15)};
    sel = selectPointsInLasso(l, proj, lasso);
    EXPECT_EQ(sel.size(), 66u);
    for (std::uint32_t i : sel) EXPECT_LE(i % 50 + i / 50, 10u) << i;
    EXPECT_TRUE(selectPointsInLasso(l, proj, {pixelOf(0, 0), pixelOf(1, 1)}).empty());

    // Crop box in world coordinates.
    const auto box = pointsInBox(l, kOrigin + glm::dvec3(-0.1, -0.1, -1.0), kOrigin + glm::dvec3(0.3, 0.1, 1.0));
    EXPECT_EQ(box, (std::vector<std::uint32_t>{0, 1}));
}

TEST(ScanTools, PlaneFitAndMeasurements) {
    // Points on the plane z = 0.5 x + 2 (through the georeferenced origin), with +-1 cm alternating offsets.
    std::vector<glm::dvec3> pts;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) {
            const double x = i, y = j, e = ((i + j) % 2 ? 0.01 : -0.01);
            pts.push_back(kOrigin + glm::dvec3(x, y, 0.5 * x + 2.0 + e));
        }
    const Plane plane = fitPlane(pts);
    const glm::dvec3 n = glm::normalize(glm::dvec3(-0.5, 0.0, 1.0));
    EXPECT_NEAR(std::abs(glm::dot(plane.normal, n)), 1.0, 1e-6);
    EXPECT_NEAR(plane.rms, 0.01 / std::sqrt(1.25), 1e-3);
    // A point 3 m above the plane along its normal.
    const glm::dvec3 q = kOrigin + glm::dvec3(4.0, 4.0, 4.0) + 3.0 * n;
    EXPECT_NEAR(std::abs(plane.signedDistance(q)), 3.0, 1e-4);
    EXPECT_THROW(fitPlane({pts[0], pts[1]}), InvalidArgumentError);
    EXPECT_THROW(fitPlane({kOrigin, kOrigin + glm::dvec3(1, 0, 0), kOrigin + glm::dvec3(2, 0, 0)}), InvalidArgumentError);

    const Measurement m = measure(kOrigin, kOrigin + glm::dvec3(3.0, 4.0, 12.0));
    EXPECT_DOUBLE_EQ(m.distance, 13.0);
    EXPECT_DOUBLE_EQ(m.horizontal, 5.0);
    EXPECT_DOUBLE_EQ(m.vertical, 12.0);

    ScanLayer l = gridLayer();
    auto c = std::make_shared<PointCloud>(*l.cloud);
    c->positions[10].z = -1.5f;  // the lowest point
    l.cloud = c;
    EXPECT_DOUBLE_EQ(lowestPointZ(l), kOrigin.z - 1.5);
    l.ensureStates();
    l.pointStates[10] = kPointDeleted;  // deleted points do not count
    EXPECT_DOUBLE_EQ(lowestPointZ(l), kOrigin.z);

    EXPECT_THROW(fitPlaneToSelection(l), InvalidStateError);
    for (std::uint32_t i : {0u, 1u, 50u, 51u}) l.pointStates[i] = kPointSelected;
    const Plane flat = fitPlaneToSelection(l);
    EXPECT_NEAR(std::abs(flat.normal.z), 1.0, 1e-9);
    EXPECT_NEAR(flat.point.z, kOrigin.z, 1e-9);
}

}  // namespace
}  // namespace fenestra
