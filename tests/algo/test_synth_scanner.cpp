// The synthetic scanner must agree with its own ground truth: points lie on the surfaces they are
// labelled with, open windows are holes, occluded wall parts are empty, the requested size is met.

#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "algo/synth/occlusion.h"
#include "algo/synth/synth_geometry.h"
#include "algo/synth/synthetic_scanner.h"
#include "model/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

using namespace fenestra;
using namespace fenestra::synth;

namespace {

constexpr double kTol = 1e-4;

// A building away from the scan origin, turned, so that frame mistakes show.
BuildingSpec placedBuilding() {
    BuildingSpec s = defaultBuilding();
    s.origin = {512345.0, 5401234.0, 87.5};
    s.yawDeg = 30.0;
    return s;
}

ScanOptions options(std::size_t n, std::uint64_t seed = 7, double sigma = 0.0) {
    ScanOptions o;
    o.targetPoints = n;
    o.seed = seed;
    o.sigma = sigma;
    return o;
}

int cls(const PointCloud& c, std::size_t i) { return static_cast<int>(c.scalar("class")->values[i]); }
int wallOf(const PointCloud& c, std::size_t i) { return static_cast<int>(c.scalar("wall")->values[i]); }
int elementOf(const PointCloud& c, std::size_t i) { return static_cast<int>(c.scalar("element")->values[i]); }

// The point in the building frame (local), independent of the scanner's own code path.
glm::dvec3 localPoint(const BuildingSpec& spec, const PointCloud& c, std::size_t i) {
    const BuildingPlacement place(spec);
    return place.toLocal(c.world(i));
}

bool inBoxSurface(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi, double tol) {
    for (int a = 0; a < 3; ++a)
        if (p[a] < lo[a] - tol || p[a] > hi[a] + tol) return false;
    for (int a = 0; a < 3; ++a)
        if (std::abs(p[a] - lo[a]) < tol || std::abs(p[a] - hi[a]) < tol) return true;
    return false;
}

bool onOccluder(const Occluder& o, const glm::dvec3& p, double tol) {
    switch (o.shape) {
        case OccluderShape::Sphere: return std::abs(glm::length(p - o.center) - o.radius) < tol;
        case OccluderShape::Cylinder: {
            const double r = std::hypot(p.x - o.center.x, p.y - o.center.y);
            const bool inZ = p.z >= o.center.z - tol && p.z <= o.center.z + o.height + tol;
            const bool side = std::abs(r - o.radius) < tol && inZ;
            const bool cap = r <= o.radius + tol &&
                             (std::abs(p.z - o.center.z) < tol || std::abs(p.z - o.center.z - o.height) < tol);
            return side || cap;
        }
        case OccluderShape::Box: return inBoxSurface(p, o.min, o.max, tol);
    }
    return false;
}

bool strictlyInside(const Opening& o, double u, double v, double margin) {
    return u > o.u + margin && u < o.u + o.width - margin && v > o.v + margin && v < o.v + o.height - margin;
}

// Checks every point against the analytic surface of its label. Returns the number of failures and
// fills counts per class.
std::size_t checkOnSurfaces(const BuildingSpec& spec, const ScanResult& r, GlassMode glass,
                            std::map<int, std::size_t>& perClass, std::size_t& reveals, std::size_t& panes) {
    const std::vector<WallSpec> walls = expandedWalls(spec);
    const double H = spec.height();
    std::size_t bad = 0;
    reveals = panes = 0;
    for (std::size_t i = 0; i < r.cloud.size(); ++i) {
        const glm::dvec3 p = localPoint(spec, r.cloud, i);
        const int c = cls(r.cloud, i), w = wallOf(r.cloud, i), e = elementOf(r.cloud, i);
        ++perClass[c];
        bool ok = false;
        switch (static_cast<SurfaceClass>(c)) {
            case SurfaceClass::Wall: {
                const glm::dvec3 q = localWallFrame(spec, w).toWall(p);
                ok = std::abs(q.z) < kTol && q.x >= -kTol && q.x <= spec.wallWidth(w) + kTol && q.y >= -kTol &&
                     q.y <= H + kTol;
                for (const auto* list : {&walls[static_cast<std::size_t>(w)].windows, &walls[static_cast<std::size_t>(w)].doors})
                    for (const Opening& o : *list)
                        if (strictlyInside(o, q.x, q.y, kTol)) ok = false;
                break;
            }
            case SurfaceClass::Window:
            case SurfaceClass::Door: {
                const auto& list = c == 1 ? walls[static_cast<std::size_t>(w)].windows : walls[static_cast<std::size_t>(w)].doors;
                const Opening& o = list.at(static_cast<std::size_t>(e));
                const glm::dvec3 q = localWallFrame(spec, w).toWall(p);
                const bool inRect = q.x >= o.u - kTol && q.x <= o.u + o.width + kTol && q.y >= o.v - kTol &&
                                    q.y <= o.v + o.height + kTol;
                const bool pane = std::abs(q.z + o.depth) < kTol;
                const bool onEdge = std::abs(q.x - o.u) < kTol || std::abs(q.x - o.u - o.width) < kTol ||
                                    std::abs(q.y - o.v) < kTol || std::abs(q.y - o.v - o.height) < kTol;
                const bool reveal = onEdge && q.z <= kTol && q.z >= -o.depth - kTol;
                if (pane) ++panes;
                else if (reveal) ++reveals;
                ok = inRect && (reveal || (pane && (c == 2 || glass == GlassMode::Pane)));
                break;
            }
            case SurfaceClass::Balcony: {
                const Balcony& b = walls[static_cast<std::size_t>(w)].balconies.at(static_cast<std::size_t>(e));
                const WallFrame f = localWallFrame(spec, w);
                auto box = [&](double u0, double v0, double n0, double u1, double v1, double n1) {
                    const glm::dvec3 a = f.toFrame(u0, v0, n0), bb = f.toFrame(u1, v1, n1);
                    return inBoxSurface(p, glm::min(a, bb), glm::max(a, bb), kTol);
                };
                ok = box(b.u, b.v - b.thickness, 0.0, b.u + b.width, b.v, b.depth) ||
                     box(b.u, b.v, b.depth - b.railingThickness, b.u + b.width, b.v + b.railingHeight, b.depth);
                break;
            }
            case SurfaceClass::Ground: ok = std::abs(p.z) < kTol && w == -1; break;
            case SurfaceClass::Occluder: ok = onOccluder(spec.occluders.at(static_cast<std::size_t>(e)), p, kTol); break;
            case SurfaceClass::Roof: ok = std::abs(p.z - H) < kTol; break;
        }
        if (!ok) ++bad;
    }
    return bad;
}

}  // namespace

