#include "algo/synth/synth_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fenestra::synth {

namespace {

// Hits closer than this to the ray origin are ignored, so a ray starting on a surface does not hit it.
constexpr double kTMin = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Entry of a ray starting outside an axis-aligned box: parameter and the axis of the entry face.
bool slabEnter(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& o, const glm::dvec3& d, double tMax,
               double& tNear, int& axis) {
    double t0 = -kInf, t1 = kInf;
    int a0 = -1;
    for (int i = 0; i < 3; ++i) {
        if (d[i] == 0.0) {
            if (o[i] < lo[i] || o[i] > hi[i]) return false;
            continue;
        }
        const double inv = 1.0 / d[i];
        double tn = (lo[i] - o[i]) * inv, tf = (hi[i] - o[i]) * inv;
        if (tn > tf) std::swap(tn, tf);
        if (tn > t0) {
            t0 = tn;
            a0 = i;
        }
        t1 = std::min(t1, tf);
        if (t0 > t1) return false;
    }
    if (a0 < 0 || t0 <= kTMin || t0 > tMax) return false;
    tNear = t0;
    axis = a0;
    return true;
}

glm::dvec3 axisNormalFacing(int axis, const glm::dvec3& d) {
    glm::dvec3 n{0.0};
    n[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
    return n;
}

}  // namespace

const char* toString(SurfaceClass c) {
    switch (c) {
        case SurfaceClass::Wall: return "wall";
        case SurfaceClass::Window: return "window";
        case SurfaceClass::Door: return "door";
        case SurfaceClass::Balcony: return "balcony";
        case SurfaceClass::Ground: return "ground";
        case SurfaceClass::Occluder: return "occluder";
        case SurfaceClass::Roof: return "roof";
    }
    return "?";
}

BuildingPlacement::BuildingPlacement(const BuildingSpec& spec) : origin(spec.origin) {
    const double yaw = spec.yawDeg * std::numbers::pi / 180.0;
    cosYaw = std::cos(yaw);
    sinYaw = std::sin(yaw);
}

WallFrame localWallFrame(const BuildingSpec& spec, int wall) {
    WallFrame f;
    const double W = spec.width, D = spec.depth;
    f.height = spec.height();
    f.width = spec.wallWidth(wall);
    f.v = {0, 0, 1};
    switch (wall) {
        case 0: f.origin = {0, 0, 0}; f.u = {1, 0, 0}; f.normal = {0, -1, 0}; break;
        case 1: f.origin = {W, 0, 0}; f.u = {0, 1, 0}; f.normal = {1, 0, 0}; break;
        case 2: f.origin = {W, D, 0}; f.u = {-1, 0, 0}; f.normal = {0, 1, 0}; break;
        default: f.origin = {0, D, 0}; f.u = {0, -1, 0}; f.normal = {-1, 0, 0}; break;
    }
    return f;
}

WallFrame scanWallFrame(const BuildingSpec& spec, int wall) {
    const BuildingPlacement place(spec);
    WallFrame f = localWallFrame(spec, wall);
    f.origin = place.toScan(f.origin);
    f.u = place.rotate(f.u);
    f.v = place.rotate(f.v);
    f.normal = place.rotate(f.normal);
    return f;
}

SynthScene::SynthScene(const BuildingSpec& spec, GlassMode glass) : m_spec(spec), m_glass(glass) {
    validate(spec);
    m_walls = expandedWalls(spec);
    m_height = spec.height();
    m_building = {{0.0, 0.0, 0.0}, {spec.width, spec.depth, m_height}};
    for (int w = 0; w < 4; ++w) {
        const WallFrame f = localWallFrame(spec, w);
        m_frames[w] = f;
        auto addRecess = [&](const Opening& o, SurfaceClass cls, int element, bool pane) {
            const glm::dvec3 a = f.toFrame(o.u, o.v, 0.0), b = f.toFrame(o.u + o.width, o.v + o.height, -o.depth);
            m_recesses[w].push_back({o.u, o.u + o.width, o.v, o.v + o.height, {glm::min(a, b), glm::max(a, b)},
                                     w % 2 == 0 ? 1 : 0, cls, element, pane});
        };
        for (std::size_t i = 0; i < m_walls[w].windows.size(); ++i)
            addRecess(m_walls[w].windows[i], SurfaceClass::Window, static_cast<int>(i), glass == GlassMode::Pane);
        for (std::size_t i = 0; i < m_walls[w].doors.size(); ++i)
            addRecess(m_walls[w].doors[i], SurfaceClass::Door, static_cast<int>(i), true);

        // A uniform grid over the wall so a ray looks at the one or two recesses near its entry point
        // instead of all of them (a real façade has a few hundred).
        WallCells& cells = m_cells[w];
        cells.cellSize = 1.0;
        cells.cols = std::max(1, static_cast<int>(std::ceil(f.width / cells.cellSize)));
        cells.rows = std::max(1, static_cast<int>(std::ceil(m_height / cells.cellSize)));
        std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(cells.cols * cells.rows));
        for (std::size_t r = 0; r < m_recesses[w].size(); ++r) {
            const Recess& rc = m_recesses[w][r];
            const int c0 = std::clamp(static_cast<int>(std::floor(rc.u0 / cells.cellSize)), 0, cells.cols - 1);
            const int c1 = std::clamp(static_cast<int>(std::floor(rc.u1 / cells.cellSize)), 0, cells.cols - 1);
            const int r0 = std::clamp(static_cast<int>(std::floor(rc.v0 / cells.cellSize)), 0, cells.rows - 1);
            const int r1 = std::clamp(static_cast<int>(std::floor(rc.v1 / cells.cellSize)), 0, cells.rows - 1);
            for (int y = r0; y <= r1; ++y)
                for (int x = c0; x <= c1; ++x) lists[static_cast<std::size_t>(y * cells.cols + x)].push_back(static_cast<std::uint32_t>(r));
        }
        cells.start.assign(1, 0);
        for (const auto& l : lists) {
            cells.index.insert(cells.index.end(), l.begin(), l.end());
            cells.start.push_back(static_cast<std::uint32_t>(cells.index.size()));
        }

        Box bounds{glm::dvec3(kInf), glm::dvec3(-kInf)};
        for (std::size_t i = 0; i < m_walls[w].balconies.size(); ++i) {
            const Balcony& b = m_walls[w].balconies[i];
            auto add = [&](glm::dvec3 a, glm::dvec3 c) {
                const Box box{glm::min(a, c), glm::max(a, c)};
                m_balconies[w].push_back({box, static_cast<int>(i)});
                bounds.lo = glm::min(bounds.lo, box.lo);
                bounds.hi = glm::max(bounds.hi, box.hi);
            };
            add(f.toFrame(b.u, b.v - b.thickness, 0.0), f.toFrame(b.u + b.width, b.v, b.depth));
            if (b.railingHeight > 0.0)
                add(f.toFrame(b.u, b.v, b.depth - b.railingThickness), f.toFrame(b.u + b.width, b.v + b.railingHeight, b.depth));
        }
        m_balconyBounds[w] = bounds;
    }
}

