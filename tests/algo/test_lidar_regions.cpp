// Issue 11 on synthetic street scans with a known answer (truth.json of the synthetic scanner):
// a gabled / stepped shop-front wall is split into regions with their own floors and columns, so every
// element gets its own leaf tile; and enhance on a tall windowless ground floor under a tree crown
// places exactly the true windows (replication only with evidence, aligned to its own row).

#include "algo/lidar/enhance_pipeline.h"
#include "algo/lidar/facade_split.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/point_cloud_io.h"
#include "model/coded_mesh.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

using namespace fenestra;
using namespace fenestra::lidar;

namespace {

synth::SynthOutput scanOf(const synth::BuildingSpec& b, synth::OccluderPreset occ, double occlusion, std::size_t points, std::uint64_t seed) {
    synth::SynthSettings s;
    s.scan.targetPoints = points;
    s.scan.sigma = 0.01;
    s.scan.seed = seed;
    s.occluders = occ;
    if (occ == synth::OccluderPreset::Paper) s.occlusionTarget = occlusion;
    return synth::synthesize(b, s);
}

glm::dvec3 v3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// The truth openings (`key` = "windows" or "doors") of truth wall `w` as boxes in our wall frame.
std::vector<Opening2D> truthBoxes(const nlohmann::json& truth, int w, const char* key, const WallFrame2D& ours, const glm::dvec3& cloudOrigin) {
    const auto& tw = truth["walls"][w];
    const glm::dvec3 o = v3(tw["origin"]), u = v3(tw["u"]), v = v3(tw["v"]);
    auto toOurs = [&](double a, double b) {
        const glm::dvec3 p = o + a * u + b * v - (cloudOrigin + ours.origin);
        return glm::dvec2(glm::dot(p, ours.u), glm::dot(p, ours.v));
    };
    std::vector<Opening2D> out;
    for (const auto& e : tw[key]) {
        const double a = e["u"].get<double>(), b = e["v"].get<double>();
        const glm::dvec2 p0 = toOurs(a, b), p1 = toOurs(a + e["width"].get<double>(), b + e["height"].get<double>());
        out.push_back({std::min(p0.x, p1.x), std::min(p0.y, p1.y), std::max(p0.x, p1.x), std::max(p0.y, p1.y), false, -1});
    }
    return out;
}

// The truth column lines of truth wall `w` (metres along its u) in our wall frame.
std::vector<double> truthColumnLines(const nlohmann::json& truth, int w, const WallFrame2D& ours, const glm::dvec3& cloudOrigin) {
    const auto& tw = truth["walls"][w];
    const glm::dvec3 o = v3(tw["origin"]), u = v3(tw["u"]);
    std::vector<double> out;
    for (double l : tw["columnLines"]) out.push_back(glm::dot(o + l * u - (cloudOrigin + ours.origin), ours.u));
    return out;
}

// Truth wall `w`'s windows and doors.
std::vector<Opening2D> truthElements(const nlohmann::json& truth, int w, const WallFrame2D& ours, const glm::dvec3& cloudOrigin) {
    std::vector<Opening2D> all = truthBoxes(truth, w, "windows", ours, cloudOrigin);
    const std::vector<Opening2D> doors = truthBoxes(truth, w, "doors", ours, cloudOrigin);
    all.insert(all.end(), doors.begin(), doors.end());
    return all;
}

const FaceCode kRecess{SculptOp::Difference, 0.25, 0.0, SculptDirection::Into};

// The gabled-shops street's three opening sizes (building_spec.cpp: windows, shop windows, doors).
std::vector<CodedPlanarMesh> gabledShopsTemplates() {
    return {rectangleTemplate("window", 1.2, 1.6, {kRecess}), rectangleTemplate("shop", 2.2, 2.4, {kRecess}), rectangleTemplate("door", 1.2, 2.5, {kRecess})};
}

// enhance on the gabled-shops street scanned at `occlusion` (paper occluders, 200 k points) with those templates.
struct EnhancedScan {
    synth::SynthOutput scan;
    nlohmann::json truth;
    EnhanceResult result;
};
// A seed and the placements it gets right and off (what a test asserts).
struct Case {
    std::uint64_t seed;
    int right, off;
};

EnhancedScan enhanceGabledShops(double occlusion, std::uint64_t seed, const std::vector<CodedPlanarMesh>& ts) {
    EnhancedScan e{scanOf(synth::gabledShopsBuilding(), synth::OccluderPreset::Paper, occlusion, 200000, seed), {}, {}};
    e.truth = nlohmann::json::parse(e.scan.truthJson);
    e.result = runEnhance(e.scan.scan.cloud, e.scan.coarse, ts, EnhanceParams{});
    return e;
}

// Placements of one wall against the truth boxes: right = every hole-box edge within 0.1 m of a not yet
// matched truth box (matchPlacementsToBoxes; so of the right size: the sample's window and shop window
// differ by 1.2 m in width); anything else is off (a phantom, a wrong template or position).
struct Score {
    int right = 0, off = 0, replicated = 0;
    int replicatedOff = 0;  // of the off ones, those replication put there
};
Score score(const std::vector<WallPlacement>& ps, const std::vector<CodedPlanarMesh>& ts, const std::vector<Opening2D>& truth) {
    std::vector<TemplatePlacement> tp;
    for (const WallPlacement& wp : ps) tp.push_back(wp.placement);
    std::vector<Box2> boxes;
    for (const Opening2D& o : truth) boxes.push_back({o.x0, o.y0, o.x1, o.y1});
    Score s;
    const std::vector<int> m = matchPlacementsToBoxes(tp, ts, boxes, 0.1);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        s.replicated += ps[i].placement.replicated;
        (m[i] >= 0 ? s.right : s.off) += 1;
        s.replicatedOff += ps[i].placement.replicated && m[i] < 0;
    }
    return s;
}

}  // namespace

