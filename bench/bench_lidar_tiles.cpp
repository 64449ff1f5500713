// Issue 11: does the façade split give every element its own tile, and does enhance place exactly the
// true windows? Per wall: labelled elements, leaf tiles, elements alone in their tile, detected openings
// that match no element (phantoms), floor- and column-line RMSD against the truth lines (midway between
// adjacent element rows / columns, each truth line matched to our nearest within 0.5 m), and for the
// enhance cases the placements within 0.1 m of a true window with the right template.
//
// Every case runs twice in the same run: "paper" = the split as before issue 11 (one rectangular region,
// replication by the 70 % size rule alone, the blank ground floor's line at F(L_H)'s flat middle) and
// "now" = the defaults. Cases (docs/lidar_facade_split.md says which were tuned on and which held out):
//   NUIST buildings 1-2 (wall_1.txt, labelled windows_*/door_*), SA-GIBBS face3 + gt/window_03.txt,
//   SA-GIBBS original_facade_01 (no labels: tiles and openings only), the synthetic "tall-ground" and
//   "gabled-shops" buildings at 0 / 25 / 40 % occlusion (fenestra-cli synth --building …), and the bundled
//   sample (assets/scans, what scripts/run.sh enhances).
//
//   taskset -c 0 build/bench/bench_lidar_tiles [--quick]      (--quick: real walls only)
//   build/bench/bench_lidar_tiles --seeds 5,6,7 [--occ 0.25,0.3] [--building gabled-shops|tall-ground|sample] [--detail]
//       one line per synthetic case (placed / right / off) over seeds × occlusions and the sum; --detail adds
//       every floor's lines and openings and every off placement with the rule that put it there

#include "algo/lidar/enhance_pipeline.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "bench_timing.h"
#include "scenes/lidar_scenes.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/point_cloud_io.h"
#include "model/coded_mesh.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <string>

using namespace fenestra;
using namespace fenestra::lidar;
using namespace fenestra::bench;
using namespace fenestra::scenes;

namespace {

namespace fs = std::filesystem;

struct Box {
    double x0, y0, x1, y1;
    std::string kind;  // "window" / "door", or a template size for the synthetic truth
};

struct Row {
    std::string name, mode;
    std::size_t elements = 0, tiles = 0, regions = 0;
    int alone = -1, phantoms = 0;
    int floorsMatched = 0, floorsTruth = 0, colsMatched = 0, colsTruth = 0;
    double floorRmsd = 0, colRmsd = 0;
    int placed = -1, right = 0, off = 0;  // enhance
};

std::vector<Row> rows;

SplitParams paperSplit() {
    SplitParams p;
    p.regionStep = 0.0;
    p.replicateNeedsEvidence = false;
    p.blankBottomLine = false;
    return p;
}

// The split metrics of one wall against boxes in its frame (truth lines from the boxes unless given).
void splitMetrics(Row& r, const FacadeGrid& g, const std::vector<Box>& boxes, const std::vector<double>* tf = nullptr,
                  const std::vector<double>* tc = nullptr) {
    r.tiles = g.tiles().size();
    r.regions = g.regions.size();
    r.elements = boxes.size();
    std::vector<Opening2D> el;
    std::vector<std::pair<double, double>> xi, yi;
    for (const Box& b : boxes) {
        el.push_back({b.x0, b.y0, b.x1, b.y1, false, -1});
        xi.push_back({b.x0, b.x1});
        yi.push_back({b.y0, b.y1});
    }
    if (!boxes.empty()) r.alone = elementsAloneInTiles(g, el);
    for (const FloorRow& f : g.floors)
        for (const Opening2D& o : f.openings) {
            const double cx = 0.5 * (o.x0 + o.x1), cy = 0.5 * (o.y0 + o.y1);
            bool hit = false;
            for (const Box& b : boxes) hit = hit || (cx >= b.x0 - 0.3 && cx <= b.x1 + 0.3 && cy >= b.y0 - 0.3 && cy <= b.y1 + 0.3);
            r.phantoms += !hit && !boxes.empty();
        }
    const std::vector<double> tfl = tf ? *tf : linesBetweenIntervals(yi), tcl = tc ? *tc : linesBetweenIntervals(xi);
    std::vector<double> floorLines;
    for (const FacadeRegion& reg : g.regions) floorLines.insert(floorLines.end(), reg.floorLines.begin(), reg.floorLines.end());
    r.floorRmsd = matchedLineRmsd(floorLines, tfl, r.floorsMatched);
    r.colRmsd = matchedLineRmsd(g.columnLines, tcl, r.colsMatched);
    r.floorsTruth = static_cast<int>(tfl.size());
    r.colsTruth = static_cast<int>(tcl.size());
}

// ---- real walls -------------------------------------------------------------------------------------

void nuistCase(const std::string& b, SplitParams sp, const char* mode, bool groundFloor = false) {
    sp.groundFloor = groundFloor;
    const fs::path dir = fs::path(FENESTRA_SHARED_DATA) / "nuist" / b / "facade_1";
    if (!fs::exists(dir / "wall_1.txt")) return;
    const PointCloud wall = readPointCloud((dir / "wall_1.txt").string());
    PipelineParams p;
    p.split = sp;
    const PipelineResult res = runFacadeSplit(wall, std::nullopt, p);
    const WallResult& w = res.walls[0];
    std::vector<Box> boxes;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("windows_", 0) != 0 && n.rfind("door_", 0) != 0) continue;
        const PointCloud o = readPointCloud(e.path().string());
        std::vector<double> xs, ys;
        for (std::size_t i = 0; i < o.size(); ++i) {
            const glm::dvec2 q = w.wall.frame.project(o.world(i) - wall.origin);
            xs.push_back(q.x);
            ys.push_back(q.y);
        }
        if (xs.size() >= 10) boxes.push_back({quantile(xs, 0.01), quantile(ys, 0.01), quantile(xs, 0.99), quantile(ys, 0.99), n.substr(0, n.find('_'))});
    }
    Row r;
    r.name = "NUIST " + b + (groundFloor ? " --ground-floor" : "");
    r.mode = mode;
    splitMetrics(r, w.grid, boxes);
    rows.push_back(r);
}

