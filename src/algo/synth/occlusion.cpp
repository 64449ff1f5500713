#include "algo/synth/occlusion.h"

#include "algo/synth/synth_geometry.h"
#include "algo/synth/synthetic_scanner.h"
#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace fenestra::synth {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string fmt(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

double countFraction(const OcclusionMask& m, bool (*numerator)(OcclusionCell)) {
    std::size_t scannable = 0, n = 0;
    for (OcclusionCell c : m.cells) {
        if (c == OcclusionCell::Unscanned) continue;
        ++scannable;
        if (numerator(c)) ++n;
    }
    return scannable ? static_cast<double>(n) / static_cast<double>(scannable) : 0.0;
}

// Can a scanner at P see the wall point c (both building frame), ignoring occluders?
bool reachable(const ScannerSpec& sc, const glm::dvec3& P, const glm::dvec3& c, const glm::dvec3& normal,
               double elevationMax) {
    const glm::dvec3 d = c - P;
    const double r = glm::length(d);
    if (!(r > 0.0) || r > sc.rangeMax) return false;
    if (glm::dot(normal, d) >= 0.0) return false;  // behind the wall
    if (-glm::dot(normal, d) / r < std::cos(sc.maxIncidenceDeg * kDeg)) return false;
    const double el = std::atan2(d.z, std::hypot(d.x, d.y));
    return el >= sc.elevationMinDeg * kDeg && el <= elevationMax;
}

}  // namespace

double OcclusionMask::occludedFraction() const {
    return countFraction(*this, [](OcclusionCell c) { return c == OcclusionCell::Mostly || c == OcclusionCell::Full; });
}
double OcclusionMask::fullyOccludedFraction() const {
    return countFraction(*this, [](OcclusionCell c) { return c == OcclusionCell::Full; });
}
double OcclusionMask::scannableFraction() const {
    if (cells.empty()) return 0.0;
    const auto n = std::count_if(cells.begin(), cells.end(), [](OcclusionCell c) { return c != OcclusionCell::Unscanned; });
    return static_cast<double>(n) / static_cast<double>(cells.size());
}

std::vector<std::string> OcclusionMask::rowsTopDown() const {
    std::vector<std::string> out;
    for (int r = rows - 1; r >= 0; --r) {
        std::string s(static_cast<std::size_t>(cols), '-');
        for (int c = 0; c < cols; ++c) {
            switch (at(c, r)) {
                case OcclusionCell::Unscanned: s[static_cast<std::size_t>(c)] = '-'; break;
                case OcclusionCell::Visible: s[static_cast<std::size_t>(c)] = '.'; break;
                case OcclusionCell::Mostly: s[static_cast<std::size_t>(c)] = '+'; break;
                case OcclusionCell::Full: s[static_cast<std::size_t>(c)] = '#'; break;
            }
        }
        out.push_back(std::move(s));
    }
    return out;
}

OcclusionMask computeOcclusion(const BuildingSpec& spec, int wall, ScannerMode mode, double cellSize) {
    if (wall < 0 || wall > 3) throw InvalidArgumentError("occlusion: wall index " + std::to_string(wall) + " is not 0..3");
    if (!(cellSize > 0.0)) throw InvalidArgumentError("occlusion: cell size must be > 0, got " + fmt(cellSize));
    const SynthScene scene(spec, spec.glass);
    const ScannerSpec& sc = spec.scanner;
    const WallFrame f = localWallFrame(spec, wall);
    OcclusionMask m;
    m.wall = wall;
    m.cellSize = cellSize;
    m.cols = std::max(1, static_cast<int>(std::ceil(f.width / cellSize - 1e-9)));
    m.rows = std::max(1, static_cast<int>(std::ceil(f.height / cellSize - 1e-9)));
    m.cells.assign(static_cast<std::size_t>(m.cols * m.rows), OcclusionCell::Unscanned);
    const ScanPattern stations = mode == ScannerMode::Stations ? makeScanPattern(spec, mode, 1.0) : ScanPattern{};
    const double x0 = -sc.extend, x1 = spec.width + sc.extend;
    std::vector<double> yaws{sc.profileYawDeg * kDeg};
    if (sc.crossedProfiles) yaws.push_back(-sc.profileYawDeg * kDeg);
    for (int r = 0; r < m.rows; ++r)
        for (int col = 0; col < m.cols; ++col) {
            const double u = std::min((col + 0.5) * cellSize, 0.5 * (col * cellSize + f.width));
            const double v = std::min((r + 0.5) * cellSize, 0.5 * (r * cellSize + f.height));
            const glm::dvec3 c = f.toFrame(u, v, 0.0);
            int seen = 0, blocked = 0;
            if (mode == ScannerMode::Mobile) {
                // For each profiler, the one path position whose profile plane contains c: the plane
                // through P = (s, −distance) spanned by z and (sin yaw, cos yaw, 0).
                for (double yaw : yaws) {
                    const double s = c.x - (c.y + sc.distance) * std::tan(yaw);
                    const glm::dvec3 P{s, -sc.distance, sc.height};
                    if (s < x0 || s > x1) continue;
                    if ((c.x - P.x) * std::sin(yaw) + (c.y - P.y) * std::cos(yaw) <= 0.0) continue;  // behind
                    if (!reachable(sc, P, c, f.normal, sc.elevationMaxDeg * kDeg)) continue;
                    ++seen;
                    if (scene.occludersBlock(P, c)) ++blocked;
                }
            } else {
                for (std::size_t s = 0; s < stations.positions.size(); ++s) {
                    const glm::dvec3& P = stations.positions[s];
                    const double az = std::atan2(c.y - P.y, c.x - P.x);
                    if (az < stations.azimuthMin[s] || az > stations.azimuthMax[s]) continue;
                    if (!reachable(sc, P, c, f.normal, stations.elevationMax)) continue;
                    ++seen;
                    if (scene.occludersBlock(P, c)) ++blocked;
                }
            }
            OcclusionCell cell = OcclusionCell::Unscanned;
            if (seen > 0) {
                if (blocked == seen) cell = OcclusionCell::Full;
                else if (2 * blocked >= seen) cell = OcclusionCell::Mostly;
                else cell = OcclusionCell::Visible;
            }
            m.cells[static_cast<std::size_t>(r * m.cols + col)] = cell;
        }
    return m;
}

