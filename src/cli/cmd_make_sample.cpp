// fenestra-cli make-sample OUT.png [--width W --height H --floors F --columns C --window-width
//   --window-height --noise S --illumination G --shadow --seed N] [--truth OUT.json]
//   [--noise-grain G]
// Writes a procedural façade (algo/photo/facade_generator.h) and, with --truth, its ground truth and the
// parameters that reproduce it. The bundled assets/facade_sample.png was made with
//   fenestra-cli make-sample assets/facade_sample.png --truth assets/facade_sample_truth.json
// (the defaults below).

#include "algo/photo/facade_generator.h"
#include "io/image_io.h"
#include "cli/cli_command.h"
#include "model/atomic_file.h"

#include <iostream>
#include <memory>
#include <string>

namespace fenestra::cli {
namespace {

struct Options {
    std::string out;
    std::string truth;
    std::string labels;
    FacadeParams p;
};

// The bundled sample: a 1024×768 façade, 4 floors × 6 windows, noise drawn per 2×2 cell (per-pixel noise
// does not compress below the 600 KB budget), illumination gradient, cast shadow.
FacadeParams sampleDefaults() {
    FacadeParams p;
    p.noiseSigma = 3.0;
    p.noiseGrain = 2;
    p.illumination = 0.3;
    p.shadow = true;
    p.seed = 2012;
    return p;
}

int run(const Options& o) {
    const GeneratedFacade f = generateFacade(o.p);
    saveFacadePng(o.out, f.image);
    if (!o.truth.empty()) writeFileAtomically(o.truth, facadeTruthJson(o.p, f));
    if (!o.labels.empty()) {
        // CMP's class ids (effort --truth reads this): 2 = façade, 3 = window.
        ImageGray8 labels(f.image.width, f.image.height);
        std::fill(labels.data.begin(), labels.data.end(), std::uint8_t{2});
        for (const PixelRect& w : f.windows)
            for (int y = w.y; y < w.y + w.h; ++y)
                std::fill_n(labels.data.begin() + static_cast<std::ptrdiff_t>(y) * labels.width + w.x, w.w, std::uint8_t{3});
        saveImage(o.labels, labels, ImageWriteOptions{9, false, 95});
    }
    std::cout << o.out << ": " << o.p.width << "x" << o.p.height << ", " << f.windows.size() << " windows ("
              << o.p.floors << " floors x " << o.p.columns << " columns), seed " << o.p.seed << "\n";
    if (!o.truth.empty()) std::cout << o.truth << ": ground truth written\n";
    if (!o.labels.empty()) std::cout << o.labels << ": label map written (CMP ids: 2 facade, 3 window)\n";
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<Options>();
    o->p = sampleDefaults();
    sub.add_option("out", o->out, "Output PNG (written at maximum compression)")->required();
    sub.add_option("--truth", o->truth, "Write the ground truth (windows, row/column edges, parameters) as JSON");
    sub.add_option("--labels", o->labels, "Write the windows as a label map PNG (CMP class ids: 2 facade, 3 window)");
    sub.add_option("--width", o->p.width, "Image width in pixels")->capture_default_str();
    sub.add_option("--height", o->p.height, "Image height in pixels")->capture_default_str();
    sub.add_option("--floors", o->p.floors, "Rows of windows")->capture_default_str();
    sub.add_option("--columns", o->p.columns, "Windows per floor")->capture_default_str();
    sub.add_option("--window-width", o->p.windowWidth, "Window width in pixels")->capture_default_str();
    sub.add_option("--window-height", o->p.windowHeight, "Window height in pixels")->capture_default_str();
    sub.add_option("--noise", o->p.noiseSigma, "Noise sigma in grey levels")->capture_default_str();
    sub.add_option("--noise-grain", o->p.noiseGrain, "Noise cell size in pixels")->capture_default_str();
    sub.add_option("--illumination", o->p.illumination, "Illumination gradient (fraction)")->capture_default_str();
    sub.add_flag("--shadow,!--no-shadow", o->p.shadow, "Diagonal cast shadow");
    sub.add_option("--seed", o->p.seed, "Random seed")->capture_default_str();
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"make-sample", "Write a procedural façade image with known ground truth", &setup};

}  // namespace
}  // namespace fenestra::cli