// SA-GIBBS: columns X Y Z …; the truth windows are the connected components (8-neighbour, 0.15 m cells
// in the wall plane) of the ground-truth window points with at least 30 points.
std::vector<Box> windowComponents(const PointCloud& gt, const WallResult& w, const glm::dvec3& origin) {
    const double cell = 0.15;
    std::map<std::pair<int, int>, int> cellOf;
    std::vector<glm::dvec2> q;
    for (std::size_t i = 0; i < gt.size(); ++i) q.push_back(w.wall.frame.project(gt.world(i) - origin));
    for (std::size_t i = 0; i < q.size(); ++i) cellOf[{static_cast<int>(std::floor(q[i].x / cell)), static_cast<int>(std::floor(q[i].y / cell))}] = -1;
    int comps = 0;
    for (auto& [c, id] : cellOf) {
        if (id >= 0) continue;
        std::vector<std::pair<int, int>> st{c};
        id = comps;
        while (!st.empty()) {
            const auto k = st.back();
            st.pop_back();
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy) {
                    auto it = cellOf.find({k.first + dx, k.second + dy});
                    if (it != cellOf.end() && it->second < 0) {
                        it->second = comps;
                        st.push_back(it->first);
                    }
                }
        }
        ++comps;
    }
    std::vector<std::vector<double>> xs(static_cast<std::size_t>(comps)), ys(static_cast<std::size_t>(comps));
    for (const glm::dvec2& p : q) {
        const int id = cellOf[{static_cast<int>(std::floor(p.x / cell)), static_cast<int>(std::floor(p.y / cell))}];
        xs[static_cast<std::size_t>(id)].push_back(p.x);
        ys[static_cast<std::size_t>(id)].push_back(p.y);
    }
    std::vector<Box> out;
    for (int k = 0; k < comps; ++k)
        if (xs[static_cast<std::size_t>(k)].size() >= 30)
            out.push_back({quantile(xs[k], 0.01), quantile(ys[k], 0.01), quantile(xs[k], 0.99), quantile(ys[k], 0.99), "window"});
    return out;
}

