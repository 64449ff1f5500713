// The city-scale runner end to end as a user runs it (processes, not functions): a synthetic street
// of N buildings (default 20 × 1 M points ≈ 20 M points, `synth --street`), then `city plan`,
// `city run -j 2` and — when Slurm is installed and we are root — the same street submitted to a
// one-node Slurm cluster (scripts/slurm-cluster.sh). Prints wall times, per-job overhead (process
// wall time minus the enhance stages the job reports), peak memory per job, and beside them the
// baselines of the same run: the enhance work itself summed over the buildings (what one core
// needs without any job machinery) and the start-up of an empty `fenestra-cli --version`. Then the
// tiles converted to COPC and planned from box queries (all buildings, and the middle one alone),
// beside the LAZ plan of the same run, with the bytes the COPC plan read.
//
//   bench_city [--buildings N] [--points P] [--jobs J] [--no-slurm] [--keep DIR]
// Issue 14's targets: 20 buildings ≈ 20 M points through `city run -j 2` in ≤ 60 s planning
// included; per-job overhead ≤ 0.2 s; peak memory per job ≤ 1 GB; Slurm within 1.5× of local.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// The build tree's fenestra-cli beside this benchmark (build/bench/ → build/src/cli/), or $FENESTRA_CLI.
const std::string kCli = [] {
    if (const char* env = std::getenv("FENESTRA_CLI")) return std::string(env);
    return (fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "src" / "cli" / "fenestra-cli").string();
}();
const std::string kSource = FENESTRA_SOURCE_DIR;

double timed(const std::string& cmd) {
    const auto t = Clock::now();
    const int rc = std::system(cmd.c_str());
    const double s = std::chrono::duration<double>(Clock::now() - t).count();
    if (rc != 0) {
        std::cerr << "bench_city: failed (" << rc << "): " << cmd << "\n";
        std::exit(1);
    }
    return s;
}

nlohmann::json readJson(const std::string& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

struct JobCosts {
    double enhance = 0.0, overheadMax = 0.0, overheadMean = 0.0, rssMax = 0.0;
    int enhanced = 0, passed = 0;
};

// Per job: process wall time (from the local runner's run-report) minus the enhance stages.
JobCosts jobCosts(const std::string& jobs, bool haveRunReport) {
    JobCosts c;
    const nlohmann::json m = readJson(jobs + "/manifest.json");
    std::vector<double> enhancePerJob;
    for (const auto& j : m.at("jobs")) {
        const nlohmann::json r = readJson(jobs + "/" + j.at("folder").get<std::string>() + "/result.json");
        double e = 0.0;
        for (const auto& b : r.at("buildings")) {
            e += b.value("enhance_seconds", 0.0);
            (b.at("state") == "enhanced" ? c.enhanced : c.passed)++;
        }
        enhancePerJob.push_back(e);
        c.enhance += e;
    }
    if (!haveRunReport) return c;
    const nlohmann::json rr = readJson(jobs + "/run-report.json");
    double sum = 0.0;
    for (const auto& p : rr.at("processes")) {
        const double over = p.at("wall_seconds").get<double>() - enhancePerJob.at(p.at("index").get<std::size_t>());
        c.overheadMax = std::max(c.overheadMax, over);
        sum += over;
        c.rssMax = std::max(c.rssMax, p.at("max_rss_mb").get<double>());
    }
    c.overheadMean = rr.at("processes").empty() ? 0.0 : sum / rr.at("processes").size();
    return c;
}

}  // namespace