TEST(SynthScanner, PointsLieOnTheSurfacesTheyAreLabelledWith) {
    for (GlassMode glass : {GlassMode::Open, GlassMode::Pane})
        for (ScannerMode mode : {ScannerMode::Mobile, ScannerMode::Stations}) {
            SynthSettings st;
            st.scan = options(120000);
            st.scan.glass = glass;
            st.scan.mode = mode;
            st.occluders = OccluderPreset::Paper;
            const SynthOutput out = synthesize(placedBuilding(), st);
            std::map<int, std::size_t> perClass;
            std::size_t reveals = 0, panes = 0;
            const std::size_t bad = checkOnSurfaces(out.spec, out.scan, glass, perClass, reveals, panes);
            SCOPED_TRACE(std::string(toString(glass)) + "/" + toString(mode));
            EXPECT_EQ(bad, 0u);
            EXPECT_GT(perClass[0], 10000u);  // wall
            EXPECT_GT(perClass[1], 100u);    // window reveals (and panes)
            EXPECT_GT(perClass[2], 10u);     // door
            EXPECT_GT(perClass[3], 100u);    // balconies
            EXPECT_GT(perClass[4], 1000u);   // ground
            EXPECT_GT(perClass[5], 1000u);   // occluders
            EXPECT_GT(reveals, 50u);
        }
}

TEST(SynthScanner, NoisyPointsStayWithinNoiseOfTheirSurface) {
    const BuildingSpec spec = placedBuilding();
    const double sigma = 0.05;
    const ScanResult r = scanBuilding(spec, options(60000, 3, sigma));
    double sum2 = 0.0;
    std::size_t n = 0, beyond = 0;
    for (std::size_t i = 0; i < r.cloud.size(); ++i) {
        if (cls(r.cloud, i) != 0) continue;
        const double dn = localWallFrame(spec, wallOf(r.cloud, i)).toWall(localPoint(spec, r.cloud, i)).z;
        sum2 += dn * dn;
        ++n;
        if (std::abs(dn) > 6.0 * sigma) ++beyond;
    }
    ASSERT_GT(n, 1000u);
    const double rms = std::sqrt(sum2 / static_cast<double>(n));
    // The noise is along the ray, so its normal component is sigma · cos(incidence): below sigma.
    EXPECT_LT(rms, sigma);
    EXPECT_GT(rms, 0.5 * sigma);
    EXPECT_EQ(beyond, 0u);
}

