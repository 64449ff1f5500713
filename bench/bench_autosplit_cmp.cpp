// Auto-split accuracy on the CMP façade photos (../shared/data/cmp, images 1-120), the protocol of
// docs/autosplit.md: the parameters were tuned on CMP 1-60 only; 61-120 is reported separately as
// the held-out set. Both axes (h = window top/bottom edges, v = window left/right edges), whole
// image as the region, for the paper mode (k = 2), the previous default (improved, k = 2) and the
// façade-grid default (no k given), all measured in this run.
//
// The matching is the one of ../shared/tools/score_splits_cmp.py (window boxes of the XML, label 3,
// swapped <x>/<y> tags; truth lines merged within tol·extent and kept inside 1-99 %; a prediction
// matches one unused truth line within tol·extent, predictions visited in increasing order; F1 pooled
// over the images of a split). bench/cmp_autosplit_eval.sh runs the shared scorer itself through the
// CLI on the same two halves.
//
//   ./bench/bench_autosplit_cmp [--data DIR] [--only paper|improved|grid] [--tune] [key=value ...]
// --tune scores CMP 1-60 only (what the parameters were chosen on).
// key=value overrides GridSplitParams for research (lambda, kpen, maxk, smooth, snap, border,
// lattice, mirror, clip, clipv, cmask, mdil, cw, finer, finerv, ends, endsv, fill, fillv, floorv, exp, k; see the parser). Prints one
// row per method and split, and the median inside time per call. Research aids (grid, 1-60 only
// where they show images): --draw DIR writes each image with its window boxes (green) and the
// grid lines (red); CMP_EVAL_VERBOSE=1 prints per image the matches, lines and truth;
// CMP_EVAL_ORACLE=1 adds the F1 of the best ranked alternative per image (an upper bound of any
// per-image choice); CMP_EVAL_ALTS=1 prints every alternative of every 1-60 image with its matches.

#include "algo/photo/auto_split.h"
#include "algo/photo/window_grid.h"
#include "../tests/common/cmp_facades.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace fenestra;
using namespace fenestra::cmp;

namespace {

const double g_tol = kTolerance;

}  // namespace

