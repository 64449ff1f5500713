#include "render/embree_picking.h"

#include "algo/scan_tools.h"
#include "model/error.h"

#include <embree3/rtcore.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

namespace fenestra::render {

namespace {

bool finite(const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

PickRay rayThroughPixel(const PickCamera& camera, double px, double py) {
    const glm::dmat4 inv = glm::inverse(camera.viewProjection);
    const double x = px / camera.width * 2.0 - 1.0;
    const double y = 1.0 - py / camera.height * 2.0;
    glm::dvec4 n = inv * glm::dvec4(x, y, -1.0, 1.0);
    glm::dvec4 f = inv * glm::dvec4(x, y, 1.0, 1.0);
    const glm::dvec3 nearP = glm::dvec3(n) / n.w, farP = glm::dvec3(f) / f.w;
    PickRay ray;
    ray.origin = nearP + camera.renderOrigin;
    const glm::dvec3 d = farP - nearP;
    ray.maxDistance = glm::length(d);
    ray.direction = ray.maxDistance > 0.0 ? d / ray.maxDistance : glm::dvec3(0.0, 0.0, -1.0);
    return ray;
}


namespace {

struct SceneGeometry {
    std::uint64_t owner = 0;
    PickKind kind = PickKind::None;
    std::shared_ptr<const PointCloud> cloud;
    std::shared_ptr<const Mesh> mesh;
    std::vector<std::uint32_t> triangleFace;  // triangle -> polygon face
    // Points: sphere centres (relative to the scene origin) in Morton order, their cloud indices,
    // and cluster c = [clusterStart[c], clusterStart[c + 1]).
    float radius = 0.0f;
    std::vector<glm::vec3> centers;
    std::vector<std::uint32_t> pointIndex;
    std::vector<std::uint32_t> clusterStart;
};

}  // namespace

struct PickingScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    glm::dvec3 origin{0.0};
    bool originSet = false;
    // index = Embree geometry id (attached in order); stable addresses (Embree user data)
    std::vector<std::unique_ptr<SceneGeometry>> geometries;
    std::thread worker;
    bool building = false;

    ~Impl() {
        if (worker.joinable()) worker.join();
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

PickingScene::PickingScene(PickingOptions options) : m_impl(std::make_unique<Impl>()) {
    const std::string config = options.threads > 0 ? "threads=" + std::to_string(options.threads) : std::string();
    m_impl->device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!m_impl->device)
        throw InvalidStateError("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    m_impl->scene = rtcNewScene(m_impl->device);
    rtcSetSceneBuildQuality(m_impl->scene, options.fastBuild ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
}

PickingScene::~PickingScene() = default;

void PickingScene::setOrigin(const glm::dvec3& origin) {
    if (!m_impl->geometries.empty()) throw InvalidStateError("picking scene: the origin must be set before adding geometry");
    m_impl->origin = origin;
    m_impl->originSet = true;
}

glm::dvec3 PickingScene::origin() const { return m_impl->origin; }

namespace {

constexpr std::uint32_t kClusterSize = 16;

void buildClusters(const PointCloud& cloud, const glm::vec3& shift, SceneGeometry& geo) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (const glm::vec3& p : cloud.positions)
        if (finite(p)) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-6f});
    const float scale = 1023.0f / extent;
    std::vector<std::uint64_t> keys;
    keys.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const glm::vec3& p = cloud.positions[i];
        if (!finite(p)) continue;  // never hit
        const glm::uvec3 q((p - lo) * scale);
        const std::uint64_t code = mortonSpread3(q.x) | mortonSpread3(q.y) << 1 | mortonSpread3(q.z) << 2;
        keys.push_back(code << 32 | i);
    }
    radixSortByHigh32(keys);
    geo.centers.resize(keys.size());
    geo.pointIndex.resize(keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) {
        const auto i = static_cast<std::uint32_t>(keys[k] & 0xFFFFFFFFu);
        geo.pointIndex[k] = i;
        geo.centers[k] = cloud.positions[i] + shift;
    }
    for (std::size_t k = 0; k < keys.size(); k += kClusterSize) geo.clusterStart.push_back(static_cast<std::uint32_t>(k));
    geo.clusterStart.push_back(static_cast<std::uint32_t>(keys.size()));
}

void clusterBounds(const struct RTCBoundsFunctionArguments* args) {
    const auto& geo = *static_cast<const SceneGeometry*>(args->geometryUserPtr);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (std::uint32_t k = geo.clusterStart[args->primID]; k < geo.clusterStart[args->primID + 1]; ++k) {
        lo = glm::min(lo, geo.centers[k]);
        hi = glm::max(hi, geo.centers[k]);
    }
    RTCBounds* b = args->bounds_o;
    b->lower_x = lo.x - geo.radius;
    b->lower_y = lo.y - geo.radius;
    b->lower_z = lo.z - geo.radius;
    b->upper_x = hi.x + geo.radius;
    b->upper_y = hi.y + geo.radius;
    b->upper_z = hi.z + geo.radius;
}

// Nearest entry t of the ray into the sphere (or the exit if the origin is inside), within
// [tnear, tfar]; returns false if none.
bool raySphere(const glm::vec3& o, const glm::vec3& d, const glm::vec3& c, float r, float tnear, float tfar, float& t) {
    const glm::vec3 oc = o - c;
    const float b = glm::dot(oc, d);
    // r² − |oc − b·d|² rather than b² − (|oc|² − r²): the latter cancels catastrophically in float
    // when the eye is tens of metres from a centimetre-sized sphere.
    const glm::vec3 h = oc - b * d;
    const float disc = r * r - glm::dot(h, h);
    if (disc < 0.0f) return false;
    const float s = std::sqrt(disc);
    float t0 = -b - s;
    if (t0 < tnear) t0 = -b + s;
    if (t0 < tnear || t0 > tfar) return false;
    t = t0;
    return true;
}

void clusterIntersect(const struct RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const auto& geo = *static_cast<const SceneGeometry*>(args->geometryUserPtr);
    auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);  // N = 1: rtcIntersect1
    const glm::vec3 o(rh->ray.org_x, rh->ray.org_y, rh->ray.org_z);
    const glm::vec3 d(rh->ray.dir_x, rh->ray.dir_y, rh->ray.dir_z);  // unit length (pick() normalises)
    for (std::uint32_t k = geo.clusterStart[args->primID]; k < geo.clusterStart[args->primID + 1]; ++k) {
        float t;
        if (!raySphere(o, d, geo.centers[k], geo.radius, rh->ray.tnear, rh->ray.tfar, t)) continue;
        const glm::vec3 n = (o + t * d - geo.centers[k]) / geo.radius;
        rh->ray.tfar = t;
        rh->hit.Ng_x = n.x;
        rh->hit.Ng_y = n.y;
        rh->hit.Ng_z = n.z;
        rh->hit.u = rh->hit.v = 0.0f;
        rh->hit.primID = geo.pointIndex[k];
        rh->hit.geomID = args->geomID;
        rh->hit.instID[0] = args->context->instID[0];
    }
}

void clusterOccluded(const struct RTCOccludedFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const auto& geo = *static_cast<const SceneGeometry*>(args->geometryUserPtr);
    auto* ray = reinterpret_cast<RTCRay*>(args->ray);
    const glm::vec3 o(ray->org_x, ray->org_y, ray->org_z), d(ray->dir_x, ray->dir_y, ray->dir_z);
    for (std::uint32_t k = geo.clusterStart[args->primID]; k < geo.clusterStart[args->primID + 1]; ++k) {
        float t;
        if (raySphere(o, d, geo.centers[k], geo.radius, ray->tnear, ray->tfar, t)) {
            ray->tfar = -std::numeric_limits<float>::infinity();
            return;
        }
    }
}

}  // namespace

