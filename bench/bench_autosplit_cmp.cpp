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
// lattice, mirror, exp, k). Prints one row per method and split, and the median inside time per call.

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
    GridSplitParams gp = defaultAutoSplitParams(AutoSplitMode::Grid).grid;
    int kForced = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--data" && i + 1 < argc) { data = argv[++i]; continue; }
        if (a == "--only" && i + 1 < argc) { only = argv[++i]; continue; }
        if (a == "--tune") { tuneOnly = true; continue; }
        if (a == "--image" && i + 1 < argc) { imagePath = argv[++i]; continue; }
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
        else if (key == "addthr") gp.addThreshold = v;
        else if (key == "eblur") gp.edgeBlur = v;
        else if (key == "border") gp.borderFraction = v;
        else if (key == "lattice") gp.lattice = v != 0;
        else if (key == "ltol") gp.latticeTolerance = v;
        else if (key == "mirror") gp.mirror = v != 0;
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
        Counts cnt[2][2];  // [half][axis]
        std::vector<double> ms;
        for (const Sample& s : samples) {
            if (tuneOnly && s.id > 60) continue;
            const int half = s.id <= 60 ? 0 : 1;
            const PixelRect whole{0, 0, s.image.width, s.image.height};
            for (int axis = 0; axis < 2; ++axis) {
                const SplitDirection dir = axis == 0 ? SplitDirection::Horizontal : SplitDirection::Vertical;
                const auto t0 = std::chrono::steady_clock::now();
                const SplitResult r = autoSplit(s.image, std::span(&whole, 1), dir, c.params);
                ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                const auto& truth = axis == 0 ? s.truthH : s.truthV;
                const double ext = axis == 0 ? s.image.height : s.image.width;
                Counts& k = cnt[half][axis];
                score(k, r.regions[0].splits, truth, ext);
                if (std::getenv("CMP_EVAL_VERBOSE")) {
                    std::printf("  %03d %c tp %d pred %zu truth %zu  pred:", s.id, axis == 0 ? 'h' : 'v', matchCount(r.regions[0].splits, truth, g_tol * ext),
                                r.regions[0].splits.size(), truth.size());
                    for (int v : r.regions[0].splits) std::printf(" %d", v);
                    std::printf("  truth:");
                    for (double v : truth) std::printf(" %.0f", v);
                    std::printf("\n");
                }
            }
        }
        std::sort(ms.begin(), ms.end());
        for (int half = 0; half < (tuneOnly ? 1 : 2); ++half) {
            auto pr = [](const Counts& k) { return k.pred ? static_cast<double>(k.tp) / k.pred : 0.0; };
            auto rc = [](const Counts& k) { return k.truth ? static_cast<double>(k.tp) / k.truth : 0.0; };
            std::printf("%-36s %-8s %6.3f %6.3f %6.3f   %6.3f %6.3f %6.3f   %8.2f\n", c.name.c_str(), half == 0 ? "1-60" : "61-120",
                        pr(cnt[half][0]), rc(cnt[half][0]), cnt[half][0].f1(), pr(cnt[half][1]), rc(cnt[half][1]), cnt[half][1].f1(),
                        ms[ms.size() / 2]);
        }
    }
    return 0;
}
