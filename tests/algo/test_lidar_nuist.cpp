// The LiDAR façade split on the real NUIST walls (../shared/data/nuist/building_N/facade_1): no
// mesh (a box fitted to the wall plane stands in), lines compared with the labelled openings.
// Truth lines: midway between the edges of adjacent opening columns (column lines) and adjacent
// opening rows (floor lines) of the labelled window and door point sets, projected into our frame.
// Asserts what issue 11 asks of the real walls: every labelled element alone in its own leaf tile
// (regions → floors → tiles), the truth lines found, and the line RMSD reached (docs/lidar_facade_split.md
// quotes the printed numbers). Skips when the data folder is absent.

#include "algo/lidar/lidar_pipeline.h"
#include "io/point_cloud_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <filesystem>

using namespace fenestra;
using namespace fenestra::lidar;

namespace {

struct Box {
    double x0, x1, y0, y1;
};

// What the walls reach (measured, docs/lidar_facade_split.md): labelled elements, how many alone in a
// tile, truth lines matched and their RMSD bound, column lines allowed beyond the truth.
struct Expected {
    std::size_t elements;
    int alone, columnsMatched, floorsMatched;
    double columnRmsd, floorRmsd;
    std::size_t extraColumns;
};
// Building 1: every element alone (8 of 8 since the completion treats the margin beside a shadow as
// unseen; 7 before: the gable window at 8.9–10.9 × 7.8–8.6 m was cut by a second line at 9.73 m), but
// the gable region's one column line lies at 9.52 m, not at the truth's 7.76 m: it crosses the window
// and door below and the gable window, each keeping 60–80 % of its box in one tile (see the doc).
// Building 2: every element alone and all four column lines. The gable's lower floor line lies in the
// middle of the canopy band, the strip without points across the region (3.77 m for the truth's 3.81 m;
// it was 4.20 m, under the first window side's lowest boundary point, RMSD 0.288 m); the upper one is
// 0.1 m low (7.38 for 7.48 m: the windows below join the canopy's shadow and lose their tops).
constexpr Expected kBuilding1{8, 8, 2, 2, 0.06, 0.08, 1};
constexpr Expected kBuilding2{9, 9, 4, 2, 0.05, 0.08, 1};

}  // namespace

