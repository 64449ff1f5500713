// Template fitting (Peethambaran & Wang 2017, Section 4.3.2, Eq. 5–9; docs/template_fitting.md)
// measured on synthetic scans of a building with three window types (A 1.2 × 1.6 m, B 2.0 × 1.6 m,
// C 1.2 × 2.2 m in the column pattern A B A C A B, five 3.2 m floors: 30 windows on wall 0), scanned
// with range noise σ = 0, 0.05, 0.075, 0.1 m (the paper's Fig. 22 levels). Per σ it prints:
//   - the right template per cell (the paper) against the joint choice over groups of equal cells;
//   - the share of windows given the right template, with the library of the 3 true templates and
//     with the 39-template library (each true template plus its ×0.8, ×0.9, ×1.1, ×1.2 variants in
//     width, height and both), for EF as in the paper (a sum) and normalised per point / per perimeter;
//   - Eq. 9's average RMSE, metres: for a placement i, sqrt(mean over s ∈ S_i of d(s)²) with d(s) the
//     distance of boundary point s to the template's hole outline, averaged over the windows; S_i the
//     "ground-truth boundary cluster", i.e. the boundary points of the same window in the σ = 0 scan
//     (the paper: "obtained from the original LiDAR scan"). Fig. 22 experiment: each of the 13
//     variants of type A fitted ALONE to the 10 type-A windows; the paper's true-template values
//     (1.175, 1.257, 1.263, 1.297, units not stated) are printed beside ours;
//   - centre error against the truth, with and without layout regularisation (Eq. 8);
//   - fitting time for 520 elements (Table 2: Fig. 15, 520 elements, 2 templates, fit 1.59 min).
//
//   taskset -c 0 build/bench/bench_fitting [--points N] [--lambda L] [--quick]

#include "algo/lidar/layout_regularisation.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/lidar/template_fitting.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "scenes/lidar_scenes.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace fenestra;
using namespace fenestra::lidar;
using fenestra::scenes::kTypedWindows;
using fenestra::scenes::typedBuilding;
using fenestra::scenes::WindowType;

