// Sculpting speed (issue 6) beside Peethambaran & Wang 2017, Table 2: the 520 façade elements of
// Fig. 15 were sculpted in 3.068 min with Nef polyhedra, one box at a time. Targets: the exact mesh
// of 520 elements in under 0.5 s, the live preview rebuilt in under 100 ms, single core (run with
// taskset -c 0).
//
// Façade: a box building whose front wall carries n window recesses {-(0.5/0)$} of 1.2 × 1.5 m on a
// grid 2 m × 3 m (the templates of Table 1 are single-code recesses), plus, for 520, a variant where
// every fourth element is the paper's balcony f2 (three codes). Baseline in the same run: one
// corefinement of the wall with a single recess, so the ratio says how many single booleans a
// whole façade costs. Each case runs 3 times (exact 2,000 and the sequential cases once); the
// fastest run is shown, as wall-clock and as process CPU time (the honest single-core number when
// the machine is shared: wall-clock then includes other jobs' time slices). The exact path at 2,000 is skipped when 520 took more than 15 s.
//
//   taskset -c 0 build/bench/bench_sculpt [--quick]     (--quick: 52 and 520 only)

#include "algo/sculpt/sculpt.h"
#include "algo/sculpt/sculpt_preview.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

using namespace fenestra;
using namespace fenestra::sculpt;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
// CPU time of this process: on a machine shared with other jobs the wall clock also counts the time
// the scheduler gave to them.
double cpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct Facade {
    Mesh coarse;
    std::vector<PlacedElement> elements;
};

Mesh boxModel(glm::dvec3 lo, glm::dvec3 hi) {
    Mesh m;
    for (int i = 0; i < 8; ++i) m.vertices.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    return m;
}

CodedPlanarMesh rect(double w, double h, std::vector<FaceCode> codes) {
    CodedPlanarMesh t;
    t.name.assign(1, 'T');  // (GCC 12 reports a false -Wrestrict for t.name = "T")
    t.vertices = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    t.faces.push_back({{0, 1, 2, 3}, std::move(codes)});
    return t;
}

Facade facade(int n, bool balconies) {
    const int cols = static_cast<int>(std::ceil(std::sqrt(2.0 * n)));
    const int rows = (n + cols - 1) / cols;
    Facade f;
    const double width = 2.0 * cols + 1.0, height = 3.0 * rows + 1.0;
    f.coarse = boxModel({0, 0, 0}, {width, 12.0, height});
    lidar::WallFrame2D frame;
    frame.origin = {0, 0, 0};
    frame.u = {1, 0, 0};
    frame.v = {0, 0, 1};
    frame.normal = {0, -1, 0};
    frame.width = width;
    frame.height = height;
    const std::vector<FaceCode> window{{SculptOp::Difference, 0.5, 0.0, SculptDirection::Into}};
    const std::vector<FaceCode> balcony{{SculptOp::Union, 0.5, 0.0, SculptDirection::OutOf},
                                        {SculptOp::Difference, 0.5, 0.05, SculptDirection::Down},
                                        {SculptOp::Difference, 0.1, 0.0, SculptDirection::Into}};
    for (int i = 0; i < n; ++i) {
        PlacedElement e;
        const bool b = balconies && i % 4 == 0;
        e.cpm = b ? rect(1.6, 1.2, balcony) : rect(1.2, 1.5, window);
        e.frame = frame;
        e.position = {1.0 + 2.0 * (i % cols), 1.0 + 3.0 * (i / cols)};
        f.elements.push_back(e);
    }
    return f;
}

struct Run {
    double ms = 1e300;
    double cpu = 1e300;
    SculptStats stats;
    MeshCheck check;
};

Run best(const Facade& f, SculptOptions opt, int repeats) {
    Run r;
    const auto boxes = buildSculptBoxes(f.elements);
    for (int i = 0; i < repeats; ++i) {
        const auto t = Clock::now();
        const double c0 = cpuMs();
        SculptResult res = sculpt::sculpt(f.coarse, boxes, opt);
        const double ms = msSince(t);
        r.cpu = std::min(r.cpu, cpuMs() - c0);
        if (ms < r.ms) {
            r.ms = ms;
            r.stats = res.stats;
        }
        if (i == 0) r.check = checkMesh(res.mesh);  // not timed
    }
    return r;
}

// "nef (sequential: why)" → "nef (sequential)": the reason is long, the fallback line says enough.
std::string shortPath(const std::string& p) {
    const auto colon = p.find(':');
    return colon == std::string::npos ? p : p.substr(0, colon) + ")";
}