TEST(LidarNuist, LinesAgainstLabelledOpenings) {
    const std::filesystem::path root = std::filesystem::path(FENESTRA_SHARED_DATA) / "nuist";
    if (!std::filesystem::exists(root)) GTEST_SKIP() << root << " absent";
    for (const char* b : {"building_1", "building_2"}) {
        const auto dir = root / b / "facade_1";
        if (!std::filesystem::exists(dir / "wall_1.txt")) continue;
        const PointCloud wall = readPointCloud((dir / "wall_1.txt").string());
        PipelineParams p;
        const PipelineResult r = runFacadeSplit(wall, std::nullopt, p);
        ASSERT_EQ(r.walls.size(), 1u);
        const WallResult& w = r.walls[0];
        std::vector<Box> boxes;
        for (const auto& e : std::filesystem::directory_iterator(dir)) {
            const std::string n = e.path().filename().string();
            if (n.rfind("windows_", 0) != 0 && n.rfind("door_", 0) != 0) continue;
            const PointCloud o = readPointCloud(e.path().string());
            std::vector<double> xs, ys;
            for (std::size_t i = 0; i < o.size(); ++i) {
                const glm::dvec3 pw = o.world(i) - wall.origin;
                const glm::dvec2 q = w.wall.frame.project(pw);
                xs.push_back(q.x);
                ys.push_back(q.y);
            }
            if (xs.size() < 10) continue;
            boxes.push_back({quantile(xs, 0.01), quantile(xs, 0.99), quantile(ys, 0.01), quantile(ys, 0.99)});
        }
        std::vector<std::pair<double, double>> xi, yi;
        for (const Box& bx : boxes) {
            xi.push_back({bx.x0, bx.x1});
            yi.push_back({bx.y0, bx.y1});
        }
        const auto tc = linesBetweenIntervals(xi), tf = linesBetweenIntervals(yi);
        if (const char* dump = getenv("LIDAR_DUMP_DIR")) {  // for looking at the data: points, boundary, F(L_H), openings
            const std::string base = std::string(dump) + "/" + b;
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
            if (FILE* f = std::fopen((base + "_boxes.txt").c_str(), "w")) {
                for (const Box& bx : boxes) std::fprintf(f, "%.3f %.3f %.3f %.3f\n", bx.x0, bx.x1, bx.y0, bx.y1);
                std::fclose(f);
            }
        }
        // Floor lines of every region (a gabled wall's regions each have their own).
        std::vector<double> floorLines;
        for (const FacadeRegion& reg : w.grid.regions) floorLines.insert(floorLines.end(), reg.floorLines.begin(), reg.floorLines.end());
        int mc = 0, mf = 0;
        const double rc = matchedLineRmsd(w.grid.columnLines, tc, mc), rf = matchedLineRmsd(floorLines, tf, mf);
        std::vector<Opening2D> elements;
        for (const Box& bx : boxes) elements.push_back({bx.x0, bx.y0, bx.x1, bx.y1, false, -1});
        const int alone = elementsAloneInTiles(w.grid, elements);
        std::printf("[ nuist    ] %s: %zu regions, %zu tiles, %d of %zu labelled elements alone in their tile\n", b, w.grid.regions.size(),
                    w.grid.tiles().size(), alone, elements.size());
        {
            const std::vector<int> of = tilesOfElements(w.grid, elements);
            const std::vector<FacadeTile> tiles = w.grid.tiles();
            for (std::size_t i = 0; i < elements.size(); ++i)
                if (of[i] < 0 || std::count(of.begin(), of.end(), of[i]) > 1)
                    std::printf("    not alone: [%.2f, %.2f] x [%.2f, %.2f] in tile %d\n", elements[i].x0, elements[i].x1, elements[i].y0, elements[i].y1, of[i]);
                else if (elementsAloneInTiles(w.grid, {elements[i]}) == 0)
                    std::printf("    mostly outside its tile [%.2f, %.2f] x [%.2f, %.2f]: [%.2f, %.2f] x [%.2f, %.2f]\n", tiles[of[i]].u0, tiles[of[i]].u1,
                                tiles[of[i]].v0, tiles[of[i]].v1, elements[i].x0, elements[i].x1, elements[i].y0, elements[i].y1);
        }
        const Expected& want = std::string(b) == "building_1" ? kBuilding1 : kBuilding2;
        EXPECT_EQ(boxes.size(), want.elements) << b;
        EXPECT_GE(alone, want.alone) << b << ": labelled elements alone in their tile";
        EXPECT_GE(mc, want.columnsMatched) << b << ": truth column lines matched within 0.5 m";
        EXPECT_GE(mf, want.floorsMatched) << b << ": truth floor lines matched within 0.5 m";
        EXPECT_LE(rc, want.columnRmsd) << b;
        EXPECT_LE(rf, want.floorRmsd) << b;
        EXPECT_LE(w.grid.columnLines.size(), tc.size() + want.extraColumns) << b << ": column lines beyond the truth ones";
        std::printf("[ nuist    ] %s: %zu points on the wall, %zu openings labelled; columns: %zu found, %zu truth, %d matched, RMSD %.3f m; "
                    "floors: %zu lines found, %zu truth, %d matched, RMSD %.3f m; %.0f ms\n",
                    b, w.wall.points.size(), boxes.size(), w.grid.columnLines.size(), tc.size(), mc, rc, w.grid.floorLines.size(), tf.size(), mf,
                    rf, r.ms.at("total"));
        std::printf("    frame origin %.2f %.2f %.2f u %.3f %.3f %.3f normal %.3f %.3f %.3f, %.2f x %.2f m\n", (wall.origin + w.wall.frame.origin).x,
                    (wall.origin + w.wall.frame.origin).y, (wall.origin + w.wall.frame.origin).z, w.wall.frame.u.x, w.wall.frame.u.y, w.wall.frame.u.z,
                    w.wall.frame.normal.x, w.wall.frame.normal.y, w.wall.frame.normal.z, w.wall.frame.width, w.wall.frame.height);
        std::printf("    ours: columns");
        for (double c : w.grid.columnLines) std::printf(" %.2f", c);
        std::printf("; floors");
        for (double f : w.grid.floorLines) std::printf(" %.2f", f);
        for (const FacadeRegion& reg : w.grid.regions) {
            std::printf("\n    region [%.2f, %.2f] top %.2f: floor lines", reg.x0, reg.x1, reg.top);
            for (double f : reg.floorLines) std::printf(" %.2f", f);
            std::printf("; column lines");
            for (double c : reg.columnLines) std::printf(" %.2f", c);
        }
        std::printf("\n    truth: columns");
        for (double c : tc) std::printf(" %.2f", c);
        std::printf("; floors");
        for (double f : tf) std::printf(" %.2f", f);
        std::printf("\n");
    }
}