// Left a two-storey house (wall cut out above 7.2 m), a three-storey gable in the middle, a set-back
// on the right (cut out above 10.4 m), a shop front of doors and shop windows below: the outline steps
// twice, so three regions, each with its own floors; every window (the gable's two included) and every
// door alone in its leaf tile, and the JSON tiles say so too.
TEST(LidarRegions, GabledShopFrontEveryElementInItsOwnTile) {
    const synth::SynthOutput sc = scanOf(synth::gabledShopsBuilding(), synth::OccluderPreset::None, 0.0, 150000, 5);
    const nlohmann::json truth = nlohmann::json::parse(sc.truthJson);
    PipelineParams p;
    const PipelineResult r = runFacadeSplit(sc.scan.cloud, sc.coarse, p);
    ASSERT_EQ(r.walls.size(), 1u);
    const WallResult& w = r.walls[0];
    std::vector<Opening2D> windows = truthBoxes(truth, 0, "windows", w.wall.frame, sc.scan.cloud.origin);
    const std::vector<Opening2D> doors = truthBoxes(truth, 0, "doors", w.wall.frame, sc.scan.cloud.origin);
    ASSERT_EQ(windows.size(), 4u + 8u + 5u + 2u) << "shop windows, first floor, second floor, gable";
    ASSERT_EQ(doors.size(), 4u);
    std::vector<Opening2D> gable;
    for (const Opening2D& o : windows)
        if (o.y0 > 10.4) gable.push_back(o);
    ASSERT_EQ(gable.size(), 2u);
    std::vector<Opening2D> all = windows;
    all.insert(all.end(), doors.begin(), doors.end());
    const int alone = elementsAloneInTiles(w.grid, all), gableAlone = elementsAloneInTiles(w.grid, gable);
    std::printf("[ regions  ] %zu regions:", w.grid.regions.size());
    for (const FacadeRegion& g : w.grid.regions) std::printf(" [%.2f, %.2f] top %.2f (%d floors)", g.x0, g.x1, g.top, g.floorCount);
    std::printf("; %zu tiles, %d of %zu elements alone, gable %d of 2\n", w.grid.tiles().size(), alone, all.size(), gableAlone);
    ASSERT_EQ(w.grid.regions.size(), 3u);
    EXPECT_NEAR(w.grid.regions[0].top, 7.2, 0.3);
    EXPECT_NEAR(w.grid.regions[1].top, 13.4, 0.3);
    EXPECT_NEAR(w.grid.regions[2].top, 10.4, 0.3);
    EXPECT_EQ(gableAlone, 2) << "every gable window its own tile";
    EXPECT_EQ(alone, static_cast<int>(all.size())) << "every element its own tile";

    // The report's tiles are the grid's leaves, in the wall frame.
    const nlohmann::json j = pipelineToJson(r, sc.scan.cloud.origin);
    const auto& tiles = j["walls"][0]["tiles"];
    ASSERT_EQ(tiles.size(), w.grid.tiles().size());
    const std::vector<int> of = tilesOfElements(w.grid, gable);
    for (std::size_t i = 0; i < gable.size(); ++i) {
        ASSERT_GE(of[i], 0);
        const auto& t = tiles[static_cast<std::size_t>(of[i])];
        const double cx = 0.5 * (gable[i].x0 + gable[i].x1), cy = 0.5 * (gable[i].y0 + gable[i].y1);
        EXPECT_TRUE(t["u0"].get<double>() <= cx && cx < t["u1"].get<double>() && t["v0"].get<double>() <= cy && cy < t["v1"].get<double>());
        EXPECT_EQ(t["region"], 1) << "the gable is the middle region";
    }
}