int main(int argc, char** argv) {
    int buildings = 20, jobs = 2;
    long points = 1000000;
    bool slurm = true;
    std::string keep;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--buildings" && i + 1 < argc) buildings = std::atoi(argv[++i]);
        else if (a == "--points" && i + 1 < argc) points = std::atol(argv[++i]);
        else if (a == "--jobs" && i + 1 < argc) jobs = std::atoi(argv[++i]);
        else if (a == "--no-slurm") slurm = false;
        else if (a == "--keep" && i + 1 < argc) keep = argv[++i];
        else {
            std::cerr << "usage: bench_city [--buildings N] [--points P] [--jobs J] [--no-slurm] [--keep DIR]\n";
            return 2;
        }
    }
    const fs::path dir = keep.empty() ? fs::temp_directory_path() / ("bench_city_" + std::to_string(::getpid())) : fs::path(keep);
    fs::create_directories(dir);
    const std::string street = (dir / "street").string();
    std::cout << "synthetic street: " << buildings << " buildings x " << points << " points\n";
    const double synth = timed(kCli + " synth --street " + std::to_string(buildings) + " --points " + std::to_string(points) + " --out-dir " + street + " > " +
                               (dir / "synth.log").string());
    const nlohmann::json summary = readJson(street + "/street.json");
    std::string templates;
    for (const auto& e : fs::directory_iterator(street + "/templates")) templates += (templates.empty() ? "" : ",") + e.path().string();
    const std::string planArgs = " city plan " + street + "/street.city.json --scans " + street + "/scans --templates " + templates + " --out ";

    const double empty = [&] {
        double best = 1e9;
        for (int k = 0; k < 5; ++k) best = std::min(best, timed(kCli + " --version > /dev/null"));
        return best;
    }();
    const std::string local = (dir / "local").string();
    fs::remove_all(local);
    const double plan = timed(kCli + planArgs + local + " > " + (dir / "plan.log").string());
    const double run = timed(kCli + " city run " + local + " -j " + std::to_string(jobs) + " --no-progress > " + (dir / "run.log").string() + " 2>&1");
    const JobCosts lc = jobCosts(local, true);

    std::printf("\n%-44s %10s\n", "", "seconds");
    std::printf("%-44s %10.2f   (not counted)\n", "synth --street", synth);
    std::printf("%-44s %10.2f   (%s points in %zu tiles)\n", "city plan", plan, summary.at("points").dump().c_str(), summary.at("tiles").size());
    std::printf("%-44s %10.2f   (%d enhanced, %d passed through)\n", ("city run -j " + std::to_string(jobs)).c_str(), run, lc.enhanced, lc.passed);
    std::printf("%-44s %10.2f   target <= 60 s\n", "plan + run", plan + run);
    std::printf("%-44s %10.2f   baseline: the enhance work alone, summed\n", "sum of in-process enhance stages", lc.enhance);
    std::printf("%-44s %10.3f   baseline: empty process start\n", "fenestra-cli --version", empty);
    std::printf("%-44s %10.3f   mean %.3f; target <= 0.2 s\n", "per-job overhead (wall - enhance), max", lc.overheadMax, lc.overheadMean);
    std::printf("%-44s %10.0f MB target <= 1024 MB\n", "peak memory of a job", lc.rssMax);

    // COPC: the same tiles converted (`convert x.laz x.copc.laz`, not counted), planned from box
    // queries; all buildings and the middle one alone, each beside the LAZ plan of the same run.
    const std::string copcDir = (dir / "copc").string();
    fs::create_directories(copcDir);
    double convert = 0.0;
    for (const auto& t : summary.at("tiles")) {
        const fs::path f = t.at("file").get<std::string>();
        convert += timed(kCli + " convert " + f.string() + " " + copcDir + "/" + f.stem().string() + ".copc.laz > /dev/null");
    }
    const std::string copcPlanArgs = " city plan " + street + "/street.city.json --scans " + copcDir + " --templates " + templates + " --out ";
    const std::string middle = " --buildings " + summary.at("buildings").at(summary.at("buildings").size() / 2).at("id").get<std::string>();
    std::uint64_t size = 0;  // every COPC tile, also those whose header bounds meet no selected building
    for (const auto& e : fs::directory_iterator(copcDir)) size += fs::file_size(e.path());
    const auto copcRead = [](const std::string& jobDir) {
        std::uint64_t read = 0;
        const nlohmann::json manifest = readJson(jobDir + "/manifest.json");
        for (const auto& t : manifest.at("plan").at("tiles"))
            if (t.contains("copc")) read += t.at("copc").at("bytes_read").get<std::uint64_t>();
        return read;
    };
    std::printf("%-44s %10.2f   (not counted)\n", "convert the tiles to COPC", convert);
    for (const std::string& sel : {std::string(), middle}) {
        const std::string lj = (dir / "plan-laz").string(), cj = (dir / "plan-copc").string();
        fs::remove_all(lj);
        fs::remove_all(cj);
        const double tl = timed(kCli + planArgs + lj + sel + " > /dev/null");
        const double tc = timed(kCli + copcPlanArgs + cj + sel + " > /dev/null");
        const std::uint64_t read = copcRead(cj);
        const std::string what = sel.empty() ? "all buildings" : "one building";
        std::printf("%-44s %10.2f   COPC read %.1f of %.1f MB (%.0f %%); baseline: LAZ plan %.2f s\n", ("city plan from COPC, " + what).c_str(), tc,
                    read / 1e6, size / 1e6, 100.0 * read / std::max<std::uint64_t>(size, 1), tl);
    }

    const bool haveSlurm = slurm && std::system("command -v sbatch >/dev/null 2>&1 && [ \"$(id -u)\" = 0 ]") == 0;
    if (haveSlurm) {
        const std::string cluster = (dir / "slurm").string();
        const std::string script = kSource + "/scripts/slurm-cluster.sh";
        timed(script + " start " + cluster + " > /dev/null");
        ::setenv("SLURM_CONF", (cluster + "/slurm.conf").c_str(), 1);
        const std::string sj = (dir / "slurmjobs").string();
        fs::remove_all(sj);
        const double splan = timed(kCli + planArgs + sj + " > /dev/null");
        const double srun = timed(kCli + " city submit " + sj + " --slurm --wait > " + (dir / "submit.log").string() + " 2>&1");
        std::system((script + " stop " + cluster + " > /dev/null").c_str());
        std::printf("%-44s %10.2f   %.2fx the local runner (target <= 1.5x)\n", "Slurm: plan + submit --wait (one node)", splan + srun,
                    (splan + srun) / (plan + run));
    } else {
        std::printf("%-44s %10s\n", "Slurm", "skipped (no sbatch, or not root)");
    }
    if (keep.empty()) fs::remove_all(dir);
    return 0;
}
