#pragma once
// The job directory of the city-scale runner (`fenestra-cli city …`, docs/city.md): one folder
// that holds the plan, every job's inputs and results, and each job's state, so that any runner —
// the local process pool, a Slurm job array, a person re-running one job by hand — reads and writes
// the same files and `city status` works the same for all of them.
//
//   JOBDIR/manifest.json          the plan: format + version, the model, scans, parameters, jobs
//   JOBDIR/jobs/NNNN/             one folder per job (NNNN = index, 4+ digits); nothing a job
//                                 writes leaves its folder, so jobs never collide
//     B.coarse.obj, B.points.ply  inputs per building B (its position in the job), written by plan
//     B.lod3.obj                  the sculpted LoD3 solid (faces labelled by semantic class)
//     running.json                {pid, host, started}: written when the job starts
//     result.json                 written last, atomically: the job is done when it exists
//     failed.json                 {message, …}: the job failed (a re-run replaces it)
//
// Every file is written atomically (model/atomic_file.h), so a job killed at any moment leaves
// either its previous state or its new one, never a half-written result; a job whose running.json
// names a process that no longer exists counts as pending again ("interrupted").
// Errors: IoError, ParseError naming the file; UnsupportedError for a job directory written by
// another format version (the message names both versions).

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace fenestra::city {

inline constexpr const char* kJobDirFormat = "fenestra-city-jobs";
inline constexpr int kJobDirVersion = 1;

/// One building of a job: its id in the model and its input files (relative to the job directory).
struct JobBuilding {
    std::string id;
    std::string coarse;        // LoD2 model of the building (OBJ, world coordinates)
    std::string points;        // its points (PLY), empty when none were found
    std::size_t pointCount = 0;
};

struct JobSpec {
    int index = 0;
    std::vector<JobBuilding> buildings;
    std::string folder() const;  // "jobs/0007"
};

struct Manifest {
    std::string model;                 // absolute path of the city model
    std::string modelCrs;              // as the model names it (may be empty)
    std::vector<std::string> scans;    // absolute paths of the scan tiles used
    double buffer = 3.0;               // metres
    nlohmann::json params = nlohmann::json::object();  // enhance parameters: walls, h, w, templates, min_points
    std::vector<JobSpec> jobs;
    /// Buildings of the selection that got no job, each {"id", "reason"} (e.g. no points at all).
    nlohmann::json skipped = nlohmann::json::array();
    nlohmann::json planReport = nlohmann::json::object();  // tiles read, points assigned, seconds

    nlohmann::json toJson() const;
    static Manifest fromJson(const nlohmann::json& j, const std::string& path);
};

/// Reads JOBDIR/manifest.json. Throws IoError, ParseError, UnsupportedError (another version).
Manifest readManifest(const std::string& jobDir);
/// Writes it atomically, creating the folder.
void writeManifest(const std::string& jobDir, const Manifest& manifest);

enum class JobState { Pending, Running, Done, Failed };
const char* toString(JobState s);

struct JobStatus {
    JobState state = JobState::Pending;
    std::string message;       // failure message, or "interrupted (pid N gone)" for a stale run
    nlohmann::json result;     // result.json when done
};

/// The state of job `index` as its files say. A running.json whose pid is gone on this host (and
/// no result) is Pending with message "interrupted"; one from another host is trusted as Running.
JobStatus jobStatus(const std::string& jobDir, const JobSpec& job);

struct StatusCounts {
    int done = 0, failed = 0, pending = 0, running = 0;
    nlohmann::json toJson() const { return {{"done", done}, {"failed", failed}, {"pending", pending}, {"running", running}}; }
};
StatusCounts countStatus(const std::string& jobDir, const Manifest& manifest);

/// Absolute path of a file inside the job directory.
std::string jobPath(const std::string& jobDir, const std::string& relative);

/// Writes `j` (pretty) atomically to JOBDIR/relative.
void writeJobJson(const std::string& jobDir, const std::string& relative, const nlohmann::json& j);
/// Reads JOBDIR/relative as JSON. Throws IoError / ParseError naming the file.
nlohmann::json readJobJson(const std::string& jobDir, const std::string& relative);

}  // namespace fenestra::city