float PickingScene::addPoints(std::uint64_t owner, std::shared_ptr<const PointCloud> cloud, float radius) {
    if (m_impl->building || m_ready) throw InvalidStateError("picking scene: cannot add a point cloud after the build started");
    if (!cloud || cloud->empty()) throw InvalidArgumentError("picking scene: empty point cloud");
    if (!m_impl->originSet) {
        m_impl->origin = cloud->origin;
        m_impl->originSet = true;
    }
    if (!(radius > 0.0f)) {
        radius = static_cast<float>(0.5 * estimatePointSpacing(*cloud, 4, 1000));
        if (!(radius > 0.0f)) radius = 0.01f;  // all points coincide: any small sphere will do
    }
    // Embree's own sphere points go through its curve builder: ~4 s single-threaded for 4.7 M
    // points. Instead, points are sorted along a Morton curve and grouped in clusters of
    // kClusterSize; each cluster is one user primitive (its bounds = the points' box grown by the
    // radius) whose intersector tests its spheres. The BVH then has 16x fewer primitives.
    auto geo = std::make_unique<SceneGeometry>();
    geo->owner = owner;
    geo->kind = PickKind::Point;
    geo->radius = radius;
    buildClusters(*cloud, glm::vec3(cloud->origin - m_impl->origin), *geo);
    RTCGeometry g = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(geo->clusterStart.size() - 1));
    rtcSetGeometryUserData(g, geo.get());
    rtcSetGeometryBoundsFunction(g, clusterBounds, nullptr);
    rtcSetGeometryIntersectFunction(g, clusterIntersect);
    rtcSetGeometryOccludedFunction(g, clusterOccluded);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(m_impl->scene, g);
    rtcReleaseGeometry(g);
    if (id != m_impl->geometries.size()) throw InvalidStateError("Embree: unexpected geometry id");
    geo->cloud = std::move(cloud);
    m_impl->geometries.push_back(std::move(geo));
    return radius;
}
void PickingScene::addMesh(std::uint64_t owner, std::shared_ptr<const Mesh> mesh) {
    if (m_impl->building || m_ready) throw InvalidStateError("picking scene: cannot add a mesh after the build started");
    if (!mesh || mesh->empty()) throw InvalidArgumentError("picking scene: empty mesh");
    if (!m_impl->originSet) {
        m_impl->origin = mesh->origin;
        m_impl->originSet = true;
    }
    const glm::dvec3 shift = mesh->origin - m_impl->origin;
    std::vector<std::uint32_t> tris, triFace;
    for (std::size_t f = 0; f < mesh->faces.size(); ++f) {
        const auto& face = mesh->faces[f];
        std::vector<glm::dvec3> poly;
        poly.reserve(face.size());
        bool valid = face.size() >= 3;
        for (std::uint32_t vi : face) {
            if (vi >= mesh->vertices.size()) {
                valid = false;
                break;
            }
            poly.push_back(mesh->vertices[vi]);
        }
        if (!valid) continue;
        for (std::uint32_t t : triangulatePolygon(poly)) tris.push_back(face[t]);
        for (std::size_t k = triFace.size(); k < tris.size() / 3; ++k) triFace.push_back(static_cast<std::uint32_t>(f));
    }
    if (tris.empty()) throw InvalidArgumentError("picking scene: the mesh has no valid face");
    RTCGeometry g = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh->vertices.size()));
    auto* idx = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                    3 * sizeof(std::uint32_t), tris.size() / 3));
    if (!v || !idx) {
        rtcReleaseGeometry(g);
        throw InvalidStateError("Embree: cannot allocate the mesh buffers");
    }
    for (std::size_t i = 0; i < mesh->vertices.size(); ++i) {
        const glm::vec3 q(mesh->vertices[i] + shift);
        v[3 * i + 0] = q.x;
        v[3 * i + 1] = q.y;
        v[3 * i + 2] = q.z;
    }
    std::copy(tris.begin(), tris.end(), idx);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(m_impl->scene, g);
    rtcReleaseGeometry(g);
    if (id != m_impl->geometries.size()) throw InvalidStateError("Embree: unexpected geometry id");
    auto geo = std::make_unique<SceneGeometry>();
    geo->owner = owner;
    geo->kind = PickKind::Face;
    geo->mesh = std::move(mesh);
    geo->triangleFace = std::move(triFace);
    m_impl->geometries.push_back(std::move(geo));
}