const SynthScene::Recess* SynthScene::findRecess(int wall, double u, double v) const {
    const WallCells& cells = m_cells[wall];
    const int cx = static_cast<int>(std::floor(u / cells.cellSize));
    const int cy = static_cast<int>(std::floor(v / cells.cellSize));
    if (cx < 0 || cy < 0 || cx >= cells.cols || cy >= cells.rows) return nullptr;
    const std::size_t c = static_cast<std::size_t>(cy * cells.cols + cx);
    for (std::uint32_t k = cells.start[c]; k < cells.start[c + 1]; ++k) {
        const Recess& r = m_recesses[wall][cells.index[k]];
        if (u > r.u0 && u < r.u1 && v > r.v0 && v < r.v1) return &r;
    }
    return nullptr;
}

bool SynthScene::castOccluders(const glm::dvec3& o, const glm::dvec3& d, double tMax, RayHit& hit) const {
    bool found = false;
    for (std::size_t i = 0; i < m_spec.occluders.size(); ++i) {
        const Occluder& oc = m_spec.occluders[i];
        double t = kInf;
        glm::dvec3 n{0.0};
        if (oc.shape == OccluderShape::Sphere) {
            const glm::dvec3 q = o - oc.center;
            const double b = glm::dot(q, d), c = glm::dot(q, q) - oc.radius * oc.radius;
            const double disc = b * b - c;
            if (c <= 0.0 || disc < 0.0) continue;  // origin inside: the scanner cannot be in a tree
            t = -b - std::sqrt(disc);
            if (t <= kTMin) continue;
            n = (o + t * d - oc.center) / oc.radius;
        } else if (oc.shape == OccluderShape::Cylinder) {
            const double qx = o.x - oc.center.x, qy = o.y - oc.center.y, r2 = oc.radius * oc.radius;
            const double z0 = oc.center.z, z1 = oc.center.z + oc.height;
            const double a = d.x * d.x + d.y * d.y;
            if (a > 0.0) {
                const double b = qx * d.x + qy * d.y, c = qx * qx + qy * qy - r2;
                const double disc = b * b - a * c;
                if (c > 0.0 && disc >= 0.0) {
                    const double ts = (-b - std::sqrt(disc)) / a;
                    const double z = o.z + ts * d.z;
                    if (ts > kTMin && z >= z0 && z <= z1) {
                        t = ts;
                        n = {(qx + ts * d.x) / oc.radius, (qy + ts * d.y) / oc.radius, 0.0};
                    }
                }
            }
            if (d.z != 0.0)
                for (double zc : {z0, z1}) {
                    const double tc = (zc - o.z) / d.z;
                    if (tc <= kTMin || tc >= t) continue;
                    const double x = qx + tc * d.x, y = qy + tc * d.y;
                    if (x * x + y * y <= r2) {
                        t = tc;
                        n = {0.0, 0.0, d.z > 0.0 ? -1.0 : 1.0};
                    }
                }
        } else {
            int axis = 0;
            double tn = 0.0;
            if (!slabEnter(oc.min, oc.max, o, d, tMax, tn, axis)) continue;
            t = tn;
            n = axisNormalFacing(axis, d);
        }
        if (t <= tMax && (!found || t < hit.t)) {
            found = true;
            hit.t = t;
            hit.cls = SurfaceClass::Occluder;
            hit.wall = -1;
            hit.element = static_cast<int>(i);
            hit.normal = n;
        }
    }
    return found;
}