namespace {

const std::vector<FaceCode> kRecess = {{SculptOp::Difference, 0.25, 0.0, SculptDirection::Into}};

std::vector<CodedPlanarMesh> variantsOf(const WindowType& t) {
    const CodedPlanarMesh m = rectangleTemplate(t.name, t.width, t.height, kRecess);
    std::vector<CodedPlanarMesh> out{m};
    for (double s : {0.8, 0.9, 1.1, 1.2}) {
        char n[32];
        std::snprintf(n, sizeof n, "%s w%.1f", t.name, s);
        out.push_back(scaledTemplate(m, s, 1.0, n));
        std::snprintf(n, sizeof n, "%s h%.1f", t.name, s);
        out.push_back(scaledTemplate(m, 1.0, s, n));
        std::snprintf(n, sizeof n, "%s wh%.1f", t.name, s);
        out.push_back(scaledTemplate(m, s, s, n));
    }
    return out;
}

std::vector<CodedPlanarMesh> trueLibrary() {
    std::vector<CodedPlanarMesh> ts;
    for (const WindowType& t : kTypedWindows) ts.push_back(rectangleTemplate(t.name, t.width, t.height, kRecess));
    return ts;
}

// Index 0..2 are the true templates, as in trueLibrary().
std::vector<CodedPlanarMesh> fullLibrary() {
    std::vector<CodedPlanarMesh> ts = trueLibrary();
    for (const WindowType& t : kTypedWindows) {
        auto v = variantsOf(t);
        ts.insert(ts.end(), v.begin() + 1, v.end());
    }
    return ts;
}

glm::dvec3 v3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

struct TruthWindow {
    glm::dvec3 centreWorld;  // relative to the cloud origin
    int type;
};

struct Scan {
    double sigma = 0.0;
    WallResult wall;
    std::vector<TruthWindow> truth;
    double splitMs = 0.0;
};

// CPU time of this process (the machine is shared: wall time would count the others' load).
double cpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

Scan scanAndSplit(double sigma, std::size_t points) {
    synth::SynthSettings s;
    s.scan.targetPoints = points;
    s.scan.sigma = sigma;
    s.scan.seed = 5;
    s.occluders = synth::OccluderPreset::None;
    const synth::SynthOutput out = synth::synthesize(typedBuilding(), s);
    const nlohmann::json truth = nlohmann::json::parse(out.truthJson);
    PipelineParams pp;
    pp.mapping.walls = 1;
    const double t0 = cpuMs();
    const PipelineResult r = runFacadeSplit(out.scan.cloud, out.coarse, pp);
    Scan sc;
    sc.sigma = sigma;
    sc.splitMs = cpuMs() - t0;
    if (r.walls.empty()) {
        std::fprintf(stderr, "sigma %.3f: no wall mapped\n", sigma);
        std::exit(1);
    }
    sc.wall = r.walls[0];
    const auto& tw = truth["walls"][0];
    const glm::dvec3 o = v3(tw["origin"]), u = v3(tw["u"]), v = v3(tw["v"]);
    for (const auto& w : tw["windows"]) {
        const double cu = w["u"].get<double>() + 0.5 * w["width"].get<double>();
        const double cv = w["v"].get<double>() + 0.5 * w["height"].get<double>();
        const int type = w["width"].get<double>() > 1.5 ? 1 : w["height"].get<double>() > 1.9 ? 2 : 0;
        sc.truth.push_back({o + cu * u + cv * v - out.scan.cloud.origin, type});
    }
    return sc;
}

glm::dvec2 holeCentre(const TemplatePlacement& p, const std::vector<CodedPlanarMesh>& ts) {
    const auto b = ts[static_cast<std::size_t>(p.templateIndex)].holeBounds();
    return {p.x + 0.5 * (b.x0 + b.x1), p.y + 0.5 * (b.y0 + b.y1)};
}

// For each truth window, the placement whose hole centre is within 0.5 m (−1: none).
std::vector<int> matchTruth(const Scan& sc, const std::vector<TemplatePlacement>& ps, const std::vector<CodedPlanarMesh>& ts) {
    std::vector<int> m(sc.truth.size(), -1);
    std::vector<bool> used(ps.size(), false);
    for (std::size_t k = 0; k < sc.truth.size(); ++k) {
        const glm::dvec2 c = sc.wall.wall.frame.project(sc.truth[k].centreWorld);
        double best = 0.5;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            const double d = glm::length(holeCentre(ps[i], ts) - c);
            if (!used[i] && d < best) {
                best = d;
                m[k] = static_cast<int>(i);
            }
        }
        if (m[k] >= 0) used[static_cast<std::size_t>(m[k])] = true;
    }
    return m;
}

struct Rate {
    int right = 0, windows = 0;
    double meanErr = 0.0, maxErr = 0.0;
};

// `trueIndex(type)`: the template index that is right for a window of that type.
Rate score(const Scan& sc, const std::vector<TemplatePlacement>& ps, const std::vector<CodedPlanarMesh>& ts) {
    Rate r;
    const std::vector<int> m = matchTruth(sc, ps, ts);
    int placed = 0;
    for (std::size_t k = 0; k < m.size(); ++k) {
        ++r.windows;
        if (m[k] < 0) continue;
        const TemplatePlacement& p = ps[static_cast<std::size_t>(m[k])];
        r.right += p.templateIndex == sc.truth[k].type;
        const double e = glm::length(holeCentre(p, ts) - sc.wall.wall.frame.project(sc.truth[k].centreWorld));
        r.meanErr += e;
        r.maxErr = std::max(r.maxErr, e);
        ++placed;
    }
    if (placed) r.meanErr /= placed;
    return r;
}