namespace {

bool progressMonitor(void* ptr, double n) {
    static_cast<std::atomic<float>*>(ptr)->store(static_cast<float>(n));
    return true;  // never cancel
}

}  // namespace

void PickingScene::build() {
    if (m_impl->building) throw InvalidStateError("picking scene: a build is already running");
    commitScene();
}

void PickingScene::commitScene() {
    const auto t0 = std::chrono::steady_clock::now();
    m_progress = 0.0f;
    rtcSetSceneProgressMonitorFunction(m_impl->scene, progressMonitor, &m_progress);
    rtcCommitScene(m_impl->scene);
    m_buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    m_progress = 1.0f;
    m_ready = true;
}

void PickingScene::buildAsync() {
    if (m_impl->building) throw InvalidStateError("picking scene: a build is already running");
    m_impl->building = true;
    m_impl->worker = std::thread([this] { commitScene(); });
}

void PickingScene::wait() {
    if (m_impl->worker.joinable()) m_impl->worker.join();
    m_impl->building = false;
}

PickResult PickingScene::pick(const PickRay& ray, const PickFilter& filter) const {
    PickResult out;
    if (!m_ready) return out;
    const glm::dvec3 o = ray.origin - m_impl->origin;
    float tnear = 0.0f;
    const float tfar = static_cast<float>(std::min(ray.maxDistance, 1e30));
    // A rejected hit (hidden point) is skipped by continuing just past it; bounded so a ray through
    // a wall of hidden points cannot stall the UI.
    for (int attempt = 0; attempt < 512; ++attempt) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        rh.ray.org_x = static_cast<float>(o.x);
        rh.ray.org_y = static_cast<float>(o.y);
        rh.ray.org_z = static_cast<float>(o.z);
        rh.ray.dir_x = static_cast<float>(ray.direction.x);
        rh.ray.dir_y = static_cast<float>(ray.direction.y);
        rh.ray.dir_z = static_cast<float>(ray.direction.z);
        rh.ray.tnear = tnear;
        rh.ray.tfar = tfar;
        rh.ray.time = 0.0f;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(m_impl->scene, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
        const SceneGeometry& g = *m_impl->geometries[rh.hit.geomID];
        // Point clusters report the cloud index in primID (see clusterIntersect).
        const std::uint32_t element = g.kind == PickKind::Face ? g.triangleFace[rh.hit.primID] : rh.hit.primID;
        if (!filter || filter(g.owner, g.kind, element)) {
            out.hit = true;
            out.owner = g.owner;
            out.kind = g.kind;
            out.element = element;
            out.depth = rh.ray.tfar;
            out.position = g.kind == PickKind::Point ? g.cloud->world(element)
                                                     : ray.origin + ray.direction * static_cast<double>(rh.ray.tfar);
            return out;
        }
        tnear = std::nextafter(rh.ray.tfar, tfar);
    }
    return out;
}