// The street case: a windowless 6.6 m ground floor, five rows of ten 1.3 × 1.8 m windows and a
// quarter of the wall hidden by trees and a car. Enhance must place exactly the 50 windows, each with the
// window template and within 0.1 m of the truth, none in the blank ground floor.
TEST(EnhanceEvidence, TallGroundFloorUnderTreesPlacesExactlyTheTrueWindows) {
    const synth::SynthOutput sc = scanOf(synth::tallGroundFloorBuilding(), synth::OccluderPreset::Paper, 0.25, 200000, 7);
    const nlohmann::json truth = nlohmann::json::parse(sc.truthJson);
    const std::vector<CodedPlanarMesh> ts{rectangleTemplate("window", 1.3, 1.8, {kRecess}), rectangleTemplate("small", 0.9, 1.1, {kRecess}),
                                          rectangleTemplate("wide", 2.4, 1.8, {kRecess})};
    EnhanceParams p;
    const EnhanceResult r = runEnhance(sc.scan.cloud, sc.coarse, ts, p);
    ASSERT_GE(r.split.walls.size(), 1u);
    const WallResult& w = r.split.walls[0];
    const std::vector<Opening2D> windows = truthBoxes(truth, 0, "windows", w.wall.frame, sc.scan.cloud.origin);
    ASSERT_EQ(windows.size(), 50u);
    const Score placed = score(r.placements[0], ts, windows);
    int wrongTemplate = 0;
    for (const WallPlacement& wp : r.placements[0]) wrongTemplate += wp.templateName != "window";
    const int matched = placed.right, phantoms = placed.off, replicated = placed.replicated;
    std::printf("[ evidence ] %zu placements (%d replicated) for 50 windows: %d within 0.1 m, %d off or phantom, %d with another template\n",
                r.placements[0].size(), replicated, matched, phantoms, wrongTemplate);
    for (const FloorRow& f : w.grid.floors)
        std::printf("    floor [%.2f, %.2f] %s, %zu column lines, %zu openings: %s\n", f.bottom, f.top, toString(f.kind), f.columnLines.size(),
                    f.openings.size(), f.replication.c_str());
    if (const char* dump = std::getenv("LIDAR_DUMP_DIR")) {  // for looking at the scan: wall points and boundary
        if (FILE* f = std::fopen((std::string(dump) + "/tall_points.txt").c_str(), "w")) {
            for (const auto& q : w.wall.points) std::fprintf(f, "%.3f %.3f\n", q.x, q.y);
            std::fclose(f);
        }
        if (FILE* f = std::fopen((std::string(dump) + "/tall_boundary.txt").c_str(), "w")) {
            for (const auto& q : w.grid.boundary) std::fprintf(f, "%.3f %.3f\n", q.x, q.y);
            std::fclose(f);
        }
    }
    EXPECT_EQ(r.placements[0].size(), 50u);
    EXPECT_EQ(matched, 50);
    EXPECT_EQ(phantoms, 0);
    EXPECT_EQ(wrongTemplate, 0);
    EXPECT_GT(replicated, 0) << "the crowns hide windows: some placements come from replication";
}

// The bundled sample (assets/scans, what scripts/run.sh enhances with the sample's two templates):
// before issue 11, 19 placements for its 29 windows and 1 door, 18 right. The tree crowns and stacked
// balconies hide two window columns on every floor, the car and crowns three shop windows: the rows imply
// them. The door has no template and gets none. The shop window behind the car was left unplaced until a
// tile counted as occluded only relative to the confident floor's, which the car hides too (27 of 29).
TEST(EnhanceEvidence, BundledSampleRowsImplyTheHiddenWindowsAndNothingElse) {
    const std::string src = FENESTRA_SOURCE_DIR;
    const PointCloud cloud = readPointCloud(src + "/assets/scans/scan.ply");
    const Mesh coarse = readMesh(src + "/assets/scans/coarse.obj");
    std::ifstream in(src + "/assets/scans/truth.json");
    const nlohmann::json truth = nlohmann::json::parse(in);
    const std::vector<CodedPlanarMesh> ts{readCodedMesh(src + "/assets/templates/sample_window.offc"), readCodedMesh(src + "/assets/templates/sample_shop.offc")};
    const EnhanceResult r = runEnhance(cloud, coarse, ts, EnhanceParams{});
    const WallResult& w = r.split.walls[0];
    const std::vector<Opening2D> windows = truthBoxes(truth, 0, "windows", w.wall.frame, cloud.origin);
    ASSERT_EQ(windows.size(), 29u);
    const Score sc = score(r.placements[0], ts, windows);
    std::printf("[ evidence ] bundled sample: %zu placements (%d replicated), %d of 29 windows right, %d off\n", r.placements[0].size(), sc.replicated,
                sc.right, sc.off);
    EXPECT_EQ(sc.right, 29);
    EXPECT_EQ(sc.off, 0) << "no phantom, no wrong template";
}

