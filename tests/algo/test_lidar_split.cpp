// LiDAR façade pipeline (issue 5, Peethambaran & Wang 2017 Sections 3, 4.1, 4.2) against the
// synthetic scanner's truth: floors and columns found, split lines within 5 cm RMSD, occluded
// windows restored by replication, and the document it produces editable.

#include "algo/lidar/alpha_shape.h"
#include "algo/lidar/facade_grid_document.h"
#include "algo/lidar/facade_split.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/lidar/wall_mapping.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"
#include "model/editing.h"
#include "model/error.h"
#include "model/project_file.h"
#include "model/session.h"
#include "scenes/lidar_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

using namespace fenestra;
using namespace fenestra::lidar;

namespace {

using scenes::gridBuilding;

struct Scan {
    synth::SynthOutput out;
    nlohmann::json truth;
};

Scan makeScan(double sigma, synth::OccluderPreset occ, std::size_t points = 150000, std::uint64_t seed = 1) {
    synth::SynthSettings s;
    s.scan.targetPoints = points;
    s.scan.sigma = sigma;
    s.scan.seed = seed;
    s.occluders = occ;
    Scan sc{synth::synthesize(gridBuilding(), s), {}};
    sc.truth = nlohmann::json::parse(sc.out.truthJson);
    return sc;
}

glm::dvec3 v3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// Truth lines (wall coordinates of truth wall `w`) expressed in our wall frame, through world space.
std::vector<double> truthInOurFrame(const Scan& sc, int w, const WallResult& ours, const glm::dvec3& cloudOrigin, bool vertical) {
    const auto& tw = sc.truth["walls"][w];
    const glm::dvec3 o = v3(tw["origin"]), u = v3(tw["u"]), v = v3(tw["v"]);
    std::vector<double> lines;
    if (vertical) {
        for (double l : tw["columnLines"]) lines.push_back(glm::dot(o + l * u - (cloudOrigin + ours.wall.frame.origin), ours.wall.frame.u));
    } else {
        const auto fl = tw["floorLines"].get<std::vector<double>>();
        for (std::size_t i = 1; i + 1 < fl.size(); ++i)
            lines.push_back(glm::dot(o + fl[i] * v - (cloudOrigin + ours.wall.frame.origin), ours.wall.frame.v));
    }
    return lines;
}

// RMSD between two sorted line sets of equal size (asserted by the caller).
double rmsd(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return a.empty() ? 0.0 : std::sqrt(s / static_cast<double>(a.size()));
}

PipelineResult runOn(const Scan& sc, int walls = 1, bool replicate = true, bool withMesh = true) {
    PipelineParams p;
    p.mapping.walls = walls;
    p.split.replicate = replicate;
    return runFacadeSplit(sc.out.scan.cloud, withMesh ? std::optional<Mesh>(sc.out.coarse) : std::nullopt, p);
}

void expectGridMatchesTruth(const Scan& sc, const PipelineResult& r, const char* what) {
    ASSERT_EQ(r.walls.size(), 1u);
    const WallResult& w = r.walls[0];
    EXPECT_NEAR(std::abs(glm::dot(w.wall.frame.normal, v3(sc.truth["walls"][0]["normal"]))), 1.0, 1e-3) << what;
    const auto tf = truthInOurFrame(sc, 0, w, sc.out.scan.cloud.origin, false);
    const auto tc = truthInOurFrame(sc, 0, w, sc.out.scan.cloud.origin, true);
    if (getenv("LIDAR_DUMP")) {
        std::printf("    boundary points %zu, minima %zu\n", w.grid.boundary.size(), w.grid.functions.minima.size());
        for (double l : w.grid.floorLines) std::printf("    found floor line %.3f\n", l);
        for (double l : w.grid.columnLines) std::printf("    found column line %.3f\n", l);
        for (const auto& row : sc.truth["walls"][0]["occlusion"]["mask"]) std::printf("    %s\n", row.get<std::string>().c_str());
    }
    ASSERT_EQ(w.grid.floorLines.size(), tf.size()) << what << ": every floor found";
    ASSERT_EQ(w.grid.columnLines.size(), tc.size()) << what << ": every column found";
    const double rf = rmsd(w.grid.floorLines, tf), rc = rmsd(w.grid.columnLines, tc);
    std::printf("[ lidar    ] %s: floor lines RMSD %.3f m, column lines RMSD %.3f m, %zu wall points, alpha %.3f\n", what, rf, rc,
                w.wall.points.size(), w.grid.alpha);
    for (std::size_t i = 0; i < tf.size(); ++i) std::printf("    floor line %.3f truth %.3f\n", w.grid.floorLines[i], tf[i]);
    if (getenv("LIDAR_DUMP"))
        for (double m : w.grid.functions.minima)
            std::printf("    minimum %.2f F=%.1f\n", m, w.grid.functions.horizontal[static_cast<std::size_t>(std::lround(m / 0.01))]);
    EXPECT_LT(rf, 0.05) << what;
    EXPECT_LT(rc, 0.05) << what;
}

}  // namespace