void saGibbsCase(const std::string& file, const std::string& gtFile, const SplitParams& sp, const char* mode) {
    const fs::path dir = fs::path(FENESTRA_SHARED_DATA) / "sa_gibbs";
    if (!fs::exists(dir / file)) return;
    const PointCloud wall = readPointCloud((dir / file).string());
    PipelineParams p;
    p.split = sp;
    const PipelineResult res = runFacadeSplit(wall, std::nullopt, p);
    const WallResult& w = res.walls[0];
    std::vector<Box> boxes;
    if (!gtFile.empty() && fs::exists(dir / gtFile)) boxes = windowComponents(readPointCloud((dir / gtFile).string()), w, wall.origin);
    Row r;
    r.name = "SA-GIBBS " + file.substr(0, file.find('.'));
    r.mode = mode;
    splitMetrics(r, w.grid, boxes);
    if (boxes.empty()) {
        r.alone = -1;
        for (const FloorRow& f : w.grid.floors) r.phantoms += static_cast<int>(f.openings.size());  // openings found (no truth)
    }
    rows.push_back(r);
}

// ---- enhance on scans with truth.json ---------------------------------------------------------------

glm::dvec3 v3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

std::vector<Box> truthBoxes(const nlohmann::json& truth, const WallResult& w, const glm::dvec3& cloudOrigin) {
    const auto& tw = truth["walls"][0];
    const glm::dvec3 o = v3(tw["origin"]), u = v3(tw["u"]), v = v3(tw["v"]);
    auto toOurs = [&](double a, double b) {
        const glm::dvec3 p = o + a * u + b * v - (cloudOrigin + w.wall.frame.origin);
        return glm::dvec2(glm::dot(p, w.wall.frame.u), glm::dot(p, w.wall.frame.v));
    };
    std::vector<Box> out;
    for (const char* key : {"windows", "doors"})
        for (const auto& e : tw[key]) {
            const double a = e["u"].get<double>(), b = e["v"].get<double>(), ww = e["width"].get<double>(), hh = e["height"].get<double>();
            const glm::dvec2 p0 = toOurs(a, b), p1 = toOurs(a + ww, b + hh);
            char kind[64];
            std::snprintf(kind, sizeof kind, "%s %.2fx%.2f", key, ww, hh);
            out.push_back({std::min(p0.x, p1.x), std::min(p0.y, p1.y), std::max(p0.x, p1.x), std::max(p0.y, p1.y), kind});
        }
    return out;
}

std::vector<double> truthLines(const nlohmann::json& truth, const WallResult& w, const glm::dvec3& cloudOrigin, bool vertical) {
    const auto& tw = truth["walls"][0];
    const glm::dvec3 o = v3(tw["origin"]), u = v3(tw["u"]), v = v3(tw["v"]);
    std::vector<double> lines;
    if (vertical) {
        for (double l : tw["columnLines"]) lines.push_back(glm::dot(o + l * u - (cloudOrigin + w.wall.frame.origin), w.wall.frame.u));
    } else {
        const auto fl = tw["floorLines"].get<std::vector<double>>();
        for (std::size_t i = 1; i + 1 < fl.size(); ++i) lines.push_back(glm::dot(o + fl[i] * v - (cloudOrigin + w.wall.frame.origin), w.wall.frame.v));
    }
    return lines;
}

// enhance on one scan, and wall 0's placements matched to its truth boxes (matchPlacementsToBoxes, 0.1 m).
struct Enhanced {
    EnhanceResult res;
    std::vector<Box> boxes;
    std::vector<TemplatePlacement> tps;
    std::vector<int> match;  // per placement: its truth box, or -1 (off)
};

Enhanced enhanceAndMatch(const PointCloud& cloud, const Mesh& coarse, const nlohmann::json& truth, const std::vector<CodedPlanarMesh>& ts,
                         const SplitParams& sp) {
    Enhanced e;
    EnhanceParams p;
    p.split.split = sp;
    e.res = runEnhance(cloud, coarse, ts, p);
    e.boxes = truthBoxes(truth, e.res.split.walls[0], cloud.origin);
    for (const WallPlacement& wp : e.res.placements[0]) e.tps.push_back(wp.placement);
    std::vector<Box2> tb;
    for (const Box& b : e.boxes) tb.push_back({b.x0, b.y0, b.x1, b.y1});
    e.match = matchPlacementsToBoxes(e.tps, ts, tb, 0.1);
    return e;
}