int main(int argc, char** argv) {
    std::string data = std::string(FENESTRA_SHARED_DATA) + "/cmp";
    std::string only;
    bool tuneOnly = false;
    std::string imagePath;  // research: print the grid alternatives of one image and stop  // research: score 1-60 only (never look at the held-out half while tuning)
    std::string drawDir;  // research: write each scored 1-60 image with its window boxes (green) and the grid lines (red) here
    GridSplitParams gp = defaultAutoSplitParams(AutoSplitMode::Grid).grid;
    int kForced = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--data" && i + 1 < argc) { data = argv[++i]; continue; }
        if (a == "--only" && i + 1 < argc) { only = argv[++i]; continue; }
        if (a == "--tune") { tuneOnly = true; continue; }
        if (a == "--image" && i + 1 < argc) { imagePath = argv[++i]; continue; }
        if (a == "--draw" && i + 1 < argc) { drawDir = argv[++i]; continue; }
        const auto eq = a.find('=');
        if (eq == std::string::npos) { std::fprintf(stderr, "unknown argument %s\n", a.c_str()); return 2; }
        const std::string key = a.substr(0, eq);
        const double v = std::atof(a.c_str() + eq + 1);
        if (key == "lambda") gp.lambda = v;
        else if (key == "kpen") gp.kPenalty = v;
        else if (key == "maxk") gp.maxK = static_cast<int>(v);
        else if (key == "smooth") gp.smoothFraction = v;
        else if (key == "snap") gp.snapFraction = v;
        else if (key == "bblur") gp.bandBlur = v;
        else if (key == "minseg") gp.minSegment = v;
        else if (key == "near") gp.nearFraction = v;
        else if (key == "minedge") gp.minEdge = v;
        else if (key == "outer") gp.outerFraction = v;
        else if (key == "darkv") gp.darkWeightV = v;
        else if (key == "detrendv") gp.detrendV = v;
        else if (key == "maxkv") gp.maxKV = static_cast<int>(v);
        else if (key == "latticev") gp.latticeV = v != 0;
        else if (key == "cmaskv") gp.crossMaskV = v != 0;
        else if (key == "minsym") gp.minSymmetry = v;
        else if (key == "mthr") gp.mirrorThreshold = v;
        else if (key == "detrend") gp.detrend = v;
        else if (key == "ldrop") gp.latticeDrop = v != 0;
        else if (key == "ladd") gp.latticeAdd = v != 0;
        else if (key == "minper") gp.minPeriodicity = v;
        else if (key == "dark") gp.darkWeight = v;
        else if (key == "cmask") gp.crossMask = v != 0;
        else if (key == "minmask") gp.minMask = v;
        else if (key == "mdil") gp.maskDilation = v;
        else if (key == "clip") gp.clip = v;
        else if (key == "clipv") gp.clipV = v;
        else if (key == "cw") gp.contrastWeight = v;
        else if (key == "finer") gp.finerLines = v;
        else if (key == "finerv") gp.finerLinesV = v;
        else if (key == "addthr") gp.addThreshold = v;
        else if (key == "eblur") gp.edgeBlur = v;
        else if (key == "border") gp.borderFraction = v;
        else if (key == "lattice") gp.lattice = v != 0;
        else if (key == "ltol") gp.latticeTolerance = v;
        else if (key == "mirror") gp.mirror = v != 0;
        else if (key == "ends") gp.endKinds = v != 0;
        else if (key == "endsv") gp.endKindsV = v != 0;
        else if (key == "fill") gp.pairFill = v;
        else if (key == "fillv") gp.pairFillV = v;
        else if (key == "floorv") gp.floorRefineV = v;
        else if (key == "exp") gp.experiment = static_cast<int>(v);
        else if (key == "k") kForced = static_cast<int>(v);
        else { std::fprintf(stderr, "unknown key %s\n", key.c_str()); return 2; }
    }
    gp.k = kForced;
    if (!imagePath.empty()) {
        const ImageRgb8 img = loadImage(imagePath);
        const PixelRect whole{0, 0, img.width, img.height};
        AutoSplitParams ap = defaultAutoSplitParams(AutoSplitMode::Grid);
        ap.grid = gp;
        ap.k = kForced;
        for (int axis = 0; axis < 2; ++axis) {
            const SplitResult r = autoSplit(img, std::span(&whole, 1), axis ? SplitDirection::Vertical : SplitDirection::Horizontal, ap);
            for (const SplitAlternative& alt : r.alternatives) {
                std::printf("%c %-32s %10.2f:", axis ? 'v' : 'h', alt.description.c_str(), alt.score);
                for (int v : alt.regions[0].splits) std::printf(" %d", v);
                std::printf("\n");
            }
        }
        return 0;
    }
    if (!std::filesystem::exists(data + "/cmp_b0001.xml")) {
        std::printf("CMP data not found in %s: nothing measured\n", data.c_str());
        return 0;
    }
    const std::vector<Sample> samples = loadSamples(data, 1, 120);

    struct Config {
        std::string name;
        AutoSplitParams params;
    };
    std::vector<Config> configs;
    AutoSplitParams paper = defaultAutoSplitParams(AutoSplitMode::Paper);
    AutoSplitParams improved = defaultAutoSplitParams(AutoSplitMode::Improved);
    AutoSplitParams grid = defaultAutoSplitParams(AutoSplitMode::Grid);
    grid.grid = gp;
    grid.k = kForced;
    if (only.empty() || only == "paper") configs.push_back({"paper, k=2", paper});
    if (only.empty() || only == "improved") configs.push_back({"previous default (improved, k=2)", improved});
    if (only.empty() || only == "grid") configs.push_back({kForced ? "grid, k forced" : "grid (new default, no k)", grid});

    {
        // Inside time on a 500×600 region (the speed target, <= 5 ms), per mode and axis.
        const Sample* big = nullptr;
        for (const Sample& s : samples)
            if (s.image.width >= 500 && s.image.height >= 600) { big = &s; break; }
        if (big) {
            const PixelRect region{0, 0, 500, 600};
            std::printf("inside time, 500x600 region of cmp_b%04d, median of 15, wall ms (thread cpu ms):", big->id);
            const std::pair<const char*, AutoSplitMode> modes[] = {{"paper", AutoSplitMode::Paper}, {"improved", AutoSplitMode::Improved}, {"grid", AutoSplitMode::Grid}};
            for (const auto& [name, mode] : modes) {
                AutoSplitParams ap = defaultAutoSplitParams(mode);
                if (mode == AutoSplitMode::Grid) ap.grid = gp;
                for (int axis = 0; axis < 2; ++axis) {
                    std::vector<double> t, cpu;
                    for (int i = 0; i < 15; ++i) {
                        timespec c0{}, c1{};
                        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
                        t.push_back(autoSplit(big->image, std::span(&region, 1), axis ? SplitDirection::Vertical : SplitDirection::Horizontal, ap).ms.totalMs);
                        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
                        cpu.push_back((c1.tv_sec - c0.tv_sec) * 1e3 + (c1.tv_nsec - c0.tv_nsec) * 1e-6);
                    }
                    std::sort(t.begin(), t.end());
                    std::sort(cpu.begin(), cpu.end());
                    std::printf("  %s %c %.2f (cpu %.2f)", name, axis ? 'v' : 'h', t[t.size() / 2], cpu[cpu.size() / 2]);
                }
            }
            std::printf("\n");
        }
    }
    if (only == "speed") return 0;
    std::printf("CMP auto-split, whole image, tol %.3f of the extent; tuned on 1-60, 61-120 held out\n", g_tol);
    std::printf("%-36s %-8s %6s %6s %6s   %6s %6s %6s   %8s\n", "method", "images", "P h", "R h", "F1 h", "P v", "R v", "F1 v",
                "ms med");
    for (const Config& c : configs) {
        Counts cnt[2][2];     // [half][axis]
        Counts oracle[2][2];  // research: the best of the alternatives per image (an upper bound of a per-image choice)
        std::vector<double> ms;
        for (const Sample& s : samples) {
            if (tuneOnly && s.id > 60) continue;
            const int half = s.id <= 60 ? 0 : 1;
            const PixelRect whole{0, 0, s.image.width, s.image.height};
            ImageRgb8 drawn;
            const bool draw = !drawDir.empty() && s.id <= 60 && c.params.mode == AutoSplitMode::Grid;
            if (draw) {
                drawn = s.image;
                auto put = [&](int x, int y, int r, int g, int b) {
                    if (x < 0 || y < 0 || x >= drawn.width || y >= drawn.height) return;
                    std::uint8_t* px = drawn.at(x, y);
                    px[0] = static_cast<std::uint8_t>(r), px[1] = static_cast<std::uint8_t>(g), px[2] = static_cast<std::uint8_t>(b);
                };
                char xml[64];
                std::snprintf(xml, sizeof xml, "/cmp_b%04d.xml", s.id);
                for (const Box& b : windowBoxes(data + xml)) {
                    const int x0 = static_cast<int>(b.c0 * s.image.width), x1 = static_cast<int>(b.c1 * s.image.width);
                    const int y0 = static_cast<int>(b.r0 * s.image.height), y1 = static_cast<int>(b.r1 * s.image.height);
                    for (int x = x0; x <= x1; ++x) put(x, y0, 0, 255, 0), put(x, y1, 0, 255, 0);
                    for (int y = y0; y <= y1; ++y) put(x0, y, 0, 255, 0), put(x1, y, 0, 255, 0);
                }
            }
            for (int axis = 0; axis < 2; ++axis) {
                const SplitDirection dir = axis == 0 ? SplitDirection::Horizontal : SplitDirection::Vertical;
                const auto t0 = std::chrono::steady_clock::now();
                const SplitResult r = autoSplit(s.image, std::span(&whole, 1), dir, c.params);
                ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                const auto& truth = axis == 0 ? s.truthH : s.truthV;
                const double ext = axis == 0 ? s.image.height : s.image.width;
                Counts& k = cnt[half][axis];
                score(k, r.regions[0].splits, truth, ext);
                {
                    const std::vector<int>* best = &r.regions[0].splits;
                    double bestF = -1.0;
                    for (const SplitAlternative& alt : r.alternatives) {
                        Counts one;
                        score(one, alt.regions[0].splits, truth, ext);
                        if (one.f1() > bestF) bestF = one.f1(), best = &alt.regions[0].splits;
                    }
                    score(oracle[half][axis], *best, truth, ext);
                    if (std::getenv("CMP_EVAL_ALTS") && half == 0)
                        for (const SplitAlternative& alt : r.alternatives) {
                            std::printf("ALT %03d %c %d %d %d %.3f %d |", s.id, axis == 0 ? 'h' : 'v', matchCount(alt.regions[0].splits, truth, g_tol * ext),
                                        static_cast<int>(alt.regions[0].splits.size()), static_cast<int>(truth.size()), alt.score, alt.k);
                            for (int v : alt.regions[0].splits) std::printf(" %d", v);
                            std::printf(" |");
                            for (int v : alt.regions[0].segmentLabels) std::printf(" %d", v);
                            std::printf(" | %d %s\n", static_cast<int>(ext), alt.description.c_str());
                        }
                }
                if (draw)
                    for (int v : r.regions[0].splits)
                        for (int t = 0; t < (axis == 0 ? drawn.width : drawn.height); t += (t % 8 < 5 ? 1 : 4)) {
                            std::uint8_t* px = axis == 0 ? drawn.at(t, std::clamp(v, 0, drawn.height - 1)) : drawn.at(std::clamp(v, 0, drawn.width - 1), t);
                            px[0] = 255, px[1] = 0, px[2] = 0;
                        }
                if (std::getenv("CMP_EVAL_VERBOSE")) {
                    std::printf("  %03d %c tp %d pred %zu truth %zu  pred:", s.id, axis == 0 ? 'h' : 'v', matchCount(r.regions[0].splits, truth, g_tol * ext),
                                r.regions[0].splits.size(), truth.size());
                    for (int v : r.regions[0].splits) std::printf(" %d", v);
                    std::printf("  truth:");
                    for (double v : truth) std::printf(" %.0f", v);
                    std::printf("\n");
                }
            }
            if (draw) {
                char out[64];
                std::snprintf(out, sizeof out, "/%03d.png", s.id);
                saveImage(drawDir + out, drawn);
            }
        }
        std::sort(ms.begin(), ms.end());
        for (int half = 0; half < (tuneOnly ? 1 : 2); ++half) {
            auto pr = [](const Counts& k) { return k.pred ? static_cast<double>(k.tp) / k.pred : 0.0; };
            auto rc = [](const Counts& k) { return k.truth ? static_cast<double>(k.tp) / k.truth : 0.0; };
            std::printf("%-36s %-8s %6.3f %6.3f %6.3f   %6.3f %6.3f %6.3f   %8.2f\n", c.name.c_str(), half == 0 ? "1-60" : "61-120",
                        pr(cnt[half][0]), rc(cnt[half][0]), cnt[half][0].f1(), pr(cnt[half][1]), rc(cnt[half][1]), cnt[half][1].f1(),
                        ms[ms.size() / 2]);
            if (std::getenv("CMP_EVAL_ORACLE"))
                std::printf("%-36s %-8s %6.3f %6.3f %6.3f   %6.3f %6.3f %6.3f\n", "  best alternative per image", half == 0 ? "1-60" : "61-120",
                            pr(oracle[half][0]), rc(oracle[half][0]), oracle[half][0].f1(), pr(oracle[half][1]), rc(oracle[half][1]), oracle[half][1].f1());
        }
    }
    return 0;
}
