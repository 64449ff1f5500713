// bench_studio: is a 2,000-shape document fluid in the studio? Renders full frames (UI + façade
// view, and with the 2.5-D preview) offscreen and times the CPU per frame and per ImGui pass.
// Needs an X display (run under xvfb-run; the numbers are then for Mesa's llvmpipe software
// rasteriser, where the GPU work is CPU work too). Baseline in the same run: an empty document.
//   xvfb-run -a -s "-screen 0 1920x1200x24" taskset -c 0 bench_studio [frames]
#include "app/studio.h"

#include "algo/facade_generator.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>

using namespace fenestra;

namespace {

struct Timing {
    double cpuMs = 0;
    double wallMs = 0;
};

template <class F>
Timing measure(int n, F&& f) {
    for (int i = 0; i < 3; ++i) f();  // warm-up: first upload, font atlas, llvmpipe's lazy shader variants
    const std::clock_t c0 = std::clock();
    const auto w0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) f(i);
    const auto w1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    return {1000.0 * double(c1 - c0) / CLOCKS_PER_SEC / n, std::chrono::duration<double, std::milli>(w1 - w0).count() / n};
}

std::string rel(int parts) {
    std::string s;
    for (int i = 1; i < parts; ++i) {
        // Appended piecewise: `"," + std::to_string(...)` trips GCC 12's false -Wrestrict (PR 105651).
        if (!s.empty()) s += ',';
        s += std::to_string(double(i) / parts);
    }
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
    FacadeParams p;
    p.width = 1600;
    p.height = 1200;
    p.floors = 8;
    p.columns = 12;
    p.windowWidth = 80;
    p.windowHeight = 90;
    const std::string image = (std::filesystem::temp_directory_path() / "bench_studio_facade.png").string();
    saveImage(image, generateFacade(p).image);

    StudioOptions o;
    o.enableAutosave = false;
    o.offerRecovery = false;
    Studio empty(o);
    empty.initGraphics(1600, 1000, false);
    Studio st(o);
    st.initGraphics(1600, 1000, false);
    if (!st.openFile(image)) return 1;
    // 40 rows × 49 columns: 1,960 leaves, 2,001 shapes.
    st.runLine("split 0 dir=h rel=" + rel(40));
    std::string rows = "select";
    for (int r = 0; r < 40; ++r) rows += " 0/" + std::to_string(r);
    st.runLine(rows);
    st.runLine("split dir=v rel=" + rel(49));
    st.runLine("fill cluster");
    const std::size_t shapes = st.session().document().tree().size();

    std::printf("bench_studio: %zu shapes, window 1600x1000, %d frames each (CPU ms = process CPU time per frame)\n", shapes, frames);
    std::printf("%-52s %10s %10s %8s\n", "case", "CPU ms", "wall ms", "ratio");
    const Timing base = measure(frames, [&](int = 0) { empty.renderOffscreen(1); });
    std::printf("%-52s %10.2f %10.2f %8s\n", "baseline: empty document, full frame", base.cpuMs, base.wallMs, "1.00");
    auto row = [&](const char* name, const Timing& t) { std::printf("%-52s %10.2f %10.2f %8.2f\n", name, t.cpuMs, t.wallMs, t.cpuMs / base.cpuMs); };
    row("2k shapes: UI pass only (NewFrame..Render)", measure(frames, [&](int = 0) { st.uiPass(); }));
    row("2k shapes: full frame, idle (cached geometry)", measure(frames, [&](int = 0) { st.renderOffscreen(1); }));
    row("2k shapes: full frame, selection changes each frame", measure(frames, [&](int i = 0) {
            st.runLine("select 0/" + std::to_string(i % 40) + "/" + std::to_string(i % 49));
            st.renderOffscreen(1);
        }));
    row("2k shapes: full frame, depth edit each frame (undo)", measure(frames, [&](int i = 0) {
            st.runLine("set 0/" + std::to_string(i % 40) + "/3 depth=" + std::to_string(-(i % 7) - 1));
            st.renderOffscreen(1);
        }));
    row("2k shapes: full frame, idle (again, after the edits)", measure(frames, [&](int = 0) { st.renderOffscreen(1); }));
    st.runLine("view-preview on");
    row("2k shapes + 3-D preview: full frame, idle", measure(frames, [&](int = 0) { st.renderOffscreen(1); }));
    row("2k shapes + 3-D preview: depth edit each frame", measure(frames, [&](int i = 0) {
            st.runLine("set 0/" + std::to_string(i % 40) + "/5 depth=" + std::to_string(-(i % 7) - 1));
            st.renderOffscreen(1);
        }));
    return 0;
}
