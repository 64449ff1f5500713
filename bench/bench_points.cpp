// Point rendering on this machine's GL (Mesa llvmpipe under Xvfb here): upload time and frame
// time for ~5 M points offscreen (1280 x 800) at full density and with point budgets.
// Run: taskset -c 0 xvfb-run -a ./bench_points [points]   (LP_NUM_THREADS=1 is set for one core)

#include "algo/scan_tools.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/synthetic_scanner.h"
#include "render/engine.h"
#include "render/scan_camera.h"
#include "render/scan_renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

using namespace fenestra;
using namespace fenestra::render;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

int main(int argc, char** argv) {
    // llvmpipe spreads rasterisation over all cores unless told otherwise.
    setenv("LP_NUM_THREADS", "1", 0);
    const std::size_t target = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 5000000;
    synth::ScanOptions so;
    so.targetPoints = target;
    so.sigma = 0.01;
    auto t0 = Clock::now();
    auto cloud = std::make_shared<PointCloud>(synth::scanBuilding(synth::defaultBuilding(), so).cloud);
    std::printf("bench_points: %zu points (synthetic scan, %.2f s), 1280 x 800 offscreen\n", cloud->size(), since(t0));

    GlContext ctx(ContextOptions{64, 64, false, "bench_points"});
    std::printf("GL: %s | %s | LP_NUM_THREADS=%s\n", ctx.versionString().c_str(), ctx.rendererString().c_str(),
                std::getenv("LP_NUM_THREADS"));
    RenderTarget rt(1280, 800);
    rt.bind();

    t0 = Clock::now();
    const auto order = lodOrder(*cloud);
    std::printf("%-40s %8.3f s\n", "LOD order alone", since(t0));

    ScanLayers layers;
    ScanLayer l;
    l.id = 1;
    l.name = "scan";
    l.cloud = cloud;
    layers.add(l);
    ScanRenderer renderer;
    ScanDrawSettings s;
    s.colorMode = PointColorMode::Height;
    s.pointSize = 1.0f;
    t0 = Clock::now();
    renderer.sync(layers, s);
    std::printf("%-40s %8.3f s  (LOD order + colours + upload, once)\n", "upload", since(t0));

    ScanCamera cam;
    cam.yaw = 0.3;
    cam.pitch = -0.2;
    glm::dvec3 lo(1e300), hi(-1e300);
    for (std::size_t i = 0; i < cloud->size(); i += 97) {
        lo = glm::min(lo, cloud->world(i));
        hi = glm::max(hi, cloud->world(i));
    }
    cam.fit(lo, hi);

    for (std::size_t budget : {std::size_t(0), std::size_t(2000000), std::size_t(1000000), std::size_t(500000), std::size_t(250000)}) {
        s.budget = budget;
        std::vector<double> times;
        for (int f = 0; f < 6; ++f) {
            cam.orbit(0.01, 0.0);
            const auto tf = Clock::now();
            beginView(ViewRect{0, 0, 1280, 800}, 800, glm::vec4(0.1f, 0.1f, 0.1f, 1.0f));
            renderer.sync(layers, s);
            renderer.draw(layers, cam.view(renderer.origin()), cam.projection(1.6), s);
            endView();
            glFinish();
            if (f > 0) times.push_back(since(tf) * 1e3);  // first frame warms caches
        }
        std::sort(times.begin(), times.end());
        std::printf("frame, budget %-26s %8.1f ms median (%zu points drawn, %.1f fps)\n",
                    budget == 0 ? "all" : std::to_string(budget).c_str(), times[times.size() / 2],
                    renderer.lastDrawnPoints(), 1e3 / times[times.size() / 2]);
    }
    std::printf("geometry uploads: %zu (must be 1)\n", renderer.geometryUploads());
    return 0;
}