void enhanceCase(const std::string& name, const PointCloud& cloud, const Mesh& coarse, const nlohmann::json& truth,
                 const std::vector<CodedPlanarMesh>& ts, const SplitParams& sp, const char* mode) {
    const Enhanced e = enhanceAndMatch(cloud, coarse, truth, ts, sp);
    const WallResult& w = e.res.split.walls[0];
    Row r;
    r.name = name;
    r.mode = mode;
    const std::vector<double> tf = truthLines(truth, w, cloud.origin, false), tc = truthLines(truth, w, cloud.origin, true);
    splitMetrics(r, w.grid, e.boxes, &tf, &tc);
    r.placed = static_cast<int>(e.tps.size());
    for (int m : e.match) (m >= 0 ? r.right : r.off) += 1;
    rows.push_back(r);
}

// The synthetic street scans: 200 k points, σ = 0.01 m, trees and a car sized to the occlusion share.
synth::SynthOutput streetScan(const synth::BuildingSpec& spec, double occlusion, std::uint64_t seed) {
    synth::SynthSettings s;
    s.scan.targetPoints = 200000;
    s.scan.sigma = 0.01;
    s.scan.seed = seed;
    s.occluders = occlusion > 0 ? synth::OccluderPreset::Paper : synth::OccluderPreset::None;
    if (occlusion > 0) s.occlusionTarget = occlusion;
    return synth::synthesize(spec, s);
}

void syntheticCase(const synth::BuildingSpec& spec, double occlusion, const std::vector<CodedPlanarMesh>& ts, const SplitParams& sp,
                   const char* mode) {
    const synth::SynthOutput out = streetScan(spec, occlusion, 7);
    char name[96];
    std::snprintf(name, sizeof name, "%s %.0f %%", spec.name.c_str(), 100 * occlusion);
    enhanceCase(name, out.scan.cloud, out.coarse, nlohmann::json::parse(out.truthJson), ts, sp, mode);
}

const FaceCode kRecess{SculptOp::Difference, 0.25, 0.0, SculptDirection::Into};

// The templates of the tall-ground and gabled-shops streets (their opening sizes, building_spec.cpp).
std::vector<CodedPlanarMesh> tallGroundTemplates() {
    return {rectangleTemplate("window", 1.3, 1.8, {kRecess}), rectangleTemplate("small", 0.9, 1.1, {kRecess}), rectangleTemplate("wide", 2.4, 1.8, {kRecess})};
}
std::vector<CodedPlanarMesh> gabledShopsTemplates() {
    return {rectangleTemplate("window", 1.2, 1.6, {kRecess}), rectangleTemplate("shop", 2.2, 2.4, {kRecess}), rectangleTemplate("door", 1.2, 2.5, {kRecess})};
}

// --seeds: one synthetic building over seeds × occlusions, one line per case (placed / right / off), and
// with --detail every off placement: its floor and tile, template, hole box, whether it was replicated
// (and from which floor), the nearest truth box, and the floor's replication note.
struct SeedTotals {
    int placed = 0, right = 0, off = 0;
};

