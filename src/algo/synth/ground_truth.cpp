#include "algo/synth/ground_truth.h"

#include "algo/synth/synth_geometry.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace fenestra::synth {

namespace {

using nlohmann::json;

const char* const kWallNames[4] = {"front", "right", "back", "left"};

json vec3Json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

int floorOf(const std::vector<double>& lines, double v) {
    for (std::size_t f = 0; f + 1 < lines.size(); ++f)
        if (v >= lines[f] && v < lines[f + 1]) return static_cast<int>(f);
    return static_cast<int>(lines.size()) - 2;  // in the parapet: counted to the top floor
}

int columnOf(const std::vector<OpeningColumn>& cols, double u) {
    for (std::size_t c = 0; c < cols.size(); ++c)
        if (u >= cols[c].u0 && u <= cols[c].u1) return static_cast<int>(c);
    return -1;
}

json openingsJson(const std::vector<Opening>& list, const std::vector<double>& lines,
                  const std::vector<OpeningColumn>& cols, const char* glass) {
    json a = json::array();
    for (const Opening& o : list) {
        json j = {{"u", o.u},
                  {"v", o.v},
                  {"width", o.width},
                  {"height", o.height},
                  {"depth", o.depth},
                  {"floor", floorOf(lines, o.v + 0.5 * o.height)},
                  {"column", columnOf(cols, o.u + 0.5 * o.width)}};
        if (glass) j["glass"] = glass;
        a.push_back(j);
    }
    return a;
}

// Bounding rectangles (wall metres) of the 4-connected components of occluded cells.
json occludedRegions(const OcclusionMask& m) {
    json out = json::array();
    std::vector<char> seen(m.cells.size(), 0);
    auto occluded = [&](int c, int r) {
        const OcclusionCell x = m.at(c, r);
        return x == OcclusionCell::Mostly || x == OcclusionCell::Full;
    };
    std::vector<std::pair<int, int>> stack;
    for (int r = 0; r < m.rows; ++r)
        for (int c = 0; c < m.cols; ++c) {
            const std::size_t i = static_cast<std::size_t>(r * m.cols + c);
            if (seen[i] || !occluded(c, r)) continue;
            int c0 = c, c1 = c, r0 = r, r1 = r, n = 0;
            stack.assign(1, {c, r});
            seen[i] = 1;
            while (!stack.empty()) {
                const auto [x, y] = stack.back();
                stack.pop_back();
                ++n;
                c0 = std::min(c0, x), c1 = std::max(c1, x), r0 = std::min(r0, y), r1 = std::max(r1, y);
                const std::array<std::pair<int, int>, 4> nb{{{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}}};
                for (const auto& [nx, ny] : nb) {
                    if (nx < 0 || ny < 0 || nx >= m.cols || ny >= m.rows) continue;
                    const std::size_t k = static_cast<std::size_t>(ny * m.cols + nx);
                    if (seen[k] || !occluded(nx, ny)) continue;
                    seen[k] = 1;
                    stack.push_back({nx, ny});
                }
            }
            out.push_back({{"u", c0 * m.cellSize},
                           {"v", r0 * m.cellSize},
                           {"width", (c1 - c0 + 1) * m.cellSize},
                           {"height", (r1 - r0 + 1) * m.cellSize},
                           {"cells", n}});
        }
    return out;
}

}  // namespace

Mesh coarseMesh(const BuildingSpec& spec) {
    validate(spec);
    const BuildingPlacement place(spec);
    const double W = spec.width, D = spec.depth, H = spec.height();
    Mesh m;
    m.origin = spec.origin;
    for (const glm::dvec3& c : {glm::dvec3(0, 0, 0), glm::dvec3(W, 0, 0), glm::dvec3(W, D, 0), glm::dvec3(0, D, 0),
                                glm::dvec3(0, 0, H), glm::dvec3(W, 0, H), glm::dvec3(W, D, H), glm::dvec3(0, D, H)})
        m.vertices.push_back(place.rotate(c));
    m.faces = {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}, {0, 3, 2, 1}};
    m.faceLabels = {"WallSurface", "WallSurface", "WallSurface", "WallSurface", "RoofSurface", "GroundSurface"};
    return m;
}

