// bench_studio: is a 2,000-shape document fluid in the studio? Renders full frames (UI + façade
// view, and with the 2.5-D preview) offscreen and times the CPU per frame and per ImGui pass.
// Needs an X display (run under xvfb-run; the numbers are then for Mesa's llvmpipe software
// rasteriser, where the GPU work is CPU work too). Baseline in the same run: an empty document.
//   xvfb-run -a -s "-screen 0 1920x1200x24" taskset -c 0 bench_studio [frames]
#include "app/studio.h"

#include "algo/photo/facade_generator.h"
#include "algo/sculpt/sculpt.h"
#include "algo/sculpt/sculpt_preview.h"
#include "render/mesh_preview_renderer.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>

#include <epoxy/gl.h>

using namespace fenestra;

namespace {

void glFinishForBench() { glFinish(); }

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

// The sculpt view's live depth slider (issue 6): a box building whose front wall carries n window
// recesses {-(0.5/0)$} of 1.4 × 1.8 m on a 2 m × 3 m grid, as the studio's SculptView shows it. The
// CPU part (a full preview build on a new revision, the in-place depth update of a drag) and the GPU
// part (triangulation + upload, one draw of 800×600 with glFinish) are timed separately: on llvmpipe
// the draw is CPU rasterisation and says little about a real GPU.
void sculptPreviewBench(int frames) {
    for (int n : {52, 520, 2000}) {
        const int cols = 26, rows = (n + cols - 1) / cols;
        const double W = cols * 2.0 + 2.0, H = rows * 3.0 + 2.0;
        Mesh coarse;
        for (int i = 0; i < 8; ++i) coarse.vertices.push_back({(i & 1) ? W : 0.0, (i & 2) ? 12.0 : 0.0, (i & 4) ? H : 0.0});
        coarse.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        lidar::WallFrame2D frame;
        frame.width = W;
        frame.height = H;
        const CodedPlanarMesh window = rectangleTemplate("W", 1.4, 1.8, {{SculptOp::Difference, 0.5, 0.0, SculptDirection::Into}});
        std::vector<sculpt::PlacedElement> elements;
        for (int i = 0; i < n; ++i) elements.push_back({window, frame, {1.3 + 2.0 * (i % cols), 1.6 + 3.0 * (i / cols)}, 1.0});
        using Clock = std::chrono::steady_clock;
        auto ms = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
        double build = 1e300, update = 1e300, upload = 1e300, tri = 1e300, draw = 1e300;
        std::unique_ptr<sculpt::SculptPreview> preview;
        for (int r = 0; r < 3; ++r) {
            const auto t0 = Clock::now();
            preview = std::make_unique<sculpt::SculptPreview>(coarse, elements);
            build = std::min(build, ms(t0));
        }
        render::MeshPreviewRenderer renderer;
        render::RenderTarget target(800, 600);
        render::OrbitCamera cam;
        renderer.setMesh(preview->mesh(), 0);
        renderer.frame(cam, 800.0f / 600.0f);
        for (int i = 0; i < frames; ++i) {
            // One slider step: every element's depth, as SculptView::applyDrag does.
            auto t0 = Clock::now();
            const double scale = 1.0 + 0.05 * (i % 20);
            for (std::size_t e = 0; e < elements.size(); ++e) preview->setDepthScale(e, scale);
            update = std::min(update, ms(t0));
            renderer.setMesh(preview->mesh(), std::uint64_t(i) + 1);
            upload = std::min(upload, renderer.lastUploadMs());
            tri = std::min(tri, renderer.lastTriangulateMs());
            target.bind();
            render::beginView({0, 0, 800, 600}, 600, {0.2f, 0.22f, 0.26f, 1.0f});
            t0 = Clock::now();
            renderer.draw(cam, {0, 0, 800, 600});
            glFinishForBench();
            draw = std::min(draw, ms(t0));
            render::endView();
        }
        std::printf("sculpt preview, %4d elements (%6zu triangles): full build %7.2f ms | drag step: depth update %6.2f ms + triangulate/upload %6.2f ms "
                    "= %6.2f ms (target < 100; of the upload %.2f ms CPU triangulation) | draw 800x600 %7.2f ms\n",
                    n, renderer.triangleCount(), build, update, upload, update + upload, tri, draw);
    }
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
    std::printf("\n(best of %d steps each, single core under taskset -c 0)\n", frames);
    sculptPreviewBench(frames);
    return 0;
}