SeedTotals detailCase(const std::string& name, const PointCloud& cloud, const Mesh& coarse, const nlohmann::json& truth,
                      const std::vector<CodedPlanarMesh>& ts, const SplitParams& sp, bool detail) {
    const Enhanced e = enhanceAndMatch(cloud, coarse, truth, ts, sp);
    const WallResult& w = e.res.split.walls[0];
    const std::vector<Box>& boxes = e.boxes;
    const std::vector<TemplatePlacement>& tps = e.tps;
    const std::vector<int>& m = e.match;
    SeedTotals t;
    t.placed = static_cast<int>(tps.size());
    for (int k : m) (k >= 0 ? t.right : t.off) += 1;
    std::printf("%s: placed %d right %d off %d (regions %zu, floors %zu, confident %d)\n", name.c_str(), t.placed, t.right, t.off, w.grid.regions.size(),
                w.grid.floors.size(), w.grid.confidentFloor);
    if (!detail) return t;
    for (std::size_t i = 0; i < w.grid.floors.size(); ++i) {
        const FloorRow& f = w.grid.floors[i];
        std::printf("   floor %zu %s %.2f-%.2f conf %.2f cov %.2f size %.1f, columns:", i, toString(f.kind), f.bottom, f.top, f.confidence, f.coverage, f.size);
        for (double c : f.columnLines) std::printf(" %.2f", c);
        std::printf("\n     openings:");
        for (const Opening2D& o : f.openings) std::printf(" [%.2f %.2f %.2f %.2f%s]", o.x0, o.y0, o.x1, o.y1, o.replicated ? (" r" + std::to_string(o.sourceFloor)).c_str() : "");
        std::printf("\n");
    }
    for (std::size_t k = 0; k < tps.size(); ++k) {
        if (m[k] >= 0) continue;
        const TemplatePlacement& tp = tps[k];
        const auto hb = ts[static_cast<std::size_t>(tp.templateIndex)].holeBounds();
        const double x0 = tp.x + hb.x0, y0 = tp.y + hb.y0, x1 = tp.x + hb.x1, y1 = tp.y + hb.y1;
        const Box* near = nullptr;
        double bestD = 1e9;
        for (const Box& b : boxes) {
            const double d = std::max({std::abs(x0 - b.x0), std::abs(y0 - b.y0), std::abs(x1 - b.x1), std::abs(y1 - b.y1)});
            if (d < bestD) {
                bestD = d;
                near = &b;
            }
        }
        const FloorRow& f = w.grid.floors[static_cast<std::size_t>(tp.floor)];
        int src = -2;
        for (const Opening2D& o : f.openings)
            if (0.5 * (o.x0 + o.x1) >= x0 - 0.5 && 0.5 * (o.x0 + o.x1) <= x1 + 0.5) src = o.replicated ? o.sourceFloor : -1;
        std::printf("   off: floor %d (%s, %.2f-%.2f, region %d) tile %d %s [%.2f %.2f %.2f %.2f] %s%s; nearest truth %s [%.2f %.2f %.2f %.2f] d %.2f\n"
                    "        floor note: %s\n",
                    tp.floor, toString(f.kind), f.bottom, f.top, f.region, tp.column, ts[static_cast<std::size_t>(tp.templateIndex)].name.c_str(), x0, y0, x1,
                    y1, tp.replicated ? "replicated" : "visible", src >= 0 ? (" from floor " + std::to_string(src)).c_str() : "",
                    near ? near->kind.c_str() : "-", near ? near->x0 : 0, near ? near->y0 : 0, near ? near->x1 : 0, near ? near->y1 : 0, bestD,
                    f.replication.c_str());
    }
    return t;
}

SeedTotals seedCase(const synth::BuildingSpec& spec, double occlusion, std::uint64_t seed, const std::vector<CodedPlanarMesh>& ts,
                    const SplitParams& sp, bool detail) {
    const synth::SynthOutput out = streetScan(spec, occlusion, seed);
    char name[96];
    std::snprintf(name, sizeof name, "%s %.0f %% seed %llu", spec.name.c_str(), 100 * occlusion, static_cast<unsigned long long>(seed));
    return detailCase(name, out.scan.cloud, out.coarse, nlohmann::json::parse(out.truthJson), ts, sp, detail);
}