TEST(SynthScanner, OpenWindowsAreHolesAndPanesSitAtTheirDepth) {
    const BuildingSpec spec = placedBuilding();
    const std::vector<WallSpec> walls = expandedWalls(spec);
    for (GlassMode glass : {GlassMode::Open, GlassMode::Pane}) {
        ScanOptions o = options(150000);
        o.glass = glass;
        const ScanResult r = scanBuilding(spec, o);
        std::size_t inside = 0, atPane = 0, elsewhere = 0;
        for (std::size_t i = 0; i < r.cloud.size(); ++i) {
            const int w = wallOf(r.cloud, i), c = cls(r.cloud, i);
            if (w < 0 || c == 3) continue;  // balconies stand in front of windows
            const glm::dvec3 q = localWallFrame(spec, w).toWall(localPoint(spec, r.cloud, i));
            for (const Opening& win : walls[static_cast<std::size_t>(w)].windows) {
                if (!strictlyInside(win, q.x, q.y, 1e-3)) continue;
                ++inside;
                if (std::abs(q.z + win.depth) < kTol) ++atPane;
                else ++elsewhere;
            }
        }
        SCOPED_TRACE(toString(glass));
        EXPECT_EQ(elsewhere, 0u);
        if (glass == GlassMode::Open) EXPECT_EQ(inside, 0u);
        else EXPECT_GT(atPane, 1000u);
    }
}

TEST(SynthScanner, OccludedWallRegionsAreEmptyBehindOccluders) {
    for (int config = 0; config < 3; ++config) {
        const ScannerMode mode = config == 1 ? ScannerMode::Stations : ScannerMode::Mobile;
        SCOPED_TRACE(config == 2 ? "mobile, crossed profiles" : toString(mode));
        SynthSettings st;
        st.scan = options(200000);
        st.scan.mode = mode;
        st.scan.keepRayOrigins = true;
        st.occluders = OccluderPreset::Paper;
        // With several stations each sees behind the trees from elsewhere and few cells are hidden
        // from all of them; one station gives crisp shadows.
        BuildingSpec spec = placedBuilding();
        spec.scanner.stationSpacing = 60.0;
        if (config == 2) {
            spec.scanner.profileYawDeg = 25.0;
            spec.scanner.crossedProfiles = true;
        }
        const SynthOutput occluded = synthesize(spec, st);
        st.occluders = OccluderPreset::None;
        const SynthOutput clear = synthesize(spec, st);
        const OcclusionMask& m = occluded.occlusion[0];
        EXPECT_NEAR(m.occludedFraction(), 0.25, 0.01);
        EXPECT_EQ(clear.occlusion[0].occludedFraction(), 0.0);

        // Cells fully occluded together with their 8 neighbours (the cell test is at the centre).
        auto interior = [&](int c, int r) {
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int x = c + dx, y = r + dy;
                    if (x < 0 || y < 0 || x >= m.cols || y >= m.rows || m.at(x, y) != OcclusionCell::Full) return false;
                }
            return true;
        };
        auto countIn = [&](const SynthOutput& o) {
            std::size_t n = 0;
            for (std::size_t i = 0; i < o.scan.cloud.size(); ++i) {
                if (wallOf(o.scan.cloud, i) != 0 || cls(o.scan.cloud, i) == 3) continue;
                const glm::dvec3 q = localWallFrame(o.spec, 0).toWall(localPoint(o.spec, o.scan.cloud, i));
                const int c = static_cast<int>(q.x / m.cellSize), r = static_cast<int>(q.y / m.cellSize);
                if (c >= 0 && r >= 0 && c < m.cols && r < m.rows && interior(c, r)) ++n;
            }
            return n;
        };
        EXPECT_EQ(countIn(occluded), 0u);
        EXPECT_GT(countIn(clear), 1000u);  // the same cells do get points without the trees

        // Independent line-of-sight check: sample each ray's segment against the occluder volumes.
        std::size_t blocked = 0;
        for (std::size_t i = 0; i < occluded.scan.cloud.size(); i += 37) {
            if (cls(occluded.scan.cloud, i) == 5) continue;
            const BuildingPlacement place(occluded.spec);
            const glm::dvec3 a = place.toLocal(occluded.scan.rayOrigins[i]);
            const glm::dvec3 b = localPoint(occluded.spec, occluded.scan.cloud, i);
            for (int k = 1; k < 400; ++k) {
                const glm::dvec3 p = a + (b - a) * (k / 400.0);
                for (const Occluder& o : occluded.spec.occluders) {
                    bool in = false;
                    if (o.shape == OccluderShape::Sphere) in = glm::length(p - o.center) < o.radius - 1e-3;
                    else if (o.shape == OccluderShape::Cylinder)
                        in = std::hypot(p.x - o.center.x, p.y - o.center.y) < o.radius - 1e-3 && p.z > o.center.z &&
                             p.z < o.center.z + o.height;
                    else in = glm::all(glm::greaterThan(p, o.min + 1e-3)) && glm::all(glm::lessThan(p, o.max - 1e-3));
                    if (in) ++blocked;
                }
            }
        }
        EXPECT_EQ(blocked, 0u);
    }
}

