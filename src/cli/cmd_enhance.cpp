// fenestra-cli enhance --scan S --mesh M --templates T1.offc,T2.offc [--walls K] [--h 2] [--w 0.3]
//                      [--alpha A] [--lambda L] [--no-regularise] [--exact] --out DETAILED.obj [--json REPORT]
// The whole LiDAR enhancement of Peethambaran & Wang 2017 (Sections 4.1–4.4): map the scan onto the
// coarse model (a box fitted to the scan without --mesh), split each wall into floors and tiles, fit
// the templates to the openings (Eq. 5–8) and sculpt them into the model (Algorithm 1). Prints each
// stage's time (a progress line per stage on stderr) and writes the detailed mesh (OBJ, PLY or OFF by
// extension) and, with --json, the report of lidar/enhance_pipeline.h (docs/enhance.md).
//
// This file also installs the template actions' file access (algo/template_actions.h) for every
// sub-command, so `fenestra-cli run` scripts can use template-load, sculpt and enhance.

#include "algo/lidar/enhance_pipeline.h"
#include "algo/template_actions.h"
#include "cli/cli_command.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace fenestra::cli {
namespace {

const bool kFileIoInstalled = [] {
    installTemplateFileIo({[](const std::string& p) { return readCodedMesh(p); }, [](const std::string& p, const Mesh& m) { writeMesh(p, m); }});
    return true;
}();

struct Options {
    std::string scan, mesh, templates, out, json;
    int walls = 1;
    double h = 2.0, w = 0.3, alpha = 0.0, lambda = -1.0;
    bool noRegularise = false, exact = false;
};

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos <= s.size()) {
        const std::size_t c = s.find(',', pos);
        std::string item = s.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
        if (!item.empty()) out.push_back(std::move(item));
        if (c == std::string::npos) break;
        pos = c + 1;
    }
    return out;
}

int run(const Options& o) {
    (void)kFileIoInstalled;
    // Templates first: a missing or malformed one fails before minutes of splitting.
    std::vector<CodedPlanarMesh> templates;
    for (const std::string& p : splitList(o.templates)) templates.push_back(readCodedMesh(p));
    if (templates.empty()) throw InvalidArgumentError("--templates: give at least one .offc file");
    for (std::size_t i = 0; i < templates.size(); ++i)
        for (std::size_t k = 0; k < i; ++k)
            if (templates[i].name == templates[k].name)
                throw InvalidArgumentError("--templates: two templates are named '" + templates[i].name + "' (names are the file stems)");
    const std::string ext = std::filesystem::path(o.out).extension().string();
    if (ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".OBJ" && ext != ".PLY" && ext != ".OFF")
        throw InvalidArgumentError(o.out + ": the detailed mesh is written as .obj, .ply or .off");
    const PointCloud cloud = readPointCloud(o.scan);
    std::optional<Mesh> mesh;
    if (!o.mesh.empty()) mesh = mergeCoplanarFaces(readMesh(o.mesh));

    lidar::EnhanceParams p;
    p.split.mapping.walls = o.walls;
    p.split.split.h = o.h;
    p.split.split.w = o.w;
    p.split.split.alpha = o.alpha;
    if (o.lambda >= 0) p.fitting.lambda = o.lambda;
    p.regularise = !o.noRegularise;
    if (o.exact) p.sculpt.path = sculpt::SculptOptions::Path::Nef;
    std::cerr << o.scan << ": " << cloud.size() << " points, " << templates.size() << " template(s)\n";
    lidar::EnhanceResult r;
    try {
        r = lidar::runEnhance(cloud, mesh, templates, p, [](const std::string& stage) {
            if (stage != "done") std::cerr << "enhance: " << stage << " …\n";
        });
    } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError(o.scan + ": " + e.what());
    }
    writeMesh(o.out, r.sculpted.mesh);
    nlohmann::json j = lidar::enhanceToJson(r, cloud, templates);
    j["scan"] = o.scan;
    j["mesh_file"] = o.mesh;
    j["out"] = o.out;
    if (!o.json.empty()) writeFileAtomically(o.json, j.dump(1) + "\n");

    std::size_t placed = 0;
    for (const auto& w : r.placements) placed += w.size();
    std::printf("%s: %zu wall(s), %zu templates placed, %zu sculpting boxes (%s)\n", o.scan.c_str(), r.split.walls.size(), placed,
                r.sculpted.stats.boxCount, r.sculpted.stats.path.c_str());
    for (const char* s : {"map", "split", "fit", "sculpt", "check", "total"}) std::printf("  %-7s %9.3f s\n", s, r.seconds.at(s));
    std::printf("  mesh: %s\n", r.check.summary().c_str());
    std::printf("wrote %s%s%s\n", o.out.c_str(), o.json.empty() ? "" : " and ", o.json.c_str());
    // A result that fails the checks is still written (for inspection) but reported as a failure.
    return r.check.ok() ? 0 : 1;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<Options>();
    sub.add_option("--scan", o->scan, "Point cloud (PLY, XYZ/TXT, LAS, PCD)")->required();
    sub.add_option("--mesh", o->mesh, "Coarse model (OBJ, OFF, PLY, CityGML, CityJSON); default: a box fitted to the scan");
    sub.add_option("--templates", o->templates, "Comma-separated .offc templates (names = file stems)")->required();
    sub.add_option("--walls", o->walls, "Number of walls (largest vertical segments) to map")->check(CLI::Range(1, 16));
    sub.add_option("--h", o->h, "Horizontal splitting window h, metres (Eq. 1)")->check(CLI::PositiveNumber);
    sub.add_option("--w", o->w, "Vertical splitting window w, metres (Eq. 2)")->check(CLI::PositiveNumber);
    sub.add_option("--alpha", o->alpha, "Alpha-shape radius, metres (default: from the point spacing)")->check(CLI::NonNegativeNumber);
    sub.add_option("--lambda", o->lambda, "Fscore weight λ of Eq. 5 in [0, 1] (default 0.5)")->check(CLI::Range(0.0, 1.0));
    sub.add_flag("--no-regularise", o->noRegularise, "Skip the layout regularisation of Eq. 8");
    sub.add_flag("--exact", o->exact, "Sculpt with Nef polyhedra (the paper's exact path) instead of corefinement");
    sub.add_option("--out", o->out, "Detailed mesh (.obj, .ply or .off)")->required();
    sub.add_option("--json", o->json, "Report: stage times, per wall the placed templates, mesh checks");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"enhance", "Map, split, fit templates and sculpt a detailed model from a scan (Peethambaran 2017)", &setup};

}  // namespace
}  // namespace fenestra::cli
