// fenestra-cli synth: scan a known building with the synthetic street-level scanner and write the
// cloud (scan.ply), the coarse model (coarse.obj) and the ground truth (truth.json) to --out-dir.
// See docs/synthetic_scanner.md.

#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "algo/synth/occlusion.h"
#include "algo/synth/synthetic_scanner.h"
#include "cli/city/synth_street.h"
#include "cli/cli_command.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace fenestra::cli {

namespace {

struct SynthArgs {
    std::string outDir;
    std::string spec;
    std::string building;
    std::size_t points = 200000;
    double angularStep = 0.0;
    double sigma = 0.0;
    std::uint64_t seed = 1;
    std::string occluders = "spec";
    double occlusion = -1.0;
    std::string glass;
    std::string scanner;
    double profileYaw = 0.0;
    bool crossed = false;
    bool json = false;
    int street = 0;  // > 0: a street of this many buildings (cli/city/synth_street.h)
    double tileSize = 50.0;
    std::string tileFormat = "laz";
};

int runSynth(const SynthArgs& a) {
    using namespace fenestra::synth;
    if (a.street > 0) {
        if (!a.spec.empty()) throw InvalidArgumentError("synth: --street makes its own buildings; give it without --spec");
        return runSynthStreet({a.outDir, a.street, a.points, a.sigma, a.seed, a.tileSize, a.tileFormat});
    }
    const auto start = std::chrono::steady_clock::now();
    if (!a.spec.empty() && !a.building.empty()) throw InvalidArgumentError("synth: give --spec or --building, not both");
    BuildingSpec spec = !a.spec.empty() ? loadBuildingSpec(a.spec) : namedBuilding(a.building.empty() ? "default" : a.building);
    if (a.profileYaw != 0.0) spec.scanner.profileYawDeg = a.profileYaw;
    if (a.crossed) spec.scanner.crossedProfiles = true;

    SynthSettings st;
    st.scan.targetPoints = a.angularStep > 0.0 ? 0 : a.points;
    st.scan.angularStepDeg = a.angularStep > 0.0 ? a.angularStep : 0.5;
    st.scan.sigma = a.sigma;
    st.scan.seed = a.seed;
    if (a.glass == "open") st.scan.glass = GlassMode::Open;
    else if (a.glass == "pane") st.scan.glass = GlassMode::Pane;
    if (a.scanner == "mobile") st.scan.mode = ScannerMode::Mobile;
    else if (a.scanner == "stations") st.scan.mode = ScannerMode::Stations;
    st.occluders = parseOccluderPreset(a.occluders);
    if (a.occlusion >= 0.0) {
        if (st.occluders != OccluderPreset::Paper && st.occluders != OccluderPreset::Heavy)
            throw InvalidArgumentError("--occlusion: only applies to --occluders paper or heavy");
        st.occlusionTarget = a.occlusion;
    }
    const SynthOutput out = synthesize(spec, st);

    std::error_code ec;
    std::filesystem::create_directories(a.outDir, ec);
    if (ec) throw IoError(a.outDir, "cannot create the output folder: " + ec.message());
    const std::string scanPath = (std::filesystem::path(a.outDir) / "scan.ply").string();
    const std::string meshPath = (std::filesystem::path(a.outDir) / "coarse.obj").string();
    const std::string truthPath = (std::filesystem::path(a.outDir) / "truth.json").string();
    writePointCloud(scanPath, out.scan.cloud);
    writeMesh(meshPath, out.coarse);
    writeFileAtomically(truthPath, out.truthJson);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    nlohmann::json counts = nlohmann::json::object();
    for (int c = 0; c < 7; ++c)
        counts[toString(static_cast<SurfaceClass>(c))] = out.scan.countPerClass[static_cast<std::size_t>(c)];
    const double occluded = out.occlusion[0].occludedFraction();
    std::cout << "wrote " << scanPath << " (" << out.scan.cloud.size() << " points, " << toString(out.scan.mode)
              << " scan, angular step " << out.scan.angularStepDeg << " deg, sigma " << a.sigma << " m, seed "
              << a.seed << ")\n";
    std::cout << "  per class: " << counts.dump() << "\n";
    std::cout << "wrote " << meshPath << " (coarse box " << out.spec.width << " x " << out.spec.depth << " x "
              << out.spec.height() << " m, " << out.coarse.faces.size() << " faces)\n";
    std::cout << "wrote " << truthPath << " (4 walls; wall 0 occluded fraction " << occluded << ", occluders "
              << toString(st.occluders) << ")\n";
    if (a.json) {
        const nlohmann::json j = {{"scan", scanPath},
                                  {"coarse", meshPath},
                                  {"truth", truthPath},
                                  {"points", out.scan.cloud.size()},
                                  {"pointsRequested", st.scan.targetPoints},
                                  {"raysCast", out.scan.raysCast},
                                  {"angularStepDeg", out.scan.angularStepDeg},
                                  {"countPerClass", counts},
                                  {"occludedFraction", occluded},
                                  {"seconds", seconds}};
        std::cout << j.dump() << "\n";
    }
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto a = std::make_shared<SynthArgs>();
    sub.add_option("--out-dir", a->outDir, "Folder for scan.ply, coarse.obj and truth.json")->required();
    sub.add_option("--spec", a->spec, "Building spec JSON (default: the built-in building)");
    sub.add_option("--building", a->building, "A built-in building: default | tall-ground | gabled-shops (docs/synthetic_scanner.md)");
    sub.add_option("--points", a->points, "About this many points (default 200000)")->check(CLI::Range(1, 50000000));
    sub.add_option("--angular-step", a->angularStep, "Fixed angular step in degrees instead of --points")
        ->check(CLI::PositiveNumber);
    sub.add_option("--sigma", a->sigma, "Gaussian range noise, metres (default 0)")->check(CLI::NonNegativeNumber);
    sub.add_option("--seed", a->seed, "Random seed (default 1)");
    sub.add_option("--occluders", a->occluders, "none | spec (the spec's own, default) | paper | heavy")
        ->check(CLI::IsMember({"none", "spec", "paper", "heavy"}));
    sub.add_option("--occlusion", a->occlusion,
                   "Fraction of wall 0 the paper/heavy occluders hide (default 0.25 paper, 0.45 heavy)")
        ->check(CLI::Range(0.0, 1.0));
    sub.add_option("--glass", a->glass, "open (windows are holes) | pane (rays hit the recessed pane)")
        ->check(CLI::IsMember({"open", "pane"}));
    sub.add_option("--scanner", a->scanner, "mobile | stations (default: the spec's)")
        ->check(CLI::IsMember({"mobile", "stations"}));
    sub.add_option("--profile-yaw", a->profileYaw, "Mobile: turn the profile plane by DEG about the vertical")
        ->check(CLI::Range(-75.0, 75.0));
    sub.add_flag("--crossed-profiles", a->crossed,
                 "Mobile: a second profiler at -profile-yaw, so both side walls are scanned");
    sub.add_flag("--json", a->json, "Print a JSON summary as the last line");
    sub.add_option("--street", a->street,
                   "A street of N buildings instead of one: CityJSON + CityGML LoD2 model, scan tiles, truth and templates "
                   "(--points per building)")
        ->check(CLI::Range(1, 500));
    sub.add_option("--tile-size", a->tileSize, "--street: scan tiles of this many metres along the street (default 50)")
        ->check(CLI::PositiveNumber);
    sub.add_option("--tile-format", a->tileFormat, "--street: laz (default) | las | ply")->check(CLI::IsMember({"laz", "las", "ply"}));
    return [a] { return runSynth(*a); };
}

const CliCommandRegistrar reg{"synth", "Synthetic street-level LiDAR scan of a known building, with ground truth",
                              &setup};

}  // namespace

}  // namespace fenestra::cli