// ---- the pieces ------------------------------------------------------------------------------

TEST(LidarSplitFunctions, LocalMinimaAndZeroIntervals) {
    const std::vector<double> f{3, 2, 1, 1, 1, 2, 3, 2, 0, 4, 4, 5};
    const auto m = localMinima(f, 0.0, 1.0);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_DOUBLE_EQ(m[0], 3.0);  // centre of the plateau 2..4
    EXPECT_DOUBLE_EQ(m[1], 8.0);
    const std::vector<std::uint8_t> b{0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0};
    const auto z = zeroIntervalMedians(b, 10.0, 0.5);
    ASSERT_EQ(z.size(), 2u);  // the ends are not between 1→0 and 0→1
    EXPECT_DOUBLE_EQ(z[0], 10.0 + 0.5 * 5);
    EXPECT_DOUBLE_EQ(z[1], 10.0 + 0.5 * 8.5);
}

TEST(LidarSplitFunctions, Equation1And2) {
    // One point at y = 1: F(L_H) = 1 − |y_L − 1| / h inside ±h/2, 0 outside.
    const auto f = horizontalSplittingFunction({1.0}, 2.0, 0.0, 0.01, 301);
    EXPECT_NEAR(f[100], 1.0, 1e-12);
    EXPECT_NEAR(f[150], 0.75, 1e-12);
    EXPECT_NEAR(f[200], 0.5, 1e-12);
    EXPECT_EQ(f[201], 0.0);
    const auto b = verticalSplittingFunction({1.0}, 0.3, 0.0, 0.01, 301);
    EXPECT_EQ(b[84], 0);
    EXPECT_EQ(b[85], 1);
    EXPECT_EQ(b[115], 1);
    EXPECT_EQ(b[116], 0);
}

TEST(LidarSplitFunctions, MutualInformation) {
    std::vector<int> a, b, c;
    for (int i = 0; i < 400; ++i) {
        a.push_back(i % 2);
        b.push_back(i % 2);
        c.push_back((i / 2) % 2);
    }
    EXPECT_NEAR(mutualInformation(a, b), std::log(2.0), 1e-9);  // identical: MI = entropy
    EXPECT_NEAR(mutualInformation(a, c), 0.0, 1e-9);            // independent
}

