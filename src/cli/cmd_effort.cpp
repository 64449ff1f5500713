// fenestra-cli effort IMAGE --truth LABELS.png --mode manual|cb-manual|cb-interactive [--json]:
// the modeling-effort benchmark of Musialski et al. 2012, Section 5.1 (algo/photo/modeling_effort.h).

#include "algo/photo/modeling_effort.h"
#include "cli/cli_command.h"
#include "io/image_io.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace fenestra::cli {
namespace {

struct Options {
    std::string image;
    std::string truth;
    std::string mode;
    int budget = 0;
    std::string script;
    bool json = false;
};

int run(const Options& o) {
    const EffortMode mode = effortModeFromString(o.mode);
    const ImageGray8 labels = loadLabelMap(o.truth);  // IoError / ParseError naming the file
    const EffortTruth truth = effortTruthFromLabels(labels);
    const PixelRect size = imageBounds(o.image);
    if (size.w != truth.width || size.h != truth.height)
        throw InvalidArgumentError(o.truth + ": label map is " + std::to_string(truth.width) + "x" + std::to_string(truth.height) +
                                   " but the image " + o.image + " is " + std::to_string(size.w) + "x" + std::to_string(size.h));
    if (truth.windows.empty()) throw InvalidArgumentError(o.truth + ": no windows (class 3) above the ground floor");
    const EffortResult r = runModelingEffort(o.image, truth, mode, o.budget);
    std::cout << toString(r.mode) << ": " << r.windowsMatched << " of " << r.windows << " windows matched (mean IoU " << r.windowIou
              << "), split-ops " << r.splitOps << ", selection-ops " << r.selectionOps << ", attribute-ops " << r.attributeOps << ", undo " << r.undoOps << ", "
              << r.shapes << " shapes" << (r.done ? "" : " — gave up (budget or no fix left)") << "\n";
    if (!o.script.empty()) {
        std::string text = "# fenestra-cli effort --mode " + std::string(toString(r.mode)) + " (" + std::to_string(r.windowsMatched) + " of " +
                           std::to_string(r.windows) + " windows matched)\n";
        for (const std::string& line : r.script) text += line + "\n";
        writeFileAtomically(o.script, text);
    }
    if (o.json) {
        const nlohmann::json j{{"mode", toString(r.mode)},       {"split_ops", r.splitOps},      {"selection_ops", r.selectionOps},
                               {"attribute_ops", r.attributeOps}, {"undo_ops", r.undoOps}, {"shapes", r.shapes},           {"windows", r.windows},
                               {"windows_matched", r.windowsMatched}, {"window_iou", r.windowIou}, {"done", r.done},
                               {"ms", r.ms}};
        std::cout << j.dump() << "\n";
    }
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<Options>();
    sub.add_option("image", o->image, "Rectified façade photo")->required();
    sub.add_option("--truth", o->truth, "Label map PNG of CMP class ids (palette or 8-bit grey; 3 = window, 4 = door, 12 = shop)")->required();
    sub.add_option("--mode", o->mode, "manual | cb-manual | cb-interactive")->required();
    sub.add_option("--budget", o->budget, "Give up after this many split + selection ops (default 6 per window + 40)");
    sub.add_option("--script", o->script, "Write the expert's session as an action script (replay with fenestra-cli run)");
    sub.add_flag("--json", o->json, "Print a JSON object as the last line");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"effort", "Modeling-effort benchmark: a scripted expert models a façade against a label map (Musialski 2012, 5.1)",
                              &setup};

}  // namespace
}  // namespace fenestra::cli