// The same street with 40 % of the wall hidden: two crowns hide three window columns each on every floor,
// up to the wall's top. The column lines come from the pitch of the seen columns (a blank ground floor lends
// none, a shadow's margin counts as unseen), every row implies its hidden windows, and a hidden column that
// reaches the top is wall, not sky, where the row was scanned on both sides. Before: 1 of 9 column lines,
// 20 placements, 15 right. A trunk's shadow in the blank ground floor took the small template (1 off) until
// its box ran on to the ground like a door's (0.6 × 2.3 m: no template within the AE limit).
TEST(EnhanceEvidence, TallGroundFloorUnderDenseTreesKeepsEveryColumn) {
    const synth::SynthOutput sc = scanOf(synth::tallGroundFloorBuilding(), synth::OccluderPreset::Paper, 0.4, 200000, 7);
    const nlohmann::json truth = nlohmann::json::parse(sc.truthJson);
    const std::vector<CodedPlanarMesh> ts{rectangleTemplate("window", 1.3, 1.8, {kRecess}), rectangleTemplate("small", 0.9, 1.1, {kRecess}),
                                          rectangleTemplate("wide", 2.4, 1.8, {kRecess})};
    const EnhanceResult r = runEnhance(sc.scan.cloud, sc.coarse, ts, EnhanceParams{});
    ASSERT_GE(r.split.walls.size(), 1u);
    const WallResult& w = r.split.walls[0];
    const std::vector<Opening2D> windows = truthBoxes(truth, 0, "windows", w.wall.frame, sc.scan.cloud.origin);
    ASSERT_EQ(windows.size(), 50u);
    const std::vector<double> tc = truthColumnLines(truth, 0, w.wall.frame, sc.scan.cloud.origin);
    int matchedColumns = 0;
    const double rc = matchedLineRmsd(w.grid.columnLines, tc, matchedColumns);
    const Score s = score(r.placements[0], ts, windows);
    std::printf("[ evidence ] 40 %% hidden: %zu column lines (%d of %zu matched, RMSD %.3f m), %d of 50 windows alone, %zu placements (%d replicated): "
                "%d right, %d off\n",
                w.grid.columnLines.size(), matchedColumns, tc.size(), rc, elementsAloneInTiles(w.grid, windows), r.placements[0].size(), s.replicated,
                s.right, s.off);
    EXPECT_EQ(w.grid.columnLines.size(), 9u);
    EXPECT_EQ(matchedColumns, 9);
    EXPECT_LE(rc, 0.05);
    EXPECT_EQ(elementsAloneInTiles(w.grid, windows), 50);
    EXPECT_EQ(s.right, 50);
    EXPECT_EQ(s.off, 0);
}