TEST(LidarAlphaShape, FindsTheHoleOutline) {
    // A 4 × 4 m grid of points every 5 cm with a 1 × 1 m hole in the middle.
    std::vector<glm::dvec2> pts;
    for (int i = 0; i <= 80; ++i)
        for (int j = 0; j <= 80; ++j) {
            const double x = i * 0.05, y = j * 0.05;
            if (x > 1.5 && x < 2.5 && y > 1.5 && y < 2.5) continue;
            pts.push_back({x + 1e-4 * ((i * 7 + j) % 5), y + 1e-4 * ((i + 3 * j) % 7)});
        }
    const auto b = alphaShapeBoundary(pts, 0.1);
    int hole = 0, outer = 0, other = 0;
    for (auto i : b) {
        const glm::dvec2 p = pts[i];
        const bool nearHole = p.x > 1.4 && p.x < 2.6 && p.y > 1.4 && p.y < 2.6;
        const bool nearOuter = p.x < 0.06 || p.x > 3.94 || p.y < 0.06 || p.y > 3.94;
        (nearHole ? hole : nearOuter ? outer : other)++;
    }
    EXPECT_GT(hole, 60);   // ~4 × 20 points around the hole
    EXPECT_GT(outer, 300); // ~4 × 80 on the outline
    EXPECT_EQ(other, 0);
    EXPECT_THROW(alphaShapeBoundary(pts, 0.0), InvalidArgumentError);

    // The same grid without jitter: every grid square is co-circular (ties for the Delaunay
    // predicates), every outline point lies on a straight hull edge. Each of the 320 outer-ring points
    // and only ring points are boundary; the hole ring is 4 × 20 points less 3 at each corner (triangles
    // cutting the corner have circumradius 0.079 m < alpha, so the corner is inside): 68, as CGAL's
    // Alpha_shape_2 gives.
    std::vector<glm::dvec2> exact;
    for (int i = 0; i <= 80; ++i)
        for (int j = 0; j <= 80; ++j)
            if (!(i > 30 && i < 50 && j > 30 && j < 50)) exact.push_back({i * 0.05, j * 0.05});
    hole = outer = other = 0;
    for (auto i : alphaShapeBoundary(exact, 0.1)) {
        const glm::dvec2 p = exact[i];
        const bool nearHole = p.x > 1.45 && p.x < 2.55 && p.y > 1.45 && p.y < 2.55;
        const bool nearOuter = p.x < 0.01 || p.x > 3.99 || p.y < 0.01 || p.y > 3.99;
        (nearHole ? hole : nearOuter ? outer : other)++;
    }
    EXPECT_EQ(outer, 320);
    EXPECT_GE(hole, 64);
    EXPECT_LE(hole, 72);
    EXPECT_EQ(other, 0);
}

// ---- synthetic scans -------------------------------------------------------------------------

TEST(LidarFacadeSplit, CleanScanGivesTheTruthGrid) {
    const Scan sc = makeScan(0.0, synth::OccluderPreset::None);
    expectGridMatchesTruth(sc, runOn(sc), "sigma 0");
}

TEST(LidarFacadeSplit, NoisyScansUpTo5cm) {
    for (double sigma : {0.02, 0.05}) {
        const Scan sc = makeScan(sigma, synth::OccluderPreset::None, 150000, 7);
        char what[64];
        std::snprintf(what, sizeof what, "sigma %.2f", sigma);
        expectGridMatchesTruth(sc, runOn(sc), what);
    }
}

