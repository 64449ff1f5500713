#pragma once
// The steps of the city-scale runner (docs/city.md), each usable on its own:
//   planCity   model + scan tiles → job directory (one job per building or per group of small ones)
//   runJob     one job: enhance each of its buildings, write its results atomically
//   runLocal   every job that is not done, in a pool of N child processes, with progress and ETA
//   submitSlurm the same as a Slurm job array (`sbatch --array`), each task one `city job`
//   mergeCity  one model with every building: enhanced (LoD3 added) or passed through, with a report
// Errors: the model/error.h types naming the file; a job's own failure is recorded in the job
// directory (failed.json) and reported, never lost.

#include "cli/city/job_dir.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace fenestra::city {

struct PlanOptions {
    std::string model;
    std::vector<std::string> scans;       // files or folders (every point-cloud file inside)
    std::string jobDir;
    double buffer = 3.0;                  // metres around each footprint and its height range
    std::vector<std::string> buildings;   // selection (empty = all)
    std::vector<std::string> templates;   // .offc files for enhance
    int walls = 1;                        // walls mapped per building
    double h = 2.0, w = 0.3;              // splitting windows (metres)
    std::size_t minPoints = 2000;         // fewer points: the building is passed through
    std::size_t groupPoints = 0;          // pack consecutive small buildings into one job up to this many points
    std::string assumeCrs;                // use this CRS for scans that name none, or override a mismatch check
};

/// Writes the job directory. Returns the manifest written. Throws InvalidArgumentError (no
/// building selected, a CRS mismatch between model and scans), IoError / ParseError from readers.
Manifest planCity(const PlanOptions& options);

/// Runs job `index` of the job directory (what `city job` and every runner call). Returns 0 when the
/// job is done (each building enhanced or passed through with a reason), 1 when it failed (failed.json
/// written). Throws only for a job directory that cannot be read.
int runJob(const std::string& jobDir, int index);

struct RunOptions {
    int parallel = 1;
    bool progress = true;     // a progress bar with ETA on stderr
    bool retryFailed = true;  // failed jobs run again (finished ones are always skipped)
    double jobTimeout = 0.0;  // seconds; a job running longer is killed and recorded failed (0: no limit)
};
/// Returns the counts after the run.
StatusCounts runLocal(const std::string& jobDir, const RunOptions& options);

struct SlurmOptions {
    std::string partition, time;
    bool wait = false;  // return when every task has ended (polls the job directory)
};
/// Writes JOBDIR/slurm/array.sh and submits it for the jobs that are not done. Returns the Slurm job
/// id ("" when nothing was left to do). Throws IoError when sbatch is missing or refuses.
std::string submitSlurm(const std::string& jobDir, const SlurmOptions& options);

/// Writes one model with every building of the input (enhanced or unchanged) and returns the report
/// {"buildings": [{"id", "state": enhanced|passed|failed|pending|not-selected, "reason"}], counts}.
nlohmann::json mergeCity(const std::string& jobDir, const std::string& out);

}  // namespace fenestra::city