// The σ = 0 scan's boundary cluster of each truth window, in the frame of `target`.
std::vector<std::vector<glm::dvec2>> groundTruthClusters(const Scan& clean, const Scan& target) {
    std::vector<std::vector<glm::dvec2>> out;
    for (const TruthWindow& tw : clean.truth) {
        const glm::dvec2 c = clean.wall.wall.frame.project(tw.centreWorld);
        std::vector<glm::dvec2> s;
        for (const FloorRow& f : clean.wall.grid.floors)
            for (const Opening2D& o : f.openings)
                if (c.x >= o.x0 && c.x <= o.x1 && c.y >= o.y0 && c.y <= o.y1)
                    for (const glm::dvec2& p : clusterPoints(clean.wall.grid, o, FittingParams{}.clusterMargin))
                        s.push_back(target.wall.wall.frame.project(clean.wall.wall.frame.unproject(p.x, p.y)));
        out.push_back(s);
    }
    return out;
}


}  // namespace

int main(int argc, char** argv) {
    std::size_t points = 120000;
    double lambda = 0.5;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--points") && i + 1 < argc) points = std::strtoul(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--lambda") && i + 1 < argc) lambda = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--quick")) quick = true;
        else {
            std::fprintf(stderr, "usage: bench_fitting [--points N] [--lambda L] [--quick]\n");
            return 2;
        }
    }
    const std::vector<double> sigmas = quick ? std::vector<double>{0.0, 0.1} : std::vector<double>{0.0, 0.05, 0.075, 0.1};
    const double paperRmse[] = {1.175, 1.257, 1.263, 1.297};
    std::printf("bench_fitting: %zu points per scan (whole building), lambda %.2f, mu 0.1 m, search box 0.1 m step 0.01 m (11 x 11)\n",
                points, lambda);

    std::vector<Scan> scans;
    for (double s : sigmas) scans.push_back(scanAndSplit(s, points));
    const std::vector<CodedPlanarMesh> lib3 = trueLibrary(), lib39 = fullLibrary();

    std::printf("\nTemplate choice (FittingParams::choice), right of 30, per-point EF, lambda %.2f: per cell (the paper) | joint over\n"
                "groups of equal cells (column: same column and box size within 0.2 m; size: box size only); groups = number formed\n",
                lambda);
    std::printf("%-6s | %-30s | %-30s\n", "sigma", "3 templates: cell/column/size", "39 templates: cell/column/size");
    for (const Scan& sc : scans) {
        std::printf("%-6.3f |", sc.sigma);
        int groups[2] = {0, 0};
        for (const auto* lib : {&lib3, &lib39}) {
            for (TemplateChoice c : {TemplateChoice::PerCell, TemplateChoice::ColumnGroups, TemplateChoice::SizeGroups}) {
                FittingParams fp;
                fp.lambda = lambda;
                fp.choice = c;
                const auto ps = fitTemplates(sc.wall.grid, *lib, fp);
                int g = 0;
                for (const auto& p : ps) g = std::max(g, p.group + 1);
                if (lib == &lib39 && c != TemplateChoice::PerCell) groups[c == TemplateChoice::SizeGroups] = g;
                std::printf(" %8d", score(sc, ps, *lib).right);
            }
            std::printf("   |");
        }
        std::printf(" groups (39): column %d, size %d\n", groups[0], groups[1]);
    }

    std::printf("\nJoint choice, 39 templates: right of 30 (groups formed) against groupSizeTolerance t, metres\n%-6s", "sigma");
    const double tols[] = {0.05, 0.1, 0.2, 0.3};
    for (const char* kind : {"column", "size"})
        for (double t : tols) std::printf(" %s t=%-4.2f", kind, t);
    std::printf("\n");
    for (const Scan& sc : scans) {
        std::printf("%-6.3f", sc.sigma);
        for (TemplateChoice c : {TemplateChoice::ColumnGroups, TemplateChoice::SizeGroups})
            for (double t : tols) {
                FittingParams fp;
                fp.lambda = lambda;
                fp.choice = c;
                fp.groupSizeTolerance = t;
                const auto ps = fitTemplates(sc.wall.grid, lib39, fp);
                int g = 0;
                for (const auto& p : ps) g = std::max(g, p.group + 1);
                std::printf(" %*d (%2d)", c == TemplateChoice::SizeGroups ? 6 : 8, score(sc, ps, lib39).right, g);
            }
        std::printf("\n");
    }

    std::printf("\nThe tables below use the default choice (%s).\n", toString(FittingParams{}.choice));
    std::printf("\nRight template (windows of 30), lambda %.2f; off = boundaryOffset 0 (the paper), else half the point spacing\n", lambda);
    std::printf("%-6s %-8s | %-22s | %-22s | %-22s\n", "sigma", "spacing", "3 templates: paper/pt/per", "39 templates: paper/pt/per",
                "39, offset off: paper/pt/per");
    for (const Scan& sc : scans) {
        std::printf("%-6.3f %-8.3f |", sc.sigma, sc.wall.grid.spacing);
        for (int lib = 0; lib < 3; ++lib) {
            for (EdgeFitNorm n : {EdgeFitNorm::Paper, EdgeFitNorm::PerPoint, EdgeFitNorm::Perimeter}) {
                FittingParams fp;
                fp.lambda = lambda;
                fp.edgeFit = n;
                if (lib == 2) fp.boundaryOffset = 0.0;
                const auto& ts = lib == 0 ? lib3 : lib39;
                const Rate r = score(sc, fitTemplates(sc.wall.grid, ts, fp), ts);
                std::printf(" %6d", r.right);
            }
            std::printf(" |");
        }
        std::printf("\n");
    }

    std::printf("\nCluster box quantile q (0 = facade_split's opening box), per-point EF (right of 30): 3 templates | 39 templates\n%-6s", "sigma");
    const double qs[] = {0.0, 0.02, 0.05, 0.1, 0.15};
    for (double q : qs) std::printf(" q=%-5.2f", q);
    std::printf(" |");
    for (double q : qs) std::printf(" q=%-5.2f", q);
    std::printf("\n");
    for (const Scan& sc : scans) {
        std::printf("%-6.3f", sc.sigma);
        for (const auto* lib : {&lib3, &lib39}) {
            for (double q : qs) {
                FittingParams fp;
                fp.lambda = lambda;
                fp.boxQuantile = q;
                std::printf(" %7d", score(sc, fitTemplates(sc.wall.grid, *lib, fp), *lib).right);
            }
            if (lib == &lib3) std::printf(" |");
        }
        std::printf("\n");
    }

    std::printf("\nLambda sweep, per-point EF (right of 30): 3 templates | 39 templates\n%-6s", "sigma");
    const double lambdas[] = {0.0, 0.25, 0.5, 0.75, 0.9, 1.0};
    for (double l : lambdas) std::printf(" l=%-5.2f", l);
    std::printf(" |");
    for (double l : lambdas) std::printf(" l=%-5.2f", l);
    std::printf("\n");
    for (const Scan& sc : scans) {
        std::printf("%-6.3f", sc.sigma);
        for (const auto* lib : {&lib3, &lib39}) {
            for (double l : lambdas) {
                FittingParams fp;
                fp.lambda = l;
                std::printf(" %7d", score(sc, fitTemplates(sc.wall.grid, *lib, fp), *lib).right);
            }
            if (lib == &lib3) std::printf(" |");
        }
        std::printf("\n");
    }

    std::printf("\nEq. 9 average RMSE (metres) of type A's 13 variants, each fitted alone to the 10 type-A windows, against the\n"
                "sigma = 0 boundary clusters; per-point EF, lambda %.2f. Paper (Fig. 22, true template, units not stated) beside.\n",
                lambda);
    const std::vector<CodedPlanarMesh> va = variantsOf(kTypedWindows[0]);
    for (bool grown : {false, true}) {
    std::printf("%s\n", grown ? "d(s) to the outline grown by half the point spacing (where boundary points lie on average):"
                               : "d(s) to the template's hole outline (Eq. 9 as written):");
    std::printf("%-6s %-7s", "sigma", "paper");
    for (const auto& v : va) std::printf(" %-7s", v.name.c_str());
    std::printf(" lowest\n");
    for (std::size_t si = 0; si < scans.size(); ++si) {
        const Scan& sc = scans[si];
        const auto gt = groundTruthClusters(scans[0], sc);
        std::printf("%-6.3f %-7.3f", sc.sigma, sigmas[si] == 0.0 ? paperRmse[0] : sigmas[si] == 0.05 ? paperRmse[1] : sigmas[si] == 0.075 ? paperRmse[2] : paperRmse[3]);
        double lowest = 1e9;
        std::string lowestName;
        for (const auto& v : va) {
            FittingParams fp;
            fp.lambda = lambda;
            const std::vector<CodedPlanarMesh> one{v};
            const std::vector<TemplatePlacement> ps = fitTemplates(sc.wall.grid, one, fp);
            // Keep the type-A windows, each with its ground-truth cluster.
            std::vector<TemplatePlacement> keep;
            std::vector<std::vector<glm::dvec2>> clusters;
            const std::vector<int> m = matchTruth(sc, ps, one);
            for (std::size_t k = 0; k < m.size(); ++k)
                if (sc.truth[k].type == 0 && m[k] >= 0) {
                    keep.push_back(ps[static_cast<std::size_t>(m[k])]);
                    clusters.push_back(gt[k]);
                }
            double r = averageFittingRmse(keep, one, clusters);
            if (grown) {
                // The same outline moved outward by half the spacing (the boundary offset fitting uses).
                const double d = 0.5 * sc.wall.grid.spacing;
                const auto b = v.bounds();
                const std::vector<CodedPlanarMesh> g{rectangleTemplate(v.name, b.width() + 2 * d, b.height() + 2 * d, kRecess)};
                for (auto& p : keep) {
                    p.x -= d;
                    p.y -= d;
                }
                r = averageFittingRmse(keep, g, clusters);
            }
            std::printf(" %-7.4f", r);
            if (r < lowest) {
                lowest = r;
                lowestName = v.name;
            }
        }
        std::printf(" %s\n", lowestName.c_str());
    }
    }

    std::printf("\nLayout regularisation (Eq. 8), 3 templates, per-point EF: centre error against the truth, metres (mean / max)\n");
    std::printf("%-6s %-17s %-17s %-26s\n", "sigma", "off", "on", "on, paper's constraint always");
    for (const Scan& sc : scans) {
        FittingParams fp;
        fp.lambda = lambda;
        const auto ps = fitTemplates(sc.wall.grid, lib3, fp);
        const Rate off = score(sc, ps, lib3);
        const RegularisationResult on = regulariseLayout(sc.wall.grid, lib3, ps);
        RegularisationParams always;
        always.maxGapSpread = 0.0;
        const RegularisationResult forced = regulariseLayout(sc.wall.grid, lib3, ps, always);
        const Rate a = score(sc, on.placements, lib3), b = score(sc, forced.placements, lib3);
        std::printf("%-6.3f %.3f / %.3f     %.3f / %.3f %s  %.3f / %.3f %s\n", sc.sigma, off.meanErr, off.maxErr, a.meanErr, a.maxErr,
                    on.columnSpacingEqual ? "(eq.)" : "     ", b.meanErr, b.maxErr, forced.columnSpacingEqual ? "(eq.)" : "");
    }

    std::printf("\nFitting CPU time, single thread, for 520 elements (the grid's 30 fitted repeatedly):\n");
    const Scan& sc = scans.back();
    const std::vector<CodedPlanarMesh> lib2{lib3[0], lib3[1]};
    for (const auto* lib : {&lib2, &lib3, &lib39}) {
        FittingParams fp;
        fp.lambda = lambda;
        std::size_t elements = 0;
        const double t0 = cpuMs();
        while (elements < 520) elements += fitTemplates(sc.wall.grid, *lib, fp).size();
        const double ms = (cpuMs() - t0) * 520.0 / static_cast<double>(elements);
        std::printf("  %2zu templates: %8.1f ms for 520 elements (%zu fitted); paper Table 2 (Fig. 15, 2 templates): 1.59 min = 95400 ms\n",
                    lib->size(), ms, elements);
    }
    std::printf("  baseline in the same run: splitting this scan (mapping + split) took %.1f ms\n", sc.splitMs);
    return 0;
}
