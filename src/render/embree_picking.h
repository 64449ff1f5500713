#pragma once
// Picking of point clouds and meshes with Embree 3 (issue 4). No Embree type appears here.
//
// The scene holds point clouds as Embree sphere points (one sphere per point, radius from the
// cloud's local spacing) and meshes as triangles (polygon faces ear-clipped). Each Embree geometry
// is registered with an owner id (a scan layer id, a node id: whatever the caller uses) in a table
// geometry id -> owner, so a hit names the owner and the element (point index or face index in
// the source Mesh).
//
// Coordinates: Embree works in float, so everything is stored relative to one common origin (the
// scene origin, double precision; by default the origin of the first geometry added). Rays and
// results are in world coordinates (double): world = cloud.origin + position.
//
// Building: build() builds the BVH on the calling thread; buildAsync() on a background thread, with
// progress() going from 0 to 1 (an atomic the UI can poll every frame) and ready() true once done.
// Geometry must not be added while a build runs. pick() before ready() returns a miss.
//
// Errors: the constructor throws InvalidStateError when Embree cannot create a device; add*()
// throw InvalidStateError when called after a build started, InvalidArgumentError for an empty
// cloud or mesh.

#include "model/mesh.h"
#include "model/point_cloud.h"

#include <glm/glm.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fenestra::render {

/// A ray in world coordinates; `direction` is unit length, hits have t in [0, maxDistance].
struct PickRay {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};
    double maxDistance = 1e30;
};

/// What unprojecting a cursor needs. clip = viewProjection * (world - renderOrigin, 1); the viewport
/// is `width` x `height` framebuffer pixels, cursor origin top-left.
struct PickCamera {
    glm::dmat4 viewProjection{1.0};
    glm::dvec3 renderOrigin{0.0};
    double width = 1.0;
    double height = 1.0;
};

/// The ray through cursor pixel (px, py): unprojected at the near (NDC z = -1) and far (z = +1)
/// planes; origin at the near point, maxDistance the near-far distance.
PickRay rayThroughPixel(const PickCamera& camera, double px, double py);

/// A pick radius in framebuffer pixels: `logicalPixels` (what the user sets) times the display's
/// content scale (GLFW's glfwGetWindowContentScale), so picking feels the same on HiDPI screens.
inline double pickRadiusPixels(double logicalPixels, double contentScale) {
    return logicalPixels * (contentScale > 0.0 ? contentScale : 1.0);
}

enum class PickKind { None, Point, Face };

struct PickResult {
    bool hit = false;
    std::uint64_t owner = 0;      // the id given to addPoints/addMesh
    PickKind kind = PickKind::None;
    std::uint32_t element = 0;    // point index in the cloud, or face index in the Mesh
    glm::dvec3 position{0.0};     // world: the point itself for points, the hit point for faces
    double depth = 0.0;           // distance from the ray origin (the near plane) to the hit, metres
};

/// Whether element `element` of `owner` can be hit (hidden and deleted points cannot). Null: all.
using PickFilter = std::function<bool(std::uint64_t owner, PickKind kind, std::uint32_t element)>;

struct PickingOptions {
    int threads = 0;          // Embree worker threads; 0 = all cores
    bool fastBuild = true;    // RTC_BUILD_QUALITY_LOW: ~2x faster build, slightly slower rays
};

class PickingScene {
public:
    explicit PickingScene(PickingOptions options = {});
    ~PickingScene();
    PickingScene(const PickingScene&) = delete;
    PickingScene& operator=(const PickingScene&) = delete;

    /// Adds a cloud as spheres of `radius` metres (<= 0: half the median distance to the 4th
    /// nearest neighbour, estimated on a sample). Non-finite points are skipped. Returns the radius used.
    /// The cloud is kept alive by the scene (to report point positions).
    float addPoints(std::uint64_t owner, std::shared_ptr<const PointCloud> cloud, float radius = 0.0f);
    /// Adds a mesh; polygon faces are triangulated, hits report the polygon's index.
    void addMesh(std::uint64_t owner, std::shared_ptr<const Mesh> mesh);
    /// The common origin; set it before adding geometry (default: first geometry's origin).
    void setOrigin(const glm::dvec3& origin);
    glm::dvec3 origin() const;

    void build();
    void buildAsync();
    /// Blocks until a running asynchronous build is done.
    void wait();
    bool ready() const { return m_ready.load(); }
    /// 0 … 1 during a build.
    float progress() const { return m_progress.load(); }
    /// Seconds the last build took (0 before).
    double buildSeconds() const { return m_buildSeconds; }

    /// The nearest hit along `ray` accepted by `filter` (rejected hits are skipped and the ray goes on).
    PickResult pick(const PickRay& ray, const PickFilter& filter = {}) const;
    /// Picks at a cursor: the ray through the pixel; if it misses, rays on rings up to `radiusPixels`
    /// around it, and the nearest of their hits wins.
    PickResult pickAt(const PickCamera& camera, double px, double py, double radiusPixels,
                      const PickFilter& filter = {}) const;

private:
    void commitScene();
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::atomic<bool> m_ready{false};
    std::atomic<float> m_progress{0.0f};
    double m_buildSeconds = 0.0;
};

/// Triangulates a simple polygon (ear clipping in its best-fit plane; falls back to a fan when the
/// polygon is degenerate). Returns triangles as index triples into `face`'s positions 0 … n-1.
std::vector<std::uint32_t> triangulatePolygon(const std::vector<glm::dvec3>& polygon);

}  // namespace fenestra::render
