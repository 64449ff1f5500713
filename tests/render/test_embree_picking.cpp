// Embree picking on synthetic geometry with known answers: the nearest point wins, hidden points
// are skipped, triangles report their polygon face, the pick radius finds a point next to the cursor.
#include "render/embree_picking.h"

#include "model/error.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace fenestra::render {
namespace {

constexpr glm::dvec3 kGeoOrigin{512000.0, 5400000.0, 100.0};  // UTM-like: float alone would jitter

// A 101 x 101 grid at z = 0 (spacing 0.1 m, index = iy * 101 + ix) plus three points above it.
std::shared_ptr<PointCloud> gridWithPosts() {
    auto c = std::make_shared<PointCloud>();
    c->origin = kGeoOrigin;
    for (int iy = 0; iy <= 100; ++iy)
        for (int ix = 0; ix <= 100; ++ix) c->positions.emplace_back(ix * 0.1f, iy * 0.1f, 0.0f);
    c->positions.emplace_back(2.0f, 2.0f, 1.0f);  // 10201: above grid point (20, 20)
    c->positions.emplace_back(2.0f, 2.0f, 2.0f);  // 10202: above that again (nearest from above)
    c->positions.emplace_back(7.0f, 3.0f, 0.5f);  // 10203
    return c;
}

PickRay down(double x, double y) {
    PickRay r;
    r.origin = kGeoOrigin + glm::dvec3(x, y, 10.0);
    r.direction = {0.0, 0.0, -1.0};
    r.maxDistance = 100.0;
    return r;
}

TEST(EmbreePicking, NearestPointWinsAndHiddenPointsAreSkipped) {
    PickingScene scene(PickingOptions{1, true});
    const float radius = scene.addPoints(42, gridWithPosts());
    EXPECT_NEAR(radius, 0.5 * 0.1 * std::sqrt(2.0), 0.03);  // 4th neighbour of a grid point is diagonal
    scene.buildAsync();
    scene.wait();
    ASSERT_TRUE(scene.ready());
    EXPECT_FLOAT_EQ(scene.progress(), 1.0f);

    PickResult r = scene.pick(down(2.0, 2.0));
    ASSERT_TRUE(r.hit);
    EXPECT_EQ(r.owner, 42u);
    EXPECT_EQ(r.kind, PickKind::Point);
    EXPECT_EQ(r.element, 10202u);
    EXPECT_NEAR(r.position.x, kGeoOrigin.x + 2.0, 1e-6);
    EXPECT_NEAR(r.position.z, kGeoOrigin.z + 2.0, 1e-6);
    EXPECT_NEAR(r.depth, 8.0 - radius, 1e-3);

    // Hide the top post: the one below is next, then the grid point under both.
    std::vector<std::uint32_t> hidden{10202};
    auto filter = [&](std::uint64_t, PickKind, std::uint32_t e) {
        return std::find(hidden.begin(), hidden.end(), e) == hidden.end();
    };
    EXPECT_EQ(scene.pick(down(2.0, 2.0), filter).element, 10201u);
    hidden.push_back(10201);
    EXPECT_EQ(scene.pick(down(2.0, 2.0), filter).element, 20u * 101 + 20);

    // Plain grid points and a post elsewhere.
    EXPECT_EQ(scene.pick(down(3.0, 4.0)).element, 40u * 101 + 30);
    EXPECT_EQ(scene.pick(down(7.0, 3.0)).element, 10203u);
    // Outside the cloud: a miss.
    EXPECT_FALSE(scene.pick(down(20.0, 20.0)).hit);
}

TEST(EmbreePicking, TriangleHitReportsPolygonFace) {
    // A unit cube as 6 quads; the top face is face 5.
    auto m = std::make_shared<Mesh>();
    m->origin = kGeoOrigin + glm::dvec3(20.0, 0.0, 0.0);
    m->vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    m->faces = {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
    PickingScene scene(PickingOptions{1, true});
    scene.addPoints(1, gridWithPosts());
    scene.addMesh(7, m);
    scene.build();

    PickResult top = scene.pick(down(20.25, 0.75));
    ASSERT_TRUE(top.hit);
    EXPECT_EQ(top.owner, 7u);
    EXPECT_EQ(top.kind, PickKind::Face);
    EXPECT_EQ(top.element, 5u);
    EXPECT_NEAR(top.position.z, kGeoOrigin.z + 1.0, 1e-4);
    EXPECT_NEAR(top.depth, 9.0, 1e-4);

    // From the front (-y towards +y) the front face (1) is hit.
    PickRay r;
    r.origin = kGeoOrigin + glm::dvec3(20.5, -5.0, 0.5);
    r.direction = {0, 1, 0};
    PickResult front = scene.pick(r);
    ASSERT_TRUE(front.hit);
    EXPECT_EQ(front.element, 1u);
    EXPECT_NEAR(front.depth, 5.0, 1e-4);
}

TEST(EmbreePicking, CursorRayAndPickRadius) {
    auto c = std::make_shared<PointCloud>();
    c->origin = kGeoOrigin;
    c->positions = {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {1.0f, 1.0f, 0.0f}, {0.5f, 0.5f, 0.0f}};
    PickingScene scene(PickingOptions{1, true});
    scene.addPoints(3, c, 0.03f);  // 0.8 px on screen
    scene.build();

    // Camera 10 m above (0.5, 0.5), looking down, 200x200 px, 40 degree fov.
    const glm::dvec3 renderOrigin = kGeoOrigin;
    const glm::dmat4 view = glm::lookAt(glm::dvec3(0.5, 0.5, 10.0), glm::dvec3(0.5, 0.5, 0.0), glm::dvec3(0, 1, 0));
    const glm::dmat4 proj = glm::perspective(glm::radians(40.0), 1.0, 0.1, 100.0);
    PickCamera cam{proj * view, renderOrigin, 200.0, 200.0};

    const PickRay centre = rayThroughPixel(cam, 100.0, 100.0);
    EXPECT_NEAR(centre.direction.z, -1.0, 1e-9);
    EXPECT_NEAR(centre.origin.z - kGeoOrigin.z, 9.9, 1e-6);

    EXPECT_EQ(scene.pickAt(cam, 100.0, 100.0, 0.0).element, 4u);
    // Point 3 at (1, 1) projects right of and above the centre, 0.5 m each way; 1 m at 10 m with
    // this fov is 100 / tan(20deg) / 10 = 27.47 px. A cursor 3 px away misses without a radius,
    // hits with one.
    const double off = 0.5 * 100.0 / std::tan(glm::radians(20.0)) / 10.0;
    EXPECT_FALSE(scene.pickAt(cam, 100.0 + off + 3.0, 100.0 - off, 0.0).hit);
    const PickResult r = scene.pickAt(cam, 100.0 + off + 3.0, 100.0 - off, pickRadiusPixels(3.0, 2.0));
    ASSERT_TRUE(r.hit);
    EXPECT_EQ(r.element, 3u);
    EXPECT_DOUBLE_EQ(pickRadiusPixels(3.0, 2.0), 6.0);
}

TEST(EmbreePicking, TriangulatesNonConvexPolygon) {
    // An L-shape: a fan from vertex 0 would cover the notch.
    const std::vector<glm::dvec3> l = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    const auto tris = triangulatePolygon(l);
    ASSERT_EQ(tris.size(), 12u);
    double area = 0.0;
    for (std::size_t t = 0; t < tris.size(); t += 3)
        area += 0.5 * glm::length(glm::cross(l[tris[t + 1]] - l[tris[t]], l[tris[t + 2]] - l[tris[t]]));
    EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(EmbreePicking, RejectsEmptyInputAndLateAdds) {
    PickingScene scene(PickingOptions{1, true});
    EXPECT_THROW(scene.addPoints(1, std::make_shared<PointCloud>()), InvalidArgumentError);
    scene.addPoints(1, gridWithPosts());
    scene.build();
    EXPECT_THROW(scene.addPoints(2, gridWithPosts()), InvalidStateError);
}

}  // namespace
}  // namespace fenestra::render