namespace {

struct WindowMatch {
    int occluded = 0;         // truth windows of wall 0 at least half inside occluded mask cells
    int occludedFound = 0;    // … matched by a detected opening (IoU > 0.5)
    int visible = 0, visibleFound = 0;
    int replicatedUsed = 0;   // matches that came from replication
};

double iou(double ax0, double ay0, double ax1, double ay1, double bx0, double by0, double bx1, double by1) {
    const double ix = std::max(0.0, std::min(ax1, bx1) - std::max(ax0, bx0)), iy = std::max(0.0, std::min(ay1, by1) - std::max(ay0, by0));
    const double inter = ix * iy, uni = (ax1 - ax0) * (ay1 - ay0) + (bx1 - bx0) * (by1 - by0) - inter;
    return uni > 0 ? inter / uni : 0.0;
}

WindowMatch matchWindows(const Scan& sc, const PipelineResult& r) {
    const auto& tw = sc.truth["walls"][0];
    const WallResult& w = r.walls[0];
    const glm::dvec3 off = v3(tw["origin"]) - (sc.out.scan.cloud.origin + w.wall.frame.origin);
    const double dx = glm::dot(off, w.wall.frame.u), dy = glm::dot(off, w.wall.frame.v);
    const auto& occ = tw["occlusion"];
    const double cell = occ["cellSize"].get<double>(), H = tw["height"].get<double>();
    const auto mask = occ["mask"].get<std::vector<std::string>>();
    auto occluded = [&](double u, double v) {
        const long c = static_cast<long>(u / cell), row = static_cast<long>((H - v) / cell);
        if (row < 0 || row >= static_cast<long>(mask.size()) || c < 0 || c >= static_cast<long>(mask[row].size())) return false;
        return mask[row][c] == '#' || mask[row][c] == '+';
    };
    WindowMatch m;
    for (const auto& win : tw["windows"]) {
        const double u0 = win["u"], v0 = win["v"], u1 = u0 + win["width"].get<double>(), v1 = v0 + win["height"].get<double>();
        int in = 0, all = 0;
        for (double u = u0 + 0.05; u < u1; u += 0.1)
            for (double v = v0 + 0.05; v < v1; v += 0.1) {
                ++all;
                in += occluded(u, v);
            }
        const bool isOcc = in * 2 >= all;
        bool found = false, fromReplica = false;
        for (const FloorRow& f : w.grid.floors)
            for (const Opening2D& o : f.openings)
                if (iou(u0 + dx, v0 + dy, u1 + dx, v1 + dy, o.x0, o.y0, o.x1, o.y1) > 0.5) {
                    found = true;
                    fromReplica = fromReplica || o.replicated;
                }
        (isOcc ? m.occluded : m.visible)++;
        if (found) (isOcc ? m.occludedFound : m.visibleFound)++;
        if (found && isOcc && fromReplica) ++m.replicatedUsed;
    }
    return m;
}

}  // namespace

TEST(LidarFacadeSplit, OccludedWindowsAreRestoredByReplication) {
    // The paper's Fig. 16: trees and a car hide 25 % of wall 0.
    const Scan sc = makeScan(0.02, synth::OccluderPreset::Paper, 150000, 3);
    const double occluded = sc.truth["walls"][0]["occlusion"]["occludedFraction"].get<double>();
    EXPECT_NEAR(occluded, 0.25, 0.02);
    const PipelineResult r = runOn(sc);
    expectGridMatchesTruth(sc, r, "25% occluded, sigma 0.02");
    PipelineParams noRep;
    noRep.split.replicate = false;
    const PipelineResult plain = runFacadeSplit(sc.out.scan.cloud, sc.out.coarse, noRep);
    const WindowMatch with = matchWindows(sc, r), without = matchWindows(sc, plain);
    int replicatedFloors = 0;
    for (const FloorRow& f : r.walls[0].grid.floors) {
        replicatedFloors += f.replicated;
        std::printf("    floor %.2f..%.2f conf %.2f (sim %.2f cov %.2f) size %.1f m2 %s, %d tiles replicated, %zu openings\n", f.bottom, f.top,
                    f.confidence, f.sim, f.coverage, f.size, f.replicated ? "REPLICATED" : "", f.replicatedTiles, f.openings.size());
    }
    std::printf("[ lidar    ] occluded windows %d: found %d with replication, %d without; visible %d: found %d / %d\n", with.occluded,
                with.occludedFound, without.occludedFound, with.visible, with.visibleFound, without.visibleFound);
    ASSERT_GT(with.occluded, 0);
    EXPECT_GE(replicatedFloors, 1);
    EXPECT_EQ(with.occludedFound, with.occluded) << "every occluded window restored";
    EXPECT_LT(without.occludedFound, with.occluded) << "without replication some are missing (the test can fail)";
    EXPECT_GT(with.replicatedUsed, 0);
    EXPECT_GE(with.visibleFound, with.visible * 9 / 10);
}

// ---- the document ------------------------------------------------------------------------------