TEST(SynthScanner, CrossedProfilesSeeTheSideWalls) {
    BuildingSpec spec = placedBuilding();
    spec.scanner.profileYawDeg = 35.0;
    spec.scanner.crossedProfiles = true;
    spec.scanner.extend = 20.0;  // the oblique profiles reach the side walls from beyond the corners
    SynthSettings st;
    st.scan = options(150000);
    st.occluders = OccluderPreset::Paper;
    const SynthOutput out = synthesize(spec, st);
    std::map<int, std::size_t> perWall;
    for (std::size_t i = 0; i < out.scan.cloud.size(); ++i)
        if (cls(out.scan.cloud, i) == 0) ++perWall[wallOf(out.scan.cloud, i)];
    EXPECT_GT(perWall[1], 1000u);
    EXPECT_GT(perWall[3], 1000u);
    EXPECT_EQ(perWall[2], 0u);
    EXPECT_GT(out.occlusion[1].scannableFraction(), 0.3);
    EXPECT_GT(out.occlusion[3].scannableFraction(), 0.3);
    EXPECT_EQ(out.occlusion[2].scannableFraction(), 0.0);
    std::map<int, std::size_t> perClass;
    std::size_t reveals = 0, panes = 0;
    EXPECT_EQ(checkOnSurfaces(out.spec, out.scan, GlassMode::Open, perClass, reveals, panes), 0u);
    // Without the crossed profiler the default perpendicular profiles see neither side wall.
    st.scan.keepRayOrigins = false;
    const SynthOutput plain = synthesize(placedBuilding(), st);
    EXPECT_EQ(plain.occlusion[1].scannableFraction(), 0.0);
    EXPECT_EQ(plain.scan.cloud.scalar("wall")->values.end(),
              std::find(plain.scan.cloud.scalar("wall")->values.begin(), plain.scan.cloud.scalar("wall")->values.end(), 1.0f));
}

TEST(SynthScanner, HeavyAndCustomOcclusionTargets) {
    SynthSettings st;
    st.scan = options(20000);
    st.occluders = OccluderPreset::Heavy;
    EXPECT_NEAR(synthesize(defaultBuilding(), st).occlusion[0].occludedFraction(), 0.45, 0.01);
    st.occluders = OccluderPreset::Paper;
    st.occlusionTarget = 0.10;
    EXPECT_NEAR(synthesize(defaultBuilding(), st).occlusion[0].occludedFraction(), 0.10, 0.01);
    st.occlusionTarget = 0.99;
    EXPECT_THROW(synthesize(defaultBuilding(), st), InvalidArgumentError);
}