OccluderPreset parseOccluderPreset(const std::string& name) {
    if (name == "none") return OccluderPreset::None;
    if (name == "spec") return OccluderPreset::Spec;
    if (name == "paper") return OccluderPreset::Paper;
    if (name == "heavy") return OccluderPreset::Heavy;
    throw InvalidArgumentError("occluders: unknown preset \"" + name + "\" (none, spec, paper, heavy)");
}

const char* toString(OccluderPreset p) {
    switch (p) {
        case OccluderPreset::None: return "none";
        case OccluderPreset::Spec: return "spec";
        case OccluderPreset::Paper: return "paper";
        case OccluderPreset::Heavy: return "heavy";
    }
    return "?";
}

double defaultOcclusionTarget(OccluderPreset p) {
    return p == OccluderPreset::Heavy ? 0.45 : 0.25;
}

namespace {

std::vector<Occluder> streetScene(const BuildingSpec& spec, OccluderPreset preset, double crownRadius) {
    const double W = spec.width, d = spec.scanner.distance;
    std::vector<double> trees, cars;
    if (preset == OccluderPreset::Paper) {
        trees = {0.25 * W, 0.75 * W};
        cars = {0.5 * W};
    } else {
        trees = {0.125 * W, 0.375 * W, 0.625 * W, 0.875 * W};
        cars = {0.25 * W, 0.75 * W};
    }
    std::vector<Occluder> out;
    // The crown keeps 0.6 m from the wall and its bottom 2.5 m above the street (the scanner, at about
    // 2 m, sees under it); growing it moves it towards the scanner, so the shadow grows monotonically.
    const double yc = -(crownRadius + 0.6);
    const double zc = 2.5 + crownRadius;
    for (double x : trees) {
        Occluder trunk;
        trunk.shape = OccluderShape::Cylinder;
        trunk.kind = "tree trunk";
        trunk.center = {x, yc, 0.0};
        trunk.radius = 0.25;
        trunk.height = zc;
        out.push_back(trunk);
        Occluder crown;
        crown.shape = OccluderShape::Sphere;
        crown.kind = "tree crown";
        crown.center = {x, yc, zc};
        crown.radius = crownRadius;
        out.push_back(crown);
    }
    const double yCar = -0.35 * d;
    for (double x : cars) {
        Occluder car;
        car.shape = OccluderShape::Box;
        car.kind = "car";
        car.min = {x - 2.2, yCar - 0.9, 0.0};
        car.max = {x + 2.2, yCar + 0.9, 1.5};
        out.push_back(car);
    }
    return out;
}

}  // namespace

double applyOccluderPreset(BuildingSpec& spec, OccluderPreset preset, double targetFraction, ScannerMode mode) {
    if (preset == OccluderPreset::None) {
        spec.occluders.clear();
        return computeOcclusion(spec, 0, mode).occludedFraction();
    }
    if (preset == OccluderPreset::Spec) return computeOcclusion(spec, 0, mode).occludedFraction();
    if (!(targetFraction > 0.0 && targetFraction < 1.0))
        throw InvalidArgumentError("occluders: the occlusion target must be in (0, 1), got " + fmt(targetFraction));
    const double d = spec.scanner.distance;
    if (d < 5.0)
        throw InvalidArgumentError("occluders: the " + std::string(toString(preset)) +
                                   " preset needs scanner.distance >= 5 m to place trees and cars, got " + fmt(d));
    const double rMin = 0.3, rMax = 0.5 * (d - 1.6);
    auto fractionFor = [&](double r) {
        spec.occluders = streetScene(spec, preset, r);
        return computeOcclusion(spec, 0, mode).occludedFraction();
    };
    double lo = rMin, hi = rMax;
    const double fLo = fractionFor(lo), fHi = fractionFor(hi);
    if (fLo > targetFraction + 0.01 || fHi < targetFraction - 0.01)
        throw InvalidArgumentError("occluders: the " + std::string(toString(preset)) + " preset covers " + fmt(fLo) +
                                   " to " + fmt(fHi) + " of wall 0, the target " + fmt(targetFraction) +
                                   " is out of reach");
    double best = fLo, bestR = lo;
    if (std::abs(fHi - targetFraction) < std::abs(best - targetFraction)) {
        best = fHi;
        bestR = hi;
    }
    for (int it = 0; it < 40 && std::abs(best - targetFraction) > 0.002; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double f = fractionFor(mid);
        if (std::abs(f - targetFraction) < std::abs(best - targetFraction)) {
            best = f;
            bestR = mid;
        }
        (f < targetFraction ? lo : hi) = mid;
    }
    spec.occluders = streetScene(spec, preset, bestR);
    if (std::abs(best - targetFraction) > 0.01)
        throw InvalidArgumentError("occluders: could not size the " + std::string(toString(preset)) +
                                   " preset to " + fmt(targetFraction) + " of wall 0 (best " + fmt(best) + ")");
    return best;
}

}  // namespace fenestra::synth
