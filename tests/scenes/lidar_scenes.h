#pragma once
// The scenes the LiDAR tests and benchmarks share (tests/ and bench/ both include this), so a
// benchmark's numbers and a test's assertions refer to the same buildings and the same truth: the
// synthetic buildings, and a scan with one labelled wall (synthetic, or NUIST's wall_1.txt plus its
// window and door files).
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "io/point_cloud_io.h"
#include "model/point_cloud.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fenestra::scenes {

// The five-floor 24 × 12 m grid building: windows 1.4 × 1.8 m, 0.25 m deep, six columns on the
// front, centred in their floor and column, so the truth's floor lines (slab levels) and column
// lines lie midway between openings — where the splitting functions of Section 4.2 put them.
inline synth::BuildingSpec gridBuilding() {
    synth::BuildingSpec b;
    b.name = "grid";
    b.width = 24.0;
    b.depth = 12.0;
    b.floorHeights = {3.2, 3.2, 3.2, 3.2, 3.2};
    b.parapet = 0.0;
    b.walls[0].grid = {6, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[1].grid = {3, 1.2, 1.6, 0.8, 0.2, {}, {}};
    b.walls[2].grid = {6, 1.2, 1.6, 0.8, 0.2, {}, {}};
    b.walls[3].grid = {3, 1.2, 1.6, 0.8, 0.2, {}, {}};
    return b;
}

// A Fig. 15-like high-rise: 72 × 24 m, 13 floors, 520 windows on the front and side walls, crossed
// mobile profilers so the side walls are seen.
inline synth::BuildingSpec fig15Building() {
    synth::BuildingSpec b;
    b.name = "fig15";
    b.width = 72.0;
    b.depth = 24.0;
    b.floorHeights.assign(13, 3.2);
    b.walls[0].grid = {24, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[1].grid = {8, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[2].grid = {24, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[3].grid = {8, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.scanner.distance = 15.0;
    b.scanner.rangeMax = 90.0;
    b.scanner.crossedProfiles = true;
    b.scanner.profileYawDeg = 35.0;
    b.scanner.extend = 30.0;
    return b;
}

// Five 3.2 m floors, 6 columns of 4 m on the front; three window types in the pattern A B A C A B,
// centred in their tile and floor (the template-fitting test and benchmark).
struct WindowType {
    const char* name;
    double width, height;
};
inline constexpr WindowType kTypedWindows[] = {{"A", 1.2, 1.6}, {"B", 2.0, 1.6}, {"C", 1.2, 2.2}};
inline constexpr int kTypedPattern[] = {0, 1, 0, 2, 0, 1};

inline synth::BuildingSpec typedBuilding() {
    synth::BuildingSpec b;
    b.name = "typed";
    b.width = 24.0;
    b.depth = 12.0;
    b.floorHeights = {3.2, 3.2, 3.2, 3.2, 3.2};
    b.parapet = 0.0;
    for (int f = 0; f < 5; ++f)
        for (int c = 0; c < 6; ++c) {
            const WindowType& t = kTypedWindows[kTypedPattern[c]];
            synth::Opening o;
            o.u = 4.0 * c + 2.0 - 0.5 * t.width;
            o.v = 3.2 * f + 1.6 - 0.5 * t.height;
            o.width = t.width;
            o.height = t.height;
            o.depth = 0.25;
            b.walls[0].windows.push_back(o);
        }
    return b;
}

// A scan with one labelled wall: its points and its plane (scan frame).
struct LabelledScan {
    std::string name;
    PointCloud cloud;
    glm::dvec3 normal{1, 0, 0};
    double offset = 0;
    std::vector<std::uint32_t> wallPoints;
};

inline LabelledScan syntheticLabelledScan(const std::string& name, std::size_t points, double sigma, synth::OccluderPreset occ) {
    synth::SynthSettings s;
    s.scan.targetPoints = points;
    s.scan.sigma = sigma;
    s.occluders = occ;
    synth::SynthOutput out = synth::synthesize(gridBuilding(), s);
    LabelledScan l;
    l.name = name;
    l.cloud = std::move(out.scan.cloud);
    const auto truth = nlohmann::json::parse(out.truthJson);
    const auto& w0 = truth["walls"][0];
    const glm::dvec3 o(w0["origin"][0].get<double>(), w0["origin"][1].get<double>(), w0["origin"][2].get<double>());
    l.normal = glm::dvec3(w0["normal"][0].get<double>(), w0["normal"][1].get<double>(), w0["normal"][2].get<double>());
    l.offset = -glm::dot(l.normal, o - l.cloud.origin);
    const ScalarField* cls = l.cloud.scalar("class");
    const ScalarField* wall = l.cloud.scalar("wall");
    for (std::uint32_t i = 0; i < l.cloud.size(); ++i)
        if (cls && wall && cls->values[i] == 0.0f && wall->values[i] == 0.0f) l.wallPoints.push_back(i);
    return l;
}

// NUIST: wall_1.txt plus every window/door file of the façade in one cloud; truth = the wall's points.
inline bool nuistLabelledScan(const std::filesystem::path& dir, LabelledScan& l) {
    if (!std::filesystem::exists(dir / "wall_1.txt")) return false;
    const PointCloud wall = readPointCloud((dir / "wall_1.txt").string());
    l.cloud.origin = wall.origin;
    for (std::uint32_t i = 0; i < wall.size(); ++i) {
        l.cloud.positions.push_back(wall.positions[i]);
        l.wallPoints.push_back(i);
    }
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("windows_", 0) != 0 && n.rfind("door_", 0) != 0) continue;
        const PointCloud o = readPointCloud(e.path().string());
        for (std::size_t i = 0; i < o.size(); ++i) l.cloud.positions.push_back(glm::vec3(o.world(i) - wall.origin));
    }
    // Truth plane: vertical total least squares of the wall points, refit once without > 3 sigma.
    std::vector<std::uint32_t> use = l.wallPoints;
    for (int round = 0; round < 2; ++round) {
        double cx = 0, cy = 0;
        for (auto i : use) cx += l.cloud.positions[i].x, cy += l.cloud.positions[i].y;
        cx /= static_cast<double>(use.size());
        cy /= static_cast<double>(use.size());
        double a = 0, b = 0, c = 0;
        for (auto i : use) {
            const double x = l.cloud.positions[i].x - cx, y = l.cloud.positions[i].y - cy;
            a += x * x, b += x * y, c += y * y;
        }
        const double th = 0.5 * std::atan2(2 * b, a - c);
        l.normal = glm::dvec3(-std::sin(th), std::cos(th), 0.0);
        l.offset = -(l.normal.x * cx + l.normal.y * cy);
        std::vector<double> r;
        for (auto i : l.wallPoints) r.push_back(std::abs(glm::dot(l.normal, glm::dvec3(l.cloud.positions[i])) + l.offset));
        std::vector<double> s = r;
        std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
        const double sig = 1.4826 * s[s.size() / 2];
        use.clear();
        for (std::size_t k = 0; k < r.size(); ++k)
            if (r[k] <= 3 * sig) use.push_back(l.wallPoints[k]);
    }
    return true;
}

}  // namespace fenestra::scenes