TEST(LidarFacadeDocument, WallBecomesAnEditableFacade) {
    const Scan sc = makeScan(0.02, synth::OccluderPreset::None, 100000, 5);
    const PipelineResult r = runOn(sc);
    const auto dir = std::filesystem::temp_directory_path() / "fenestra_lidar_doc_test";
    std::filesystem::create_directories(dir);
    Session s;
    const std::string empty = canonicalDump(s.document());
    const auto roots = addWallFacades(s.undoStack(), r, sc.out.scan.cloud, (dir / "p.fenestra").string(), "wall");
    ASSERT_EQ(roots.size(), 1u);
    EXPECT_EQ(s.undoStack().size(), 1u) << "one undo step";
    Document& doc = s.document();
    const Facade& f = doc.facades()[0];
    // The façade's photo is the wall's raster, written beside the project at the façade's size.
    const ImageRgb8 raster = loadImage((dir / "p_wall_0.png").string());
    EXPECT_EQ(raster.width, f.imageWidth);
    EXPECT_EQ(raster.height, f.imageHeight);
    ASSERT_TRUE(f.wallFrame.has_value());
    EXPECT_NEAR(f.metresPerUnit, 0.02, 1e-12);
    // Pixel (0, imageHeight) is the wall's lower-left corner: the frame origin.
    const glm::dvec3 ll = f.wallFrame->origin + (f.wallFrame->heightMetres - f.imageHeight * f.metresPerUnit) * f.wallFrame->v;
    EXPECT_LT(glm::length(ll - (sc.out.scan.cloud.origin + r.walls[0].wall.frame.origin)), 1e-9);
    const Shape& root = doc.tree().shape(roots[0]);
    ASSERT_EQ(root.children.size(), 5u) << "five floors";
    for (NodeId fl : root.children) {
        EXPECT_EQ(doc.tree().shape(fl).children.size(), 6u) << "six tiles per floor";
        EXPECT_EQ(doc.tree().shape(fl).attributes.extra.count("kind"), 1u);
    }
    // Sync-group of the tiles of column 2 on every floor: splitting one window tile splits all of them.
    std::vector<NodeId> tiles;
    for (NodeId fl : root.children) tiles.push_back(doc.tree().shape(fl).children[2]);
    const GroupId g = createSyncGroup(s.undoStack(), "column 2", tiles);
    const std::string beforeMove = canonicalDump(doc);
    const Rect t1 = doc.tree().shape(tiles[1]).rect;
    splitAt(s.undoStack(), tiles[1], SplitDirection::Horizontal, t1.y + 0.25 * t1.h, SyncScope{g});
    for (NodeId t : tiles) {
        ASSERT_EQ(doc.tree().shape(t).children.size(), 2u);
        const Rect tr = doc.tree().shape(t).rect;
        EXPECT_NEAR(doc.tree().splitPositions(t)[0], tr.y + 0.25 * tr.h, 1e-6);
    }
    // A wrong floor line moved by hand, then undone.
    const double y0 = doc.tree().splitPositions(roots[0])[0];
    moveSplitLine(s.undoStack(), roots[0], 0, y0 - 5.0);
    EXPECT_NEAR(doc.tree().splitPositions(roots[0])[0], y0 - 5.0, 1e-9);
    s.undoStack().undo();
    s.undoStack().undo();
    EXPECT_EQ(canonicalDump(doc), beforeMove);
    // The project round-trips and the whole import is one undo step.
    saveProject(doc, (dir / "p.fenestra").string());
    EXPECT_EQ(canonicalDump(*loadProject((dir / "p.fenestra").string())), canonicalDump(doc));
    s.undoStack().undo();
    s.undoStack().undo();
    EXPECT_EQ(canonicalDump(doc), empty);
    std::filesystem::remove_all(dir);
}

// ---- the bundled sample (assets/scans, what scripts/run.sh splits) ------------------------------

