// fenestra-cli city plan|run|job|submit|status|merge: a street or a city of buildings enhanced as
// independent jobs, in a local process pool or as a Slurm job array (docs/city.md). The job
// directory (cli/city/job_dir.h) is the only state, so every runner and `status` agree.

#include "cli/city/city_jobs.h"
#include "cli/cli_command.h"
#include "cli/coarse_input.h"
#include "model/error.h"

#include <iostream>
#include <memory>

namespace fenestra::cli {
namespace {

struct CityArgs {
    city::PlanOptions plan;
    std::string buildings, templates;
    std::string jobDir, out;
    int parallel = 1, index = -1;
    bool json = false, noProgress = false, slurm = false, wait = false;
    double jobTimeout = 0.0;
    std::string partition, time;
};

void printStatus(const std::string& jobDir, bool json) {
    const city::Manifest m = city::readManifest(jobDir);
    const city::StatusCounts c = city::countStatus(jobDir, m);
    for (const auto& job : m.jobs) {
        const city::JobStatus s = city::jobStatus(jobDir, job);
        if (s.state == city::JobState::Failed || !s.message.empty())
            std::cout << "job " << job.index << " (" << job.buildings.front().id << (job.buildings.size() > 1 ? ", …" : "") << "): "
                      << city::toString(s.state) << (s.message.empty() ? "" : ": " + s.message) << "\n";
    }
    std::cout << c.done << " done, " << c.failed << " failed, " << c.pending << " pending, " << c.running << " running (" << m.jobs.size()
              << " jobs, " << m.skipped.size() << " buildings without a job)\n";
    if (json) std::cout << c.toJson().dump() << "\n";
}

RunFunction setup(CLI::App& sub) {
    auto a = std::make_shared<CityArgs>();
    sub.require_subcommand(1);
    CLI::App* plan = sub.add_subcommand("plan", "Assign each building its scan points and write one job per building");
    plan->add_option("model", a->plan.model, "City model (CityJSON, CityJSONSeq, CityGML)")->required();
    plan->add_option("--scans", a->plan.scans, "Scan tiles: files or folders (LAS, LAZ, PLY, XYZ, PCD), comma-separated or repeated; none: every building passes through")->delimiter(',');
    plan->add_option("--out", a->jobDir, "Job directory to write")->required();
    plan->add_option("--buffer", a->plan.buffer, "Metres around each footprint and height range (default 3)")->check(CLI::NonNegativeNumber);
    plan->add_option("--buildings", a->buildings, "Comma-separated building ids (default: all)");
    plan->add_option("--templates", a->templates, "Comma-separated .offc templates for enhance")->required();
    plan->add_option("--walls", a->plan.walls, "Walls mapped per building (default 1)")->check(CLI::Range(1, 16));
    plan->add_option("--h", a->plan.h, "Horizontal splitting window h, metres")->check(CLI::PositiveNumber);
    plan->add_option("--w", a->plan.w, "Vertical splitting window w, metres")->check(CLI::PositiveNumber);
    plan->add_option("--min-points", a->plan.minPoints, "Buildings with fewer points pass through unchanged (default 2000)");
    plan->add_option("--group-points", a->plan.groupPoints, "Pack consecutive buildings into one job up to this many points (default: one job each)");
    plan->add_option("--assume-crs", a->plan.assumeCrs, "Treat the scans as being in this CRS (e.g. EPSG:28992) instead of refusing a mismatch");
    CLI::App* run = sub.add_subcommand("run", "Run every job that is not done in a local process pool");
    run->add_option("jobdir", a->jobDir)->required();
    run->add_option("-j,--jobs", a->parallel, "Jobs at once (default 1)")->check(CLI::Range(1, 256));
    run->add_flag("--no-progress", a->noProgress, "No progress bar");
    run->add_option("--job-timeout", a->jobTimeout, "Kill a job that runs longer than this many seconds and record it failed")->check(CLI::NonNegativeNumber);
    run->add_flag("--json", a->json, "Print the final counts as JSON on the last line");
    CLI::App* job = sub.add_subcommand("job", "Run one job (what every runner calls)");
    job->add_option("jobdir", a->jobDir)->required();
    job->add_option("--index", a->index, "Job index")->required();
    CLI::App* submit = sub.add_subcommand("submit", "Submit the jobs that are not done as a Slurm job array");
    submit->add_option("jobdir", a->jobDir)->required();
    submit->add_flag("--slurm", a->slurm, "Submit to Slurm (sbatch --array)")->required();
    submit->add_option("--partition", a->partition, "Slurm partition");
    submit->add_option("--time", a->time, "Slurm time limit per task (e.g. 0:30:00)");
    submit->add_flag("--wait", a->wait, "Return when every task has ended");
    CLI::App* status = sub.add_subcommand("status", "Done / failed / pending / running, from the job directory");
    status->add_option("jobdir", a->jobDir)->required();
    status->add_flag("--json", a->json, "Last line: {\"done\", \"failed\", \"pending\", \"running\"}");
    CLI::App* merge = sub.add_subcommand("merge", "Write one model with every building, enhanced or passed through");
    merge->add_option("jobdir", a->jobDir)->required();
    merge->add_option("--out", a->out, "Output model (.city.json, .jsonl, .gml, .glb)")->required();
    merge->add_flag("--json", a->json, "Print the report as JSON on the last line");

    return [a, plan, run, job, submit, status, merge]() -> int {
        if (plan->parsed()) {
            a->plan.jobDir = a->jobDir;
            a->plan.buildings = splitList(a->buildings);
            a->plan.templates = splitList(a->templates);
            const city::Manifest m = city::planCity(a->plan);
            const auto& r = m.planReport;
            std::cout << a->jobDir << ": " << m.jobs.size() << " job(s) for " << r.value("buildings_selected", 0) << " building(s), "
                      << m.skipped.size() << " without points enough to enhance; " << r.value("points_assigned", 0) << " of "
                      << r.value("points_read", 0) << " points assigned (" << r.value("seconds", 0.0) << " s)\n";
            for (const auto& t : r.at("tiles")) {
                if (t.contains("note")) std::cout << "  " << t.at("file").get<std::string>() << ": " << t.at("note").get<std::string>() << "\n";
                if (t.contains("error")) std::cerr << "fenestra-cli: city plan: a scan tile could not be read, its points are missing: " << t.at("error").get<std::string>() << "\n";
            }
            for (const auto& s : m.skipped) std::cout << "  building " << s.at("id").get<std::string>() << ": " << s.at("reason").get<std::string>() << "\n";
            // The job directory is complete either way; 1 says some input was missing from it.
            return r.value("tiles_unreadable", 0) > 0 ? 1 : 0;
        }
        if (run->parsed()) {
            const city::StatusCounts c = city::runLocal(a->jobDir, {a->parallel, !a->noProgress, true, a->jobTimeout});
            std::cout << c.done << " done, " << c.failed << " failed, " << c.pending << " pending\n";
            if (a->json) std::cout << c.toJson().dump() << "\n";
            return c.failed > 0 ? 1 : 0;
        }
        if (job->parsed()) return city::runJob(a->jobDir, a->index);
        if (submit->parsed()) {
            const std::string id = city::submitSlurm(a->jobDir, {a->partition, a->time, a->wait});
            if (id.empty()) std::cout << "nothing to submit: every job is done or running\n";
            else std::cout << "submitted Slurm job array " << id << (a->wait ? " (ended)" : "") << "\n";
            if (a->wait) printStatus(a->jobDir, false);
            return 0;
        }
        if (status->parsed()) {
            printStatus(a->jobDir, a->json);
            return 0;
        }
        if (merge->parsed()) {
            const nlohmann::json r = city::mergeCity(a->jobDir, a->out);
            for (const auto& b : r.at("buildings"))
                if (b.at("state") != "enhanced")
                    std::cout << "  " << b.at("id").get<std::string>() << ": " << b.at("state").get<std::string>() << " — " << b.value("reason", std::string()) << "\n";
            std::cout << "wrote " << a->out << ": " << r.at("counts").dump() << "\n";
            if (a->json) std::cout << r.dump() << "\n";
            return 0;
        }
        return 1;
    };
}

const CliCommandRegistrar reg{"city", "A street or a city of buildings enhanced as independent jobs (local pool or Slurm)", &setup};

}  // namespace
}  // namespace fenestra::cli
