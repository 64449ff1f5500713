// fenestra-cli enhance --scan S --mesh M [--building ID,…|all] --templates T1.offc,T2.offc [--walls K]
//                      [--h 2] [--w 0.3] [--alpha A] [--lambda L] [--no-regularise] [--exact]
//                      --out DETAILED.city.json|.gml|.glb|.obj|.ply|.off [--json REPORT]
// The whole LiDAR enhancement of Peethambaran & Wang 2017 (Sections 4.1–4.4): map the scan onto the
// coarse model (a box fitted to the scan without --mesh), split each wall into floors and tiles, fit
// the templates to the openings (Eq. 5–8) and sculpt them into the model (Algorithm 1). Prints each
// stage's time (a progress line per stage on stderr) and writes the detailed model, the writer chosen
// by extension, and with --json the report of lidar/enhance_pipeline.h (docs/enhance.md).
//
// --mesh may be a city model (CityGML, CityJSON, CityJSONSeq): each selected building (--building,
// default all) is enhanced on the points within 2 m of its footprint; a city model output keeps the
// input (ids, attributes, CRS, metadata, LoD2) and adds per enhanced building an LoD3 Solid with
// semantic surfaces (sculpt.h labels: Window/Door backs, reveals as WallSurface). With several
// buildings one that cannot be enhanced (no wall in the scan) is reported and keeps its LoD2; a mesh
// output then holds all enhanced buildings in one mesh. A plain mesh with a city model output becomes
// a model with one Building (id = the mesh file's stem) holding the coarse mesh as LoD2.
//
// This file also installs the template actions' file access (algo/template_actions.h) for every
// sub-command, so `fenestra-cli run` scripts can use template-load, sculpt and enhance.

#include "algo/lidar/enhance_pipeline.h"
#include "algo/template_actions.h"
#include "cli/cli_command.h"
#include "cli/coarse_input.h"
#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/scan_layer_io.h"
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
    installTemplateFileIo({[](const std::string& p) { return readCodedMesh(p); }, writeDetailedModel});
    return true;
}();