TEST(LidarBundledSample, GivesTheTruthGrid) {
    const std::filesystem::path dir = std::filesystem::path(FENESTRA_SOURCE_DIR) / "assets" / "scans";
    const PointCloud cloud = readPointCloud((dir / "scan.ply").string());
    const Mesh mesh = mergeCoplanarFaces(readMesh((dir / "coarse.obj").string()));
    Scan sc;
    sc.truth = nlohmann::json::parse(readFile((dir / "truth.json").string()));
    const PipelineResult r = runFacadeSplit(cloud, mesh, PipelineParams{});
    ASSERT_EQ(r.walls.size(), 1u);
    const WallResult& w = r.walls[0];
    if (const char* dump = getenv("LIDAR_DUMP_DIR")) {
        const std::string base = std::string(dump) + "/sample";
        if (FILE* f = std::fopen((base + "_points.txt").c_str(), "w")) {
            for (const auto& q : w.wall.points) std::fprintf(f, "%.3f %.3f\n", q.x, q.y);
            std::fclose(f);
        }
        if (FILE* f = std::fopen((base + "_boundary.txt").c_str(), "w")) {
            for (const auto& q : w.grid.boundary) std::fprintf(f, "%.3f %.3f\n", q.x, q.y);
            std::fclose(f);
        }
        if (FILE* f = std::fopen((base + "_F.txt").c_str(), "w")) {
            for (std::size_t i = 0; i < w.grid.functions.horizontal.size(); ++i)
                std::fprintf(f, "%.2f %.3f\n", i * w.grid.functions.step, w.grid.functions.horizontal[i]);
            std::fclose(f);
        }
        if (FILE* f = std::fopen((base + "_boxes.txt").c_str(), "w")) std::fclose(f);
    }
    // Column truth: the truth's column lines (midway between opening columns). Floor truth: midway
    // between the rows of openings — the default building's windows are not centred in their floors
    // (sill 0.9 m, head 0.5 m under the slab), so the slab levels in floorLines are 0.2 m from the
    // middle of the gaps, where Section 4.2's minima of F(L_H) put the split lines.
    const auto tc = truthInOurFrame(sc, 0, w, cloud.origin, true);
    const auto& tw = sc.truth["walls"][0];
    std::vector<std::pair<double, double>> rows;
    for (const char* kind : {"windows", "doors"})
        for (const auto& o : tw[kind]) rows.push_back({o["v"].get<double>(), o["v"].get<double>() + o["height"].get<double>()});
    std::sort(rows.begin(), rows.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& row : rows) {
        if (!merged.empty() && row.first <= merged.back().second) merged.back().second = std::max(merged.back().second, row.second);
        else merged.push_back(row);
    }
    std::vector<double> tf;
    const glm::dvec3 to = v3(tw["origin"]), tv = v3(tw["v"]);
    for (std::size_t k = 0; k + 1 < merged.size(); ++k)
        tf.push_back(glm::dot(to + 0.5 * (merged[k].second + merged[k + 1].first) * tv - (cloud.origin + w.wall.frame.origin), w.wall.frame.v));
    for (double l : w.grid.floorLines) std::printf("    found floor line %.3f\n", l);
    for (double l : w.grid.columnLines) std::printf("    found column line %.3f\n", l);
    ASSERT_EQ(w.grid.floorLines.size(), tf.size()) << "every floor of the sample found";
    ASSERT_EQ(w.grid.columnLines.size(), tc.size()) << "every column line of the sample found";
    const double rf = rmsd(w.grid.floorLines, tf), rc = rmsd(w.grid.columnLines, tc);
    std::printf("[ lidar    ] bundled sample: floor lines RMSD %.3f m, column lines RMSD %.3f m, %zu wall points\n", rf, rc, w.wall.points.size());
    EXPECT_LT(rf, 0.05);
    EXPECT_LT(rc, 0.05);
    // The columns hidden on every floor come from completeColumns: without it they are lost.
    PipelineParams plain;
    plain.split.completeColumns = false;
    const PipelineResult without = runFacadeSplit(cloud, mesh, plain);
    EXPECT_LT(without.walls[0].grid.columnLines.size(), tc.size());
}