PickResult PickingScene::pickAt(const PickCamera& camera, double px, double py, double radiusPixels,
                                const PickFilter& filter) const {
    PickResult best = pick(rayThroughPixel(camera, px, py), filter);
    if (best.hit) return best;
    // Rings one pixel apart, about one ray per pixel of circumference: dense enough that a sphere
    // of at least a pixel on screen inside the radius is found.
    for (int r = 1; r <= static_cast<int>(std::ceil(radiusPixels)); ++r) {
        const int steps = std::max(8, static_cast<int>(std::ceil(2.0 * 3.14159265358979 * r)));
        for (int s = 0; s < steps; ++s) {
            const double a = 2.0 * 3.14159265358979 * s / steps;
            const PickResult h = pick(rayThroughPixel(camera, px + r * std::cos(a), py + r * std::sin(a)), filter);
            if (h.hit && (!best.hit || h.depth < best.depth)) best = h;
        }
        if (best.hit) return best;  // the innermost ring with a hit decides: closest to the cursor first
    }
    return best;
}

std::vector<std::uint32_t> triangulatePolygon(const std::vector<glm::dvec3>& polygon) {
    const std::size_t n = polygon.size();
    std::vector<std::uint32_t> out;
    if (n < 3) return out;
    const auto fan = [&] {
        out.clear();
        for (std::uint32_t i = 1; i + 1 < n; ++i) out.insert(out.end(), {0u, i, i + 1});
        return out;
    };
    if (n == 3) return fan();
    // Newell normal -> 2-D frame of the polygon's plane.
    glm::dvec3 normal(0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 &a = polygon[i], &b = polygon[(i + 1) % n];
        normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    if (glm::length(normal) < 1e-12) return fan();
    normal = glm::normalize(normal);
    const glm::dvec3 u = glm::normalize(std::abs(normal.x) < 0.9 ? glm::cross(normal, glm::dvec3(1, 0, 0))
                                                                  : glm::cross(normal, glm::dvec3(0, 1, 0)));
    const glm::dvec3 v = glm::cross(normal, u);
    std::vector<glm::dvec2> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = {glm::dot(polygon[i], u), glm::dot(polygon[i], v)};
    const auto cross2 = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
        return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    };
    std::vector<std::uint32_t> ring(n);
    for (std::uint32_t i = 0; i < n; ++i) ring[i] = i;
    std::size_t guard = 0;
    while (ring.size() > 3 && guard++ < n * n) {
        bool clipped = false;
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const std::uint32_t ia = ring[(i + ring.size() - 1) % ring.size()], ib = ring[i], ic = ring[(i + 1) % ring.size()];
            if (cross2(p[ia], p[ib], p[ic]) <= 1e-14) continue;  // reflex or degenerate corner
            bool empty = true;
            for (std::uint32_t j : ring) {
                if (j == ia || j == ib || j == ic || p[j] == p[ia] || p[j] == p[ib] || p[j] == p[ic]) continue;
                if (cross2(p[ia], p[ib], p[j]) >= 0 && cross2(p[ib], p[ic], p[j]) >= 0 && cross2(p[ic], p[ia], p[j]) >= 0) {
                    empty = false;
                    break;
                }
            }
            if (!empty) continue;
            out.insert(out.end(), {ia, ib, ic});
            ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
            clipped = true;
            break;
        }
        if (!clipped) return fan();  // self-intersecting input: a fan still covers it roughly
    }
    if (ring.size() == 3) out.insert(out.end(), {ring[0], ring[1], ring[2]});
    return out;
}

}  // namespace fenestra::render