TEST(SynthScanner, DensityFallsOffWithRange) {
    // No occluders: compare points per m² of wall 0 on floor 1 and floor 4 (same window layout, so
    // counts compare densities), in the columns without balconies (which shadow the wall).
    const BuildingSpec spec = defaultBuilding();
    const std::vector<double> lines = spec.floorLines();
    auto freeColumn = [](double u) { return !(u > 4.0 && u < 8.0) && !(u > 16.0 && u < 20.0); };
    for (ScannerMode mode : {ScannerMode::Mobile, ScannerMode::Stations}) {
        ScanOptions o = options(300000);
        o.mode = mode;
        const ScanResult r = scanBuilding(spec, o);
        std::size_t low = 0, high = 0;
        for (std::size_t i = 0; i < r.cloud.size(); ++i) {
            if (wallOf(r.cloud, i) != 0 || cls(r.cloud, i) != 0) continue;
            const glm::dvec3 q = localWallFrame(spec, 0).toWall(localPoint(spec, r.cloud, i));
            if (!freeColumn(q.x)) continue;
            if (q.y > lines[1] && q.y < lines[2]) ++low;
            if (q.y > lines[4] && q.y < lines[5]) ++high;
        }
        SCOPED_TRACE(toString(mode));
        ASSERT_GT(high, 100u);
        // Ranges about 10.4 m (floor 1) and 16.3 m (floor 4) at the path's closest point.
        EXPECT_GT(static_cast<double>(low) / static_cast<double>(high), 1.5);
    }
}

TEST(SynthScanner, SameSeedSameCloudOtherSeedOtherCloud) {
    const BuildingSpec spec = placedBuilding();
    const ScanResult a = scanBuilding(spec, options(50000, 11, 0.02));
    const ScanResult b = scanBuilding(spec, options(50000, 11, 0.02));
    const ScanResult c = scanBuilding(spec, options(50000, 12, 0.02));
    ASSERT_EQ(a.cloud.size(), b.cloud.size());
    EXPECT_TRUE(a.cloud.positions == b.cloud.positions);
    EXPECT_TRUE(a.cloud.intensity == b.cloud.intensity);
    EXPECT_TRUE(a.cloud.scalars[0].values == b.cloud.scalars[0].values);
    EXPECT_FALSE(a.cloud.positions == c.cloud.positions);
    // Without noise the seed still changes which rays return.
    const ScanResult d = scanBuilding(spec, options(50000, 11, 0.0));
    const ScanResult e = scanBuilding(spec, options(50000, 12, 0.0));
    EXPECT_FALSE(d.cloud.positions == e.cloud.positions);
}

TEST(SynthScanner, RequestedPointCountIsMet) {
    for (ScannerMode mode : {ScannerMode::Mobile, ScannerMode::Stations})
        for (std::size_t n : {std::size_t{5000}, std::size_t{50000}, std::size_t{400000}}) {
            ScanOptions o = options(n);
            o.mode = mode;
            const ScanResult r = scanBuilding(placedBuilding(), o);
            SCOPED_TRACE(std::string(toString(mode)) + " " + std::to_string(n));
            EXPECT_NEAR(static_cast<double>(r.cloud.size()), static_cast<double>(n), 0.1 * static_cast<double>(n));
        }
}

TEST(SynthScanner, FixedAngularStepAndBadOptions) {
    ScanOptions o;
    o.targetPoints = 0;
    o.angularStepDeg = 0.5;
    const ScanResult r = scanBuilding(defaultBuilding(), o);
    EXPECT_DOUBLE_EQ(r.angularStepDeg, 0.5);
    EXPECT_GT(r.cloud.size(), 1000u);
    o.angularStepDeg = 0.0;
    EXPECT_THROW(scanBuilding(defaultBuilding(), o), InvalidArgumentError);
    o.angularStepDeg = 1e-4;  // 10^12 rays: refused before any memory is reserved
    EXPECT_THROW(scanBuilding(defaultBuilding(), o), InvalidArgumentError);
    o.angularStepDeg = 0.5;
    o.sigma = -1.0;
    EXPECT_THROW(scanBuilding(defaultBuilding(), o), InvalidArgumentError);
}

TEST(SynthScanner, RangeLimitIsRespected) {
    BuildingSpec spec = defaultBuilding();
    spec.scanner.rangeMax = 14.0;
    ScanOptions o = options(50000);
    o.keepRayOrigins = true;
    const ScanResult r = scanBuilding(spec, o);
    double maxRange = 0.0;
    for (std::size_t i = 0; i < r.cloud.size(); ++i)
        maxRange = std::max(maxRange, glm::length(r.cloud.world(i) - r.rayOrigins[i]));
    EXPECT_LE(maxRange, 14.0 + 1e-4);
    EXPECT_GT(maxRange, 13.0);
}