// The gabled shop street with a quarter of the wall hidden (crowns over both steps of the outline, so one
// region; the car and crowns over the shop front). Two ways replication invented windows here (tuning seeds
// 5 and 16): (1) the shop band's two end doors, whose lower 0.5 m of outline the hull-distance rule drops,
// passed as window-like evidence (1.2 × 1.95 m against the confident floor's 1.2 × 1.6 m), so every hidden
// tile of the shop band got a window (6 off on seed 16); (2) a column line 2 cm left of the step above the
// left house or the set-back put a sliver of the gable's wall inside the next tile, whose sky then counted
// as wall above a hidden tile (3 off on seed 5). Now an opening whose outline continues into the hull band
// is no evidence, and wall above a tile is looked for over its middle half. And the end doors themselves
// took the window template at 0.9-2.5 m (2 off on seed 16): a cut opening's box now runs on down to the
// wall's bottom edge, whose edge closes its cluster, and a row's doors and shop windows get a line each in
// the layout regularisation, so both doors take the door template within 0.1 m.
TEST(EnhanceEvidence, GabledShopsUnderTreesNoWindowInTheShopBandOrTheSky) {
    const std::vector<CodedPlanarMesh> ts = gabledShopsTemplates();
    for (const Case c : {Case{5, 15, 0}, Case{16, 17, 0}}) {
        const EnhancedScan e = enhanceGabledShops(0.25, c.seed, ts);
        const synth::SynthOutput& sc = e.scan;
        const nlohmann::json& truth = e.truth;
        const EnhanceResult& r = e.result;
        ASSERT_GE(r.split.walls.size(), 1u);
        const WallResult& w = r.split.walls[0];
        const std::vector<Opening2D> all = truthElements(truth, 0, w.wall.frame, sc.scan.cloud.origin);
        ASSERT_EQ(all.size(), 23u);
        const Score s = score(r.placements[0], ts, all);
        std::printf("[ evidence ] gabled-shops 25 %% seed %llu: %zu placements (%d replicated), %d right, %d off (%d of them replicated)\n",
                    static_cast<unsigned long long>(c.seed), r.placements[0].size(), s.replicated, s.right, s.off, s.replicatedOff);
        for (const FloorRow& f : w.grid.floors) std::printf("    floor [%.2f, %.2f]: %s\n", f.bottom, f.top, f.replication.c_str());
        EXPECT_EQ(s.right, c.right) << "seed " << c.seed;
        EXPECT_EQ(s.off, c.off) << "seed " << c.seed;
        EXPECT_EQ(s.replicatedOff, 0) << "seed " << c.seed << ": replication invented or misplaced a window";
        ASSERT_FALSE(w.grid.floors.empty());
        EXPECT_EQ(w.grid.floors[0].replicatedTiles, 0) << "seed " << c.seed << ": the shop band's visible part shows no window-like opening";
    }
}

// Column completion under a crown (tuning seeds 6 and 10 at 25 %): a window run on the confident floor that
// ran on 1.2 m into a crown's shadow (the crown's outline beside the dropped boundary points) kept the
// stretch beside it out of the pitch rule, so one line at 6.57 m stood for the two at 3 and 6 m (and none at
// 9 m) on seed 6; on seed 10 a 0.2 m piece of a crown's outline lent by a donor floor stood between two
// lines at 14.79 / 15.66 m for the one at 15 m, and two replicated windows on each side were 0.17-0.33 m off.
// Now a run ending at an unseen stretch is the element's width from its far edge (or unseen as a whole when
// it is narrower), taken only when the seen runs are then regular: every truth column line within 0.05 m.
TEST(EnhanceEvidence, GabledShopsUnderTreesColumnLinesFromThePitchBesideACrown) {
    const std::vector<CodedPlanarMesh> ts = gabledShopsTemplates();
    for (const Case c : {Case{6, 14, 2}, Case{10, 15, 2}}) {
        const EnhancedScan e = enhanceGabledShops(0.25, c.seed, ts);
        ASSERT_GE(e.result.split.walls.size(), 1u);
        const WallResult& w = e.result.split.walls[0];
        const std::vector<double> tc = truthColumnLines(e.truth, 0, w.wall.frame, e.scan.scan.cloud.origin);
        int matched = 0;
        const double rc = matchedLineRmsd(w.grid.columnLines, tc, matched);
        double worst = 0;
        for (double t : tc) {
            double d = 1e9;
            for (double l : w.grid.columnLines) d = std::min(d, std::abs(l - t));
            worst = std::max(worst, d);
        }
        const Score s = score(e.result.placements[0], ts, truthElements(e.truth, 0, w.wall.frame, e.scan.scan.cloud.origin));
        std::printf("[ evidence ] gabled-shops 25 %% seed %llu: %zu column lines (%d of %zu matched, RMSD %.3f m, worst %.3f m), %d right, %d off\n",
                    static_cast<unsigned long long>(c.seed), w.grid.columnLines.size(), matched, tc.size(), rc, worst, s.right, s.off);
        EXPECT_EQ(w.grid.columnLines.size(), tc.size()) << "seed " << c.seed;
        EXPECT_EQ(matched, static_cast<int>(tc.size())) << "seed " << c.seed;
        EXPECT_LE(worst, 0.05) << "seed " << c.seed;
        EXPECT_EQ(s.right, c.right) << "seed " << c.seed;
        EXPECT_EQ(s.off, c.off) << "seed " << c.seed << " (the 2 left are replication and fitting, not column lines)";
    }
}
