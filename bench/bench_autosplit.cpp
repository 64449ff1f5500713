// Automatic split (algo/photo/auto_split.h) per phase on procedural façades, Paper and Improved mode
// side by side, plus the paper-verbatim baselines (full-resolution row features, exact
// full-resolution low-pass) measured in the same run. Prints a table of medians (milliseconds).
// Run single-core, as the numbers in docs/autosplit.md were taken:
//   taskset -c 0 ./bench/bench_autosplit [repeats]

#include "algo/photo/auto_split.h"
#include "algo/photo/facade_generator.h"

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace fenestra;

namespace {

struct Row {
    std::string name;
    SplitTimings ms;
    std::size_t splits = 0;
    double cpuMs = 0.0;  // process CPU time per call: what the call costs when the core is shared
};

double processCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

Row measure(const std::string& name, const ImageRgb8& img, SplitDirection dir, const AutoSplitParams& p, int repeats) {
    const PixelRect whole{0, 0, img.width, img.height};
    std::vector<double> lp, di, cl, dp, to, cpu;
    std::size_t splits = 0;
    autoSplit(img, std::span(&whole, 1), dir, p);  // warm-up: first-touch page faults, OpenCV init
    for (int i = 0; i < repeats; ++i) {
        const double c0 = processCpuMs();
        const SplitResult r = autoSplit(img, std::span(&whole, 1), dir, p);
        cpu.push_back(processCpuMs() - c0);
        lp.push_back(r.ms.lowpassMs);
        di.push_back(r.ms.distancesMs);
        cl.push_back(r.ms.clusteringMs);
        dp.push_back(r.ms.dpMs);
        to.push_back(r.ms.totalMs);
        splits = r.regions[0].splits.size();
    }
    return {name, {median(lp), median(di), median(cl), median(dp), median(to)}, splits, median(cpu)};
}

void print(const Row& r, double baseline) {
    std::printf("  %-44s %8.2f %9.2f %10.2f %6.2f %8.2f %8.2f %7.2fx %6zu\n", r.name.c_str(), r.ms.lowpassMs,
                r.ms.distancesMs, r.ms.clusteringMs, r.ms.dpMs, r.ms.totalMs, r.cpuMs, baseline / r.cpuMs, r.splits);
}

}  // namespace

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    struct Case {
        const char* name;
        FacadeParams p;
        bool exactBaseline;
    };
    FacadeParams small;  // 1024×768, 4 floors × 6 columns
    small.noiseSigma = 6.0;
    small.shadow = true;
    FacadeParams big;
    big.width = big.height = 2048;
    big.floors = 8;
    big.columns = 10;
    big.windowWidth = 110;
    big.windowHeight = 150;
    big.marginTop = big.marginBottom = big.marginLeft = big.marginRight = 80;
    big.noiseSigma = 6.0;
    big.shadow = true;
    const Case cases[] = {{"1024x768", small, true}, {"2048x2048", big, false}};

    std::printf("bench_autosplit: median of %d runs, milliseconds per phase (k = 2)\n", repeats);
    for (const Case& c : cases) {
        const GeneratedFacade f = generateFacade(c.p);
        for (SplitDirection dir : {SplitDirection::Horizontal, SplitDirection::Vertical}) {
            std::printf("\n%s, %s:\n", c.name, dir == SplitDirection::Horizontal ? "rows (--dir h)" : "columns (--dir v)");
            std::printf("  %-44s %8s %9s %10s %6s %8s %8s %8s %6s\n", "configuration", "lowpass", "distances",
                        "clustering", "dp", "total", "cpu", "speedup", "splits");
            AutoSplitParams verbatim = defaultAutoSplitParams(AutoSplitMode::Paper);
            verbatim.featureSamples = 0;
            verbatim.exactLowpass = c.exactBaseline;
            const Row base = measure(c.exactBaseline ? "paper verbatim (full-res rows, exact low-pass)"
                                                     : "paper, full-res rows (decimated low-pass)",
                                     f.image, dir, verbatim, c.exactBaseline ? 1 : std::min(repeats, 3));
            print(base, base.cpuMs);
            if (c.exactBaseline) {
                AutoSplitParams fullRes = defaultAutoSplitParams(AutoSplitMode::Paper);
                fullRes.featureSamples = 0;
                print(measure("paper, full-res rows (decimated low-pass)", f.image, dir, fullRes, std::min(repeats, 3)),
                      base.cpuMs);
            }
            print(measure("paper (default: 256 samples/row)", f.image, dir, defaultAutoSplitParams(AutoSplitMode::Paper),
                          repeats),
                  base.cpuMs);
            print(measure("improved (default: 256 samples/row)", f.image, dir,
                          defaultAutoSplitParams(AutoSplitMode::Improved), repeats),
                  base.cpuMs);
        }
    }
    std::printf("\nPhases and total are wall-clock; cpu = process CPU time of the call (all threads), which\n"
                "is what it costs on a core that other processes share. speedup = cpu of the first row of\n"
                "the block / cpu of the row.\n");
    return 0;
}