bool SynthScene::castBuilding(const glm::dvec3& o, const glm::dvec3& d, double tMax, RayHit& hit, bool& dropped) const {
    dropped = false;
    double t = 0.0;
    int axis = 0;
    if (!slabEnter(m_building.lo, m_building.hi, o, d, tMax, t, axis)) return false;
    int wall = -1;
    if (axis == 2) {
        if (d.z >= 0.0) return false;  // the bottom face lies on the ground plane
        hit = {t, SurfaceClass::Roof, -1, -1, {0.0, 0.0, 1.0}};
        return true;
    }
    if (axis == 1) wall = d.y > 0.0 ? 0 : 2;
    else wall = d.x > 0.0 ? 3 : 1;
    const WallFrame& f = m_frames[wall];
    const glm::dvec3 p = o + t * d;
    const double u = glm::dot(p - f.origin, f.u), v = p.z;
    for (const Cutout& c : m_walls[static_cast<std::size_t>(wall)].cutouts)
        if (u >= c.u && u < c.u + c.width && v >= c.v && v < c.v + c.height) {
            dropped = true;  // no wall there (beside a gable, above a set-back): nothing is recorded
            return false;
        }
    const Recess* r = findRecess(wall, u, v);
    if (!r) {
        hit = {t, SurfaceClass::Wall, wall, -1, f.normal};
        return true;
    }
    // Inside the recess: the ray leaves the carved box through its back face (pane / door panel, or
    // into the interior) or through a reveal.
    double tExit = kInf;
    int exitAxis = -1;
    for (int i = 0; i < 3; ++i) {
        if (d[i] == 0.0) continue;
        const double tf = ((d[i] > 0.0 ? r->box.hi[i] : r->box.lo[i]) - o[i]) / d[i];
        if (tf < tExit) {
            tExit = tf;
            exitAxis = i;
        }
    }
    if (exitAxis == r->depthAxis && !r->pane) {
        dropped = true;  // through the glass into the interior: the scanner records nothing
        return false;
    }
    if (tExit > tMax) return false;
    hit = {tExit, r->cls, wall, r->element, exitAxis == r->depthAxis ? f.normal : axisNormalFacing(exitAxis, d)};
    return true;
}

bool SynthScene::cast(const glm::dvec3& o, const glm::dvec3& d, double tMax, RayHit& hit) const {
    bool found = false;
    if (d.z < 0.0 && o.z > 0.0) {
        const double t = -o.z / d.z;
        if (t <= tMax) {
            hit = {t, SurfaceClass::Ground, -1, -1, {0.0, 0.0, 1.0}};
            found = true;
        }
    }
    double best = found ? hit.t : tMax;
    if (castOccluders(o, d, best, hit)) {
        found = true;
        best = hit.t;
    }
    for (int w = 0; w < 4; ++w) {
        if (m_balconies[w].empty()) continue;
        double tb = 0.0;
        int axis = 0;
        if (!slabEnter(m_balconyBounds[w].lo, m_balconyBounds[w].hi, o, d, best, tb, axis)) continue;
        for (const BalconyBox& b : m_balconies[w]) {
            if (!slabEnter(b.box.lo, b.box.hi, o, d, best, tb, axis)) continue;
            hit = {tb, SurfaceClass::Balcony, w, b.element, axisNormalFacing(axis, d)};
            found = true;
            best = tb;
        }
    }
    RayHit bh;
    bool dropped = false;
    if (castBuilding(o, d, best, bh, dropped)) {
        hit = bh;
        return true;
    }
    if (dropped) return false;
    return found;
}

bool SynthScene::occludersBlock(const glm::dvec3& a, const glm::dvec3& b) const {
    const glm::dvec3 ab = b - a;
    const double len = glm::length(ab);
    if (!(len > 0.0)) return false;
    RayHit h;
    return castOccluders(a, ab / len, len * (1.0 - 1e-9), h);
}

}  // namespace fenestra::synth