void row(const char* name, std::size_t elements, const Run& r, double baseline, double paperMin) {
    char paper[32] = "";
    if (paperMin > 0) std::snprintf(paper, sizeof paper, "paper %.3f min", paperMin);
    std::printf("%-22s %6zu %6zu  %-26s %10.1f %9.1f %8.1f %8.1f %8.1f %8.1f %7.0fx  %-5s %s\n", name, elements, r.stats.boxCount,
                shortPath(r.stats.path).c_str(), r.ms, r.cpu, r.stats.msConvert, r.stats.msBoolean, r.stats.msOutput,
                r.stats.msCheck, r.cpu / baseline, r.check.ok() ? "ok" : "FAIL", paper);
    if (!r.check.ok()) std::printf("    check: %s\n", r.check.summary().c_str());
    if (!r.stats.fallbackReason.empty() && r.stats.fallbackReason != "the exact path was requested")
        std::printf("    fallback: %s\n", r.stats.fallbackReason.c_str());
    if (!r.stats.note.empty()) std::printf("    note: %s\n", r.stats.note.c_str());
}

}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    SculptOptions fast, exact, fastSeq, exactSeq, fastUnchecked, fastEpick;
    fastUnchecked.checkOutput = false;
    fastEpick.exactConstructions = false;
    exact.path = SculptOptions::Path::Nef;
    fastSeq.staged = false;
    exactSeq.path = SculptOptions::Path::Nef;
    exactSeq.staged = false;

    const Facade one = facade(1, false);
    const double baseline = best(one, fast, 5).cpu;
    std::printf("baseline: one corefinement of the wall with one recess: %.2f ms CPU\n", baseline);
    std::printf("(stage columns convert/boolean/output/check are wall-clock ms of the fastest run)\n\n");
    std::printf("%-22s %6s %6s  %-26s %10s %9s %8s %8s %8s %8s %8s  %-5s\n", "case", "elems", "boxes", "path", "wall ms", "cpu ms",
                "convert", "boolean", "output", "check", "cpu/base", "valid");

    double exact520 = 0.0;
    for (int n : {52, 520, 2000}) {
        if (quick && n == 2000) continue;
        const Facade f = facade(n, false);
        const double paper = n == 520 ? 3.068 : 0.0;
        const Run rf = best(f, fast, 3);
        row("windows", static_cast<std::size_t>(n), rf, baseline, paper);
        if (n == 520) {
            row("windows, no checkMesh", 520, best(f, fastUnchecked, 3), baseline, paper);
            row("windows, Epick", 520, best(f, fastEpick, 3), baseline, paper);
        }
        if (n == 2000 && exact520 > 15000.0) {
            std::printf("%-22s %6d         nef: skipped (520 took %.1f s; 2,000 would exceed 60 s)\n", "windows", n, exact520 / 1000.0);
        } else {
            const Run re = best(f, exact, n == 2000 ? 1 : 3);
            if (n == 520) exact520 = re.ms;
            row("windows", static_cast<std::size_t>(n), re, baseline, paper);
        }
        if (n == 52) {
            row("windows, one at a time", 52, best(f, fastSeq, 1), baseline, 0.0);
            row("windows, one at a time", 52, best(f, exactSeq, 1), baseline, 0.0);
        }
    }
    {
        const Facade f = facade(520, true);
        const Run rf = best(f, fast, 3);
        row("1/4 balconies f2", 520, rf, baseline, 3.068);
        const Run re = best(f, exact, 1);
        row("1/4 balconies f2", 520, re, baseline, 3.068);
    }

    // Live preview of 520 elements.
    std::printf("\npreview, 520 elements (1/4 balconies):\n");
    const Facade f = facade(520, true);
    double build = 1e300, all = 1e300, single = 1e300;
    std::size_t tris = 0;
    for (int i = 0; i < 5; ++i) {
        auto t = Clock::now();
        SculptPreview p(f.coarse, f.elements);
        build = std::min(build, msSince(t));
        tris = p.mesh().faces.size();
        t = Clock::now();
        p.setDepthScale(1.0 + 0.1 * i);
        all = std::min(all, msSince(t));
        t = Clock::now();
        p.setDepthScale(static_cast<std::size_t>(7), 0.5 + 0.1 * i);
        single = std::min(single, msSince(t));
    }
    std::printf("  full rebuild (holes triangulated, boxes): %8.2f ms  (%zu faces)\n", build, tris);
    std::printf("  depth slider, all elements:               %8.2f ms\n", all);
    std::printf("  depth slider, one element:                %8.4f ms\n", single);
    return 0;
}