struct Options {
    std::string scan, mesh, building, templates, out, json;
    int walls = 1;
    double h = 2.0, w = 0.3, alpha = 0.0, lambda = -1.0;
    bool noRegularise = false, exact = false;
};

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
    const bool cityOut = isCityModelOutput(o.out);
    if (!cityOut && ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".OBJ" && ext != ".PLY" && ext != ".OFF")
        throw InvalidArgumentError(o.out + ": the detailed model is written as .city.json, .json, .jsonl, .gml, .xml, .glb, .obj, .ply or .off");
    if (!o.building.empty() && o.mesh.empty()) throw InvalidArgumentError("--building " + o.building + ": needs --mesh with a city model");
    const CoarseInput input = o.mesh.empty() ? CoarseInput{} : readCoarseInput(o.mesh, o.building);
    const PointCloud cloud = readPointCloud(o.scan);

    lidar::EnhanceParams p;
    p.split.mapping.walls = o.walls;
    p.split.split.h = o.h;
    p.split.split.w = o.w;
    p.split.split.alpha = o.alpha;
    if (o.lambda >= 0) p.fitting.lambda = o.lambda;
    p.regularise = !o.noRegularise;
    if (o.exact) p.sculpt.path = sculpt::SculptOptions::Path::Nef;
    std::cerr << o.scan << ": " << cloud.size() << " points, " << templates.size() << " template(s)\n";

    // One job per building: a city model's selection, or the one mesh (or none: the box from the scan).
    struct Job {
        std::string id;
        std::optional<Mesh> coarse;
        std::optional<lidar::EnhanceResult> result;
        std::string error;
    };
    std::vector<Job> jobs;
    if (input.model) {
        for (const std::string& id : input.buildings) jobs.push_back({id, buildingMesh(input, id), std::nullopt, {}});
    } else {
        Job j;
        j.id = o.mesh.empty() ? "building" : std::filesystem::path(o.mesh).stem().string();
        if (!o.mesh.empty()) j.coarse = mergeCoplanarFaces(readMesh(o.mesh));
        jobs.push_back(std::move(j));
    }
    constexpr double kFootprintMargin = 2.0;  // metres of scan kept around a city model building
    for (Job& job : jobs) {
        if (input.model) std::cerr << "enhance: building " << job.id << "\n";
        try {
            const PointCloud crop = input.model ? cropToFootprint(cloud, *job.coarse, kFootprintMargin) : PointCloud{};
            job.result = lidar::runEnhance(input.model ? crop : cloud, job.coarse, templates, p, [](const std::string& stage) {
                if (stage != "done") std::cerr << "enhance: " << stage << " …\n";
            });
        } catch (const InvalidArgumentError& e) {
            const std::string where = o.scan + (input.model ? " (building " + job.id + ")" : "") + ": " + e.what();
            if (jobs.size() == 1) throw InvalidArgumentError(where);
            job.error = where;
            std::cerr << "enhance: skipped: " << where << "\n";
        }
    }

    std::size_t enhanced = 0;
    bool allOk = true;
    for (const Job& j : jobs)
        if (j.result) {
            ++enhanced;
            allOk = allOk && j.result->check.ok();
        }
    if (enhanced == 0) throw InvalidArgumentError(o.scan + ": no building could be enhanced (" + jobs.front().error + ")");

    if (cityOut) {
        CityModel model = input.model ? *input.model : singleBuildingModel(jobs.front().id, jobs.front().coarse ? *jobs.front().coarse : Mesh{});
        for (const Job& j : jobs)
            if (j.result) setLod3Solid(model, j.id, j.result->sculpted.mesh);
        writeCityModel(model, o.out);
    } else if (enhanced == 1) {
        for (const Job& j : jobs)
            if (j.result) writeMesh(o.out, j.result->sculpted.mesh);
    } else {
        Mesh all;
        bool first = true;
        for (const Job& j : jobs) {
            if (!j.result) continue;
            const Mesh& m = j.result->sculpted.mesh;
            if (first) all.origin = m.origin;
            first = false;
            const auto base = static_cast<std::uint32_t>(all.vertices.size());
            for (const auto& v : m.vertices) all.vertices.push_back(m.origin + v - all.origin);
            for (auto f : m.faces) {
                for (auto& v : f) v += base;
                all.faces.push_back(std::move(f));
            }
            all.faceLabels.insert(all.faceLabels.end(), m.faceLabels.begin(), m.faceLabels.end());
        }
        writeMesh(o.out, all);
    }

    nlohmann::json j;
    if (input.model) {
        j["buildings"] = nlohmann::json::array();
        for (const Job& job : jobs) {
            nlohmann::json b = job.result ? lidar::enhanceToJson(*job.result, cloud, templates) : nlohmann::json::object();
            b["id"] = job.id;
            b["enhanced"] = job.result.has_value();
            if (!job.error.empty()) b["error"] = job.error;
            j["buildings"].push_back(std::move(b));
        }
    } else {
        j = lidar::enhanceToJson(*jobs.front().result, cloud, templates);
    }
    j["scan"] = o.scan;
    j["mesh_file"] = o.mesh;
    j["out"] = o.out;
    if (!o.json.empty()) writeFileAtomically(o.json, j.dump(1) + "\n");

    for (const Job& job : jobs) {
        if (!job.result) {
            std::printf("building %s: not enhanced (%s)\n", job.id.c_str(), job.error.c_str());
            continue;
        }
        const lidar::EnhanceResult& r = *job.result;
        std::size_t placed = 0;
        for (const auto& w : r.placements) placed += w.size();
        const sculpt::SemanticSummary sem = sculpt::summarizeSemantics(r.sculpted);
        if (input.model) std::printf("building %s:\n", job.id.c_str());
        std::printf("%s: %zu wall(s), %zu templates placed, %zu sculpting boxes (%s)\n", o.scan.c_str(), r.split.walls.size(), placed,
                    r.sculpted.stats.boxCount, r.sculpted.stats.path.c_str());
        for (const char* s : {"map", "split", "fit", "sculpt", "check", "total"}) std::printf("  %-7s %9.3f s\n", s, r.seconds.at(s));
        std::printf("  mesh: %s\n", r.check.summary().c_str());
        std::printf("  semantics: %zu windows, %zu doors\n", sem.windows, sem.doors);
    }
    std::printf("wrote %s%s%s\n", o.out.c_str(), o.json.empty() ? "" : " and ", o.json.c_str());
    // A result that fails the checks is still written (for inspection) but reported as a failure.
    return allOk ? 0 : 1;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<Options>();
    sub.add_option("--scan", o->scan, "Point cloud (PLY, XYZ/TXT, LAS, PCD)")->required();
    sub.add_option("--mesh", o->mesh, "Coarse model (OBJ, OFF, PLY) or city model (CityGML, CityJSON, CityJSONSeq); default: a box fitted to the scan");
    sub.add_option("--building", o->building, "City model buildings to enhance: comma-separated ids, or all (default)");
    sub.add_option("--templates", o->templates, "Comma-separated .offc templates (names = file stems)")->required();
    sub.add_option("--walls", o->walls, "Number of walls (largest vertical segments) to map")->check(CLI::Range(1, 16));
    sub.add_option("--h", o->h, "Horizontal splitting window h, metres (Eq. 1)")->check(CLI::PositiveNumber);
    sub.add_option("--w", o->w, "Vertical splitting window w, metres (Eq. 2)")->check(CLI::PositiveNumber);
    sub.add_option("--alpha", o->alpha, "Alpha-shape radius, metres (default: from the point spacing)")->check(CLI::NonNegativeNumber);
    sub.add_option("--lambda", o->lambda, "Fscore weight λ of Eq. 5 in [0, 1] (default 0.5)")->check(CLI::Range(0.0, 1.0));
    sub.add_flag("--no-regularise", o->noRegularise, "Skip the layout regularisation of Eq. 8");
    sub.add_flag("--exact", o->exact, "Sculpt with Nef polyhedra (the paper's exact path) instead of corefinement");
    sub.add_option("--out", o->out, "Detailed model: .city.json/.json/.jsonl (CityJSON 2.0), .gml/.xml (CityGML 2.0), .glb, or a mesh .obj/.ply/.off")->required();
    sub.add_option("--json", o->json, "Report: stage times, per wall the placed templates, mesh checks");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"enhance", "Map, split, fit templates and sculpt a detailed model from a scan (Peethambaran 2017)", &setup};

}  // namespace
}  // namespace fenestra::cli
