#include "cli/city/job_dir.h"

#include "model/atomic_file.h"
#include "model/error.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <unistd.h>

namespace fenestra::city {
namespace fs = std::filesystem;

std::string JobSpec::folder() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "jobs/%04d", index);
    return buf;
}

nlohmann::json Manifest::toJson() const {
    nlohmann::json js = nlohmann::json::array();
    for (const auto& job : jobs) {
        nlohmann::json bs = nlohmann::json::array();
        for (const auto& b : job.buildings)
            bs.push_back({{"id", b.id}, {"coarse", b.coarse}, {"points", b.points}, {"point_count", b.pointCount}});
        js.push_back({{"index", job.index}, {"folder", job.folder()}, {"buildings", bs}});
    }
    return {{"format", kJobDirFormat}, {"version", kJobDirVersion}, {"model", model}, {"model_crs", modelCrs},
            {"scans", scans}, {"buffer", buffer}, {"params", params}, {"jobs", js}, {"skipped", skipped},
            {"plan", planReport}};
}

Manifest Manifest::fromJson(const nlohmann::json& j, const std::string& path) {
    if (!j.is_object() || j.value("format", std::string()) != kJobDirFormat)
        throw ParseError(path, "", "not a Fenestra job directory manifest (no \"format\": \"" + std::string(kJobDirFormat) + "\")");
    const int version = j.value("version", -1);
    if (version != kJobDirVersion)
        throw UnsupportedError(path, "job directory of format version " + std::to_string(version) + "; this fenestra-cli reads version " +
                                         std::to_string(kJobDirVersion) + " (plan it again with this version)");
    try {
        Manifest m;
        m.model = j.at("model").get<std::string>();
        m.modelCrs = j.value("model_crs", std::string());
        m.scans = j.at("scans").get<std::vector<std::string>>();
        m.buffer = j.at("buffer").get<double>();
        m.params = j.at("params");
        m.skipped = j.value("skipped", nlohmann::json::array());
        m.planReport = j.value("plan", nlohmann::json::object());
        for (const auto& jj : j.at("jobs")) {
            JobSpec s;
            s.index = jj.at("index").get<int>();
            for (const auto& b : jj.at("buildings"))
                s.buildings.push_back({b.at("id").get<std::string>(), b.at("coarse").get<std::string>(), b.at("points").get<std::string>(),
                                       b.at("point_count").get<std::size_t>()});
            if (s.index != static_cast<int>(m.jobs.size())) throw ParseError(path, "job " + std::to_string(m.jobs.size()), "jobs must be numbered 0, 1, 2, … in order");
            m.jobs.push_back(std::move(s));
        }
        return m;
    } catch (const nlohmann::json::exception& e) {
        throw ParseError(path, "", std::string("malformed manifest: ") + e.what());
    }
}

std::string jobPath(const std::string& jobDir, const std::string& relative) { return (fs::path(jobDir) / relative).string(); }

nlohmann::json readJobJson(const std::string& jobDir, const std::string& relative) {
    const std::string path = jobPath(jobDir, relative);
    const std::string text = readFile(path);
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw ParseError(path, "byte " + std::to_string(e.byte), "not JSON");
    }
}

void writeJobJson(const std::string& jobDir, const std::string& relative, const nlohmann::json& j) {
    const fs::path path = fs::path(jobDir) / relative;
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw IoError(path.parent_path().string(), "cannot create the folder: " + ec.message());
    writeFileAtomically(path.string(), j.dump(1) + "\n");
}

Manifest readManifest(const std::string& jobDir) {
    const std::string path = jobPath(jobDir, "manifest.json");
    if (!fs::exists(path)) throw IoError(path, "no manifest: not a job directory (make one with `fenestra-cli city plan`)");
    return Manifest::fromJson(readJobJson(jobDir, "manifest.json"), path);
}

void writeManifest(const std::string& jobDir, const Manifest& manifest) { writeJobJson(jobDir, "manifest.json", manifest.toJson()); }

const char* toString(JobState s) {
    switch (s) {
        case JobState::Pending: return "pending";
        case JobState::Running: return "running";
        case JobState::Done: return "done";
        case JobState::Failed: return "failed";
    }
    return "?";
}

namespace {
std::string hostName() {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
    return buf;
}
bool processAlive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }
}  // namespace

JobStatus jobStatus(const std::string& jobDir, const JobSpec& job) {
    JobStatus st;
    const std::string folder = job.folder();
    if (fs::exists(jobPath(jobDir, folder + "/result.json"))) {
        st.state = JobState::Done;
        st.result = readJobJson(jobDir, folder + "/result.json");
        return st;
    }
    if (fs::exists(jobPath(jobDir, folder + "/running.json"))) {
        nlohmann::json r;
        try {
            r = readJobJson(jobDir, folder + "/running.json");
        } catch (const Error&) {
            r = nlohmann::json::object();
        }
        const long pid = r.value("pid", 0L);
        const std::string host = r.value("host", std::string());
        if (host != hostName() || processAlive(pid)) {
            st.state = JobState::Running;
            st.message = "pid " + std::to_string(pid) + " on " + host;
            return st;
        }
        st.message = "interrupted (pid " + std::to_string(pid) + " is gone)";
    }
    if (fs::exists(jobPath(jobDir, folder + "/failed.json"))) {
        st.state = JobState::Failed;
        const nlohmann::json f = readJobJson(jobDir, folder + "/failed.json");
        st.message = f.value("message", std::string("failed"));
    }
    return st;
}

StatusCounts countStatus(const std::string& jobDir, const Manifest& manifest) {
    StatusCounts c;
    for (const auto& job : manifest.jobs) {
        switch (jobStatus(jobDir, job).state) {
            case JobState::Done: ++c.done; break;
            case JobState::Failed: ++c.failed; break;
            case JobState::Running: ++c.running; break;
            case JobState::Pending: ++c.pending; break;
        }
    }
    return c;
}

}  // namespace fenestra::city
