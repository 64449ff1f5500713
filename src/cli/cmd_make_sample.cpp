// fenestra-cli make-sample OUT.png [--width W --height H --floors F --columns C --window-width
//   --window-height --noise S --illumination G --shadow --seed N] [--truth OUT.json]
//   [--noise-grain G]
// Writes a procedural façade (algo/photo/facade_generator.h) and, with --truth, its ground truth and the
// parameters that reproduce it. The bundled assets/facade_sample.png was made with
//   fenestra-cli make-sample assets/facade_sample.png --truth assets/facade_sample_truth.json
// (the defaults below).

#include "algo/photo/facade_generator.h"
#include "algo/image.h"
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
    std::cout << o.out << ": " << o.p.width << "x" << o.p.height << ", " << f.windows.size() << " windows ("
              << o.p.floors << " floors x " << o.p.columns << " columns), seed " << o.p.seed << "\n";
    if (!o.truth.empty()) std::cout << o.truth << ": ground truth written\n";
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<Options>();
    o->p = sampleDefaults();
    sub.add_option("out", o->out, "Output PNG (written at maximum compression)")->required();
    sub.add_option("--truth", o->truth, "Write the ground truth (windows, row/column edges, parameters) as JSON");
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