std::vector<OpeningColumn> openingColumns(const WallSpec& wall) {
    std::vector<OpeningColumn> iv;
    for (const auto* list : {&wall.windows, &wall.doors})
        for (const Opening& o : *list) iv.push_back({o.u, o.u + o.width});
    std::sort(iv.begin(), iv.end(), [](const auto& a, const auto& b) { return a.u0 < b.u0; });
    std::vector<OpeningColumn> out;
    for (const auto& i : iv) {
        if (!out.empty() && i.u0 < out.back().u1) out.back().u1 = std::max(out.back().u1, i.u1);
        else out.push_back(i);
    }
    return out;
}

std::vector<double> columnLines(const WallSpec& wall) {
    const std::vector<OpeningColumn> cols = openingColumns(wall);
    std::vector<double> lines;
    // Midway between column centres, not between their edges: a door wider than the windows above it
    // must not shift the tile boundary.
    for (std::size_t c = 0; c + 1 < cols.size(); ++c)
        lines.push_back(0.25 * (cols[c].u0 + cols[c].u1 + cols[c + 1].u0 + cols[c + 1].u1));
    return lines;
}

std::string groundTruthJson(const BuildingSpec& spec, const SynthSettings& settings, const ScanResult& scan,
                            const std::vector<OcclusionMask>& occlusion) {
    const std::vector<WallSpec> walls = expandedWalls(spec);
    const std::vector<double> lines = spec.floorLines();
    const PointCloud& cloud = scan.cloud;
    const ScalarField* clsField = cloud.scalar("class");
    const ScalarField* wallField = cloud.scalar("wall");
    // points[wall][class]
    std::array<std::array<std::size_t, 7>, 4> perWall{};
    if (clsField && wallField)
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const int w = static_cast<int>(wallField->values[i]);
            const int c = static_cast<int>(clsField->values[i]);
            if (w >= 0 && w < 4 && c >= 0 && c < 7) ++perWall[static_cast<std::size_t>(w)][static_cast<std::size_t>(c)];
        }

    json j;
    j["format"] = "fenestra-synthetic-truth";
    j["version"] = 1;
    j["units"] = "metres";
    j["building"] = {{"name", spec.name},
                     {"origin", vec3Json(spec.origin)},
                     {"yawDeg", spec.yawDeg},
                     {"width", spec.width},
                     {"depth", spec.depth},
                     {"height", spec.height()},
                     {"floorHeights", spec.floorHeights},
                     {"parapet", spec.parapet}};
    json counts = json::object();
    for (int c = 0; c < 7; ++c) counts[toString(static_cast<SurfaceClass>(c))] = scan.countPerClass[static_cast<std::size_t>(c)];
    json positions = json::array();
    for (const auto& p : scan.scannerPositions) positions.push_back(vec3Json(p));
    j["scan"] = {{"mode", toString(scan.mode)},
                 {"glass", toString(scan.glass)},
                 {"sigma", settings.scan.sigma},
                 {"seed", settings.scan.seed},
                 {"pointsRequested", settings.scan.targetPoints},
                 {"points", cloud.size()},
                 {"raysCast", scan.raysCast},
                 {"angularStepDeg", scan.angularStepDeg},
                 {"profileSpacing", scan.profileSpacing},
                 {"scannerPositions", positions},
                 {"scannerHeight", spec.scanner.height},
                 {"streetDistance", spec.scanner.distance},
                 {"rangeMax", spec.scanner.rangeMax},
                 {"occluderPreset", toString(settings.occluders)},
                 {"classes", {"wall", "window", "door", "balcony", "ground", "occluder", "roof"}},
                 {"countPerClass", counts}};

    json wallsJson = json::array();
    for (int w = 0; w < 4; ++w) {
        const WallFrame f = scanWallFrame(spec, w);
        const std::vector<OpeningColumn> cols = openingColumns(walls[static_cast<std::size_t>(w)]);
        json colsJson = json::array();
        for (const auto& c : cols) colsJson.push_back({{"u0", c.u0}, {"u1", c.u1}});
        json wj = {{"index", w},
                   {"name", kWallNames[w]},
                   {"origin", vec3Json(f.origin)},
                   {"u", vec3Json(f.u)},
                   {"v", vec3Json(f.v)},
                   {"normal", vec3Json(f.normal)},
                   {"width", f.width},
                   {"height", f.height},
                   {"floorLines", lines},
                   {"columns", colsJson},
                   {"columnLines", columnLines(walls[static_cast<std::size_t>(w)])}};
        wj["windows"] = openingsJson(walls[static_cast<std::size_t>(w)].windows, lines, cols, toString(scan.glass));
        wj["doors"] = openingsJson(walls[static_cast<std::size_t>(w)].doors, lines, cols, nullptr);
        json balconies = json::array();
        for (const Balcony& b : walls[static_cast<std::size_t>(w)].balconies)
            balconies.push_back({{"u", b.u},
                                 {"v", b.v},
                                 {"width", b.width},
                                 {"depth", b.depth},
                                 {"thickness", b.thickness},
                                 {"railingHeight", b.railingHeight},
                                 {"railingThickness", b.railingThickness},
                                 {"floor", floorOf(lines, b.v + 1e-9)}});
        wj["balconies"] = balconies;
        if (static_cast<std::size_t>(w) < occlusion.size()) {
            const OcclusionMask& m = occlusion[static_cast<std::size_t>(w)];
            wj["occlusion"] = {{"cellSize", m.cellSize},
                               {"cols", m.cols},
                               {"rows", m.rows},
                               {"occludedFraction", m.occludedFraction()},
                               {"fullyOccludedFraction", m.fullyOccludedFraction()},
                               {"scannableFraction", m.scannableFraction()},
                               {"regions", occludedRegions(m)},
                               {"mask", m.rowsTopDown()}};
        }
        json pts = json::object();
        for (int c = 0; c < 7; ++c)
            if (perWall[static_cast<std::size_t>(w)][static_cast<std::size_t>(c)] > 0)
                pts[toString(static_cast<SurfaceClass>(c))] = perWall[static_cast<std::size_t>(w)][static_cast<std::size_t>(c)];
        wj["points"] = pts;
        wallsJson.push_back(wj);
    }
    j["walls"] = wallsJson;

    const BuildingPlacement place(spec);
    json occ = json::array();
    for (const Occluder& o : spec.occluders) {
        json oj = {{"shape", toString(o.shape)}, {"kind", o.kind}};
        if (o.shape == OccluderShape::Box) {
            oj["min"] = vec3Json(o.min);
            oj["max"] = vec3Json(o.max);
            oj["centerScan"] = vec3Json(place.toScan(0.5 * (o.min + o.max)));
        } else {
            oj["center"] = vec3Json(o.center);
            oj["radius"] = o.radius;
            if (o.shape == OccluderShape::Cylinder) oj["height"] = o.height;
            oj["centerScan"] = vec3Json(place.toScan(o.center));
        }
        occ.push_back(oj);
    }
    j["occluders"] = occ;
    j["spec"] = json::parse(buildingSpecToJson(spec));
    return j.dump(2) + "\n";
}

SynthOutput synthesize(const BuildingSpec& specIn, const SynthSettings& settings) {
    validate(specIn);
    SynthOutput out;
    out.spec = specIn;
    const ScannerMode mode = settings.scan.mode.value_or(specIn.scanner.mode);
    // The scan's mode decides which positions see the wall, so the spec records it.
    out.spec.scanner.mode = mode;
    if (settings.scan.glass) out.spec.glass = *settings.scan.glass;
    applyOccluderPreset(out.spec, settings.occluders,
                        settings.occlusionTarget.value_or(defaultOcclusionTarget(settings.occluders)), mode);
    out.scan = scanBuilding(out.spec, settings.scan);
    out.coarse = coarseMesh(out.spec);
    for (int w = 0; w < 4; ++w) out.occlusion.push_back(computeOcclusion(out.spec, w, mode, settings.occlusionCellSize));
    out.truthJson = groundTruthJson(out.spec, settings, out.scan, out.occlusion);
    return out;
}

}  // namespace fenestra::synth