std::string fmtLines(int m, int t, double rmsd) {
    char b[48];
    std::snprintf(b, sizeof b, "%d/%d, %.3f", m, t, rmsd);
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "--seeds") == 0) {
        // --seeds 1,2,3,4 [--occ 0.25,0.3] [--building gabled-shops|tall-ground] [--detail]
        auto list = [](const char* a) {
            std::vector<double> v;
            for (const char* q = a; *q;) {
                char* e = nullptr;
                v.push_back(std::strtod(q, &e));
                q = *e ? e + 1 : e;
            }
            return v;
        };
        std::vector<double> seedList = argc > 2 ? list(argv[2]) : std::vector<double>{1, 2, 3, 4}, occ{0.25, 0.3};
        std::string building = "gabled-shops";
        bool detail = false;
        for (int a = 3; a < argc; ++a) {
            if (std::strcmp(argv[a], "--occ") == 0 && a + 1 < argc) occ = list(argv[++a]);
            else if (std::strcmp(argv[a], "--building") == 0 && a + 1 < argc) building = argv[++a];
            else if (std::strcmp(argv[a], "--detail") == 0) detail = true;
        }
        if (building == "sample") {  // the bundled sample (no seeds)
            const std::string src = FENESTRA_SOURCE_DIR;
            std::ifstream tin(src + "/assets/scans/truth.json");
            detailCase("bundled sample", readPointCloud(src + "/assets/scans/scan.ply"), readMesh(src + "/assets/scans/coarse.obj"), nlohmann::json::parse(tin),
                       {readCodedMesh(src + "/assets/templates/sample_window.offc"), readCodedMesh(src + "/assets/templates/sample_shop.offc")}, SplitParams{},
                       detail);
            return 0;
        }
        const synth::BuildingSpec spec = synth::namedBuilding(building);
        const std::vector<CodedPlanarMesh> ts = building == "tall-ground" ? tallGroundTemplates() : gabledShopsTemplates();
        SeedTotals sum;
        for (double o : occ)
            for (double sd : seedList) {
                const SeedTotals t = seedCase(spec, o, static_cast<std::uint64_t>(sd), ts, SplitParams{}, detail);
                sum.placed += t.placed;
                sum.right += t.right;
                sum.off += t.off;
            }
        std::printf("sum: placed %d right %d off %d\n", sum.placed, sum.right, sum.off);
        return 0;
    }
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    const auto t0 = std::chrono::steady_clock::now();
    const SplitParams paper = paperSplit(), now;
    for (const auto& [sp, mode] : {std::pair{paper, "paper"}, std::pair{now, "now"}}) {
        nuistCase("building_1", sp, mode);
        nuistCase("building_2", sp, mode);
        nuistCase("building_1", sp, mode, true);  // as the issue ran it
        nuistCase("building_2", sp, mode, true);
        saGibbsCase("face3.txt", "gt/window_03.txt", sp, mode);
        saGibbsCase("original_facade_01.txt", "", sp, mode);
    }
    if (!quick) {
        const std::vector<CodedPlanarMesh> tall = tallGroundTemplates(), shops = gabledShopsTemplates();
        const std::string src = FENESTRA_SOURCE_DIR;
        const PointCloud sample = readPointCloud(src + "/assets/scans/scan.ply");
        const Mesh sampleMesh = readMesh(src + "/assets/scans/coarse.obj");
        std::ifstream tin(src + "/assets/scans/truth.json");
        const nlohmann::json sampleTruth = nlohmann::json::parse(tin);
        const std::vector<CodedPlanarMesh> sampleTs{readCodedMesh(src + "/assets/templates/sample_window.offc"),
                                                    readCodedMesh(src + "/assets/templates/sample_shop.offc")};
        for (const auto& [sp, mode] : {std::pair{paper, "paper"}, std::pair{now, "now"}}) {
            for (double occ : {0.0, 0.25, 0.4}) syntheticCase(synth::tallGroundFloorBuilding(), occ, tall, sp, mode);
            for (double occ : {0.0, 0.25}) syntheticCase(synth::gabledShopsBuilding(), occ, shops, sp, mode);
            enhanceCase("bundled sample", sample, sampleMesh, sampleTruth, sampleTs, sp, mode);
        }
    }
    std::printf("| wall | split | elements | regions | tiles | alone in tile | phantom openings | floor lines (matched/truth, RMSD m) | "
                "column lines | enhance: placed / right within 0.1 m / off or phantom |\n");
    std::printf("|------|-------|----------|---------|-------|------|------|------|------|------|\n");
    std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.name < b.name; });
    for (const Row& r : rows) {
        char alone[24], enh[48];
        if (r.alone >= 0) std::snprintf(alone, sizeof alone, "%d", r.alone);
        else std::snprintf(alone, sizeof alone, "–");
        if (r.placed >= 0) std::snprintf(enh, sizeof enh, "%d / %d / %d", r.placed, r.right, r.off);
        else std::snprintf(enh, sizeof enh, "–");
        std::printf("| %s | %s | %zu | %zu | %zu | %s | %d%s | %s | %s | %s |\n", r.name.c_str(), r.mode.c_str(), r.elements, r.regions, r.tiles, alone,
                    r.phantoms, r.alone < 0 ? " (openings, no truth)" : "", fmtLines(r.floorsMatched, r.floorsTruth, r.floorRmsd).c_str(),
                    fmtLines(r.colsMatched, r.colsTruth, r.colRmsd).c_str(), enh);
    }
    std::printf("total %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return 0;
}
