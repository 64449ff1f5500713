// fenestra-cli autosplit IMAGE --dir h|v [--k K] [--lambda L] [--mode grid|paper|improved] [--rect x,y,w,h]...
//                          [--features N] [--json]
// Automatic split of one region or of a meta-image made of several --rect regions: the façade-grid
// mode by default (k chosen automatically unless --k is given), or the paper's Sec. 4.1 pipeline
// (--mode paper) and its tuned variant (--mode improved, k = 2 by default). Prints a human-readable
// summary; with --json the LAST line is one JSON object: {"image","dir","k","lambda","mode","splits"
// (all regions, sorted),"labels" (segment labels per region),"regions":[{"rect","splits","labels"}],
// "alternatives":[{"k","score","description","splits"}] (ranked, best first; [0] is the result),
// "ms":{"lowpass","distances","clustering","dp","total"}}.

#include "algo/photo/auto_split.h"
#include "io/image_io.h"
#include "model/image.h"
#include "cli/cli_command.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace fenestra::cli {
namespace {

struct Options {
    std::string image;
    std::string dir = "h";
    int k = -1;            // < 0: the mode's default (grid: automatic)
    double lambda = -1.0;  // < 0: the mode's default
    std::string mode = "grid";
    std::vector<std::string> rects;
    int features = -1;  // < 0: the library default
    bool json = false;
};

PixelRect parseRect(const std::string& text) {
    PixelRect r;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r.x, &r.y, &r.w, &r.h, &extra) != 4)
        throw InvalidArgumentError("--rect " + text + ": expected x,y,w,h (integers)");
    return r;
}

int run(const Options& o) {
    if (o.k < -1) throw InvalidArgumentError("--k " + std::to_string(o.k) + ": k must be >= 1");
    const ImageRgb8 image = loadImage(o.image);  // throws IoError / ParseError naming the file
    std::vector<PixelRect> regions;
    for (const std::string& t : o.rects) regions.push_back(parseRect(t));
    if (regions.empty()) regions.push_back({0, 0, image.width, image.height});

    AutoSplitMode mode = AutoSplitMode::Grid;
    if (o.mode == "paper") mode = AutoSplitMode::Paper;
    else if (o.mode == "improved") mode = AutoSplitMode::Improved;
    else if (o.mode != "grid") throw InvalidArgumentError("--mode " + o.mode + ": expected grid, paper or improved");
    AutoSplitParams p = defaultAutoSplitParams(mode);
    if (o.k == 0) throw InvalidArgumentError("--k 0: k must be >= 1 (leave --k out to choose it automatically)");
    if (o.k > 0) p.k = o.k;
    if (o.lambda >= 0.0) {
        p.lambda = o.lambda;
        p.grid.lambda = o.lambda;
    }
    if (o.features >= 0) p.featureSamples = o.features;
    const SplitDirection dir = o.dir == "h" ? SplitDirection::Horizontal : SplitDirection::Vertical;

    SplitResult res;
    try {
        res = autoSplit(image, regions, dir, p);
    } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError(o.image + ": " + e.what());
    }

    nlohmann::json j;
    j["image"] = o.image;
    j["dir"] = o.dir;
    j["k"] = res.alternatives.front().k;
    j["lambda"] = mode == AutoSplitMode::Grid ? p.grid.lambda : p.lambda;
    j["mode"] = o.mode;
    std::vector<int> all;
    nlohmann::json labels = nlohmann::json::array(), regs = nlohmann::json::array();
    for (std::size_t i = 0; i < regions.size(); ++i) {
        const RegionSplit& rs = res.regions[i];
        all.insert(all.end(), rs.splits.begin(), rs.splits.end());
        labels.push_back(rs.segmentLabels);
        const PixelRect& r = regions[i];
        regs.push_back({{"rect", {r.x, r.y, r.w, r.h}}, {"splits", rs.splits}, {"labels", rs.segmentLabels}});
    }
    std::sort(all.begin(), all.end());
    j["splits"] = all;
    j["labels"] = labels;
    j["regions"] = regs;
    nlohmann::json alts = nlohmann::json::array();
    for (const SplitAlternative& a : res.alternatives) {
        std::vector<int> s;
        for (const RegionSplit& rs : a.regions) s.insert(s.end(), rs.splits.begin(), rs.splits.end());
        std::sort(s.begin(), s.end());
        alts.push_back({{"k", a.k}, {"score", a.score}, {"description", a.description}, {"splits", s}});
    }
    j["alternatives"] = alts;
    j["ms"] = {{"lowpass", res.ms.lowpassMs},
               {"distances", res.ms.distancesMs},
               {"clustering", res.ms.clusteringMs},
               {"dp", res.ms.dpMs},
               {"total", res.ms.totalMs}};

    std::ostringstream out;
    out << o.image << ": " << image.width << "x" << image.height << ", " << regions.size() << " region(s), "
        << (dir == SplitDirection::Horizontal ? "horizontal lines (rows)" : "vertical lines (columns)") << ", k=" << res.alternatives.front().k
        << ", lambda=" << (mode == AutoSplitMode::Grid ? p.grid.lambda : p.lambda) << ", mode " << o.mode << "\n";
    for (std::size_t i = 0; i < regions.size(); ++i) {
        const PixelRect& r = regions[i];
        const RegionSplit& rs = res.regions[i];
        out << "  region " << r.x << "," << r.y << "," << r.w << "," << r.h << ": " << rs.splits.size() << " split(s)";
        for (int s : rs.splits) out << " " << s;
        out << "; segment labels";
        for (int l : rs.segmentLabels) out << " " << l;
        out << "\n";
    }
    char timing[200];
    std::snprintf(timing, sizeof timing, "  ms: lowpass %.2f, distances %.2f, clustering %.2f, dp %.2f, total %.2f\n",
                  res.ms.lowpassMs, res.ms.distancesMs, res.ms.clusteringMs, res.ms.dpMs, res.ms.totalMs);
    out << timing;
    std::cout << out.str();
    if (o.json) std::cout << j.dump() << "\n";
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<Options>();
    sub.add_option("image", o->image, "Input image (PNG, JPEG, ...)")->required();
    sub.add_option("--dir", o->dir, "h = horizontal split lines (cluster rows), v = vertical (columns)")
        ->check(CLI::IsMember({"h", "v"}));
    sub.add_option("--k", o->k, "Number of row kinds (clusters); default: automatic (grid), 2 (paper, improved)");
    sub.add_option("--lambda", o->lambda, "Potts smoothness weight (default: the mode's default)")
        ->check(CLI::NonNegativeNumber);
    sub.add_option("--mode", o->mode,
                   "grid = window rows/columns from edge profiles (default); paper = the paper's Sec. 4.1 verbatim; "
                   "improved = the paper's pipeline tuned on CMP (the previous default)");
    sub.add_option("--rect", o->rects, "Region x,y,w,h in pixels; repeat to form a meta-image (default: whole image)");
    sub.add_option("--features", o->features, "Samples per channel and row for the NCC (0 = full resolution)")
        ->check(CLI::NonNegativeNumber);
    sub.add_flag("--json", o->json, "Print a JSON object as the last line");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"autosplit", "Automatic split of an image region or meta-image (façade grid; Musialski 2012 with --mode paper)",
                              &setup};

}  // namespace
}  // namespace fenestra::cli
