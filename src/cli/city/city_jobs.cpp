#include "cli/city/city_jobs.h"

#include "algo/city/footprint.h"
#include "algo/lidar/enhance_pipeline.h"
#include "io/city_model_io.h"
#include "io/file_format.h"
#include "io/laz/copc.h"
#include "io/laz/laz_format.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace fenestra::city {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string metres(double m) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", m);
    return buf;
}

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string absolute(const std::string& p) {
    std::error_code ec;
    const fs::path a = fs::absolute(p, ec);
    return ec ? p : a.lexically_normal().string();
}

std::string hostName() {
    char buf[256] = {};
    return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string("?");
}

std::string selfExe() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw IoError("/proc/self/exe", "cannot find this program's path: " + ec.message());
    return p.string();
}

// Every point-cloud file of the given files and folders (folders: their direct entries, sorted).
std::vector<std::string> scanFiles(const std::vector<std::string>& inputs) {
    std::vector<std::string> out;
    for (const std::string& in : inputs) {
        std::error_code ec;
        if (fs::is_directory(in, ec)) {
            std::vector<std::string> here;
            for (const auto& e : fs::directory_iterator(in, ec))
                if (e.is_regular_file()) {
                    const std::string ext = lowerExtension(e.path().string());
                    if (ext == "las" || ext == "laz" || ext == "ply" || ext == "xyz" || ext == "txt" || ext == "pts" || ext == "pcd" || ext == "csv")
                        here.push_back(absolute(e.path().string()));
                }
            if (ec) throw IoError(in, "cannot list the folder: " + ec.message());
            std::sort(here.begin(), here.end());
            if (here.empty()) throw InvalidArgumentError(in + ": the folder holds no point-cloud file (LAS, LAZ, PLY, XYZ, PCD)");
            out.insert(out.end(), here.begin(), here.end());
        } else {
            if (!fs::exists(in, ec)) throw IoError(in, "no such file or folder");
            out.push_back(absolute(in));
        }
    }
    return out;
}

// The horizontal EPSG code of a CRS, so a compound model CRS (3D BAG's 7415 = Amersfoort / RD New
// + NAP height) compares equal to its scans' horizontal 28992.
int horizontalEpsg(int code) {
    static const std::map<int, int> compound = {{7415, 28992}, {5555, 25832}, {5556, 25833}, {7409, 4258}, {9286, 4258}, {6697, 4258}};
    const auto it = compound.find(code);
    return it == compound.end() ? code : it->second;
}

// The header of a LAS/LAZ file (laz::parseLasHeader), nullopt when it cannot be read or is not LAS.
std::optional<laz::LasHeader> lasHeader(const std::string& path, std::ifstream& in) {
    std::uint8_t h[375];  // the LAS 1.4 header; 1.0–1.3 headers are 227 bytes
    in.read(reinterpret_cast<char*>(h), sizeof h);
    try {
        return laz::parseLasHeader(h, static_cast<std::size_t>(in.gcount()), path);
    } catch (const Error&) {
        return std::nullopt;
    }
}

// The EPSG code a LAS/LAZ file's projection VLRs declare (laz::declaredEpsg), 0 when none or when
// the header or VLRs do not parse. Reads the header and VLRs only.
int lasEpsg(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::optional<laz::LasHeader> las = lasHeader(path, in);
    std::error_code ec;
    if (!las || las->pointOffset < las->headerSize || las->pointOffset > fs::file_size(path, ec) || ec) return 0;
    std::vector<std::uint8_t> area(las->pointOffset - las->headerSize);
    in.clear();
    in.seekg(las->headerSize);
    if (!in.read(reinterpret_cast<char*>(area.data()), static_cast<std::streamsize>(area.size()))) return 0;
    try {
        return laz::declaredEpsg(laz::parseVlrs(area.data(), area.size(), las->headerSize, las->numVlrs, path), area.data(), las->headerSize);
    } catch (const Error&) {
        return 0;
    }
}

// The bounding box a LAS/LAZ header states, so a tile that meets no building is never decoded.
// False when the file is not LAS or the box is unusable: the tile is then decoded, and a damaged
// one reported, as any other.
bool lasBounds(const std::string& path, glm::dvec3& lo, glm::dvec3& hi) {
    std::ifstream in(path, std::ios::binary);
    const std::optional<laz::LasHeader> las = lasHeader(path, in);
    if (!las) return false;
    lo = {las->minXYZ[0], las->minXYZ[1], las->minXYZ[2]};
    hi = {las->maxXYZ[0], las->maxXYZ[1], las->maxXYZ[2]};
    return std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z) && lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z;
}

struct BuildingPoints {
    PointCloud cloud;
    bool originSet = false;
};

}  // namespace

// ---- plan -----------------------------------------------------------------------------------------

Manifest planCity(const PlanOptions& o) {
    const auto t0 = Clock::now();
    if (o.templates.empty()) throw InvalidArgumentError("--templates: give at least one .offc file");
    for (const std::string& t : o.templates) (void)readCodedMesh(t);  // fail now, not in every job
    const CityModel model = readCityModel(o.model);
    const std::vector<std::string> ids = model.selectBuildings(o.buildings);
    if (ids.empty()) throw InvalidArgumentError(o.model + ": the model has no building");

    Manifest m;
    m.model = absolute(o.model);
    m.modelCrs = model.crs;
    m.buffer = o.buffer;
    m.scans = scanFiles(o.scans);
    m.params = {{"walls", o.walls}, {"h", o.h}, {"w", o.w}, {"min_points", o.minPoints}, {"templates", nlohmann::json::array()}};
    for (const std::string& t : o.templates) m.params["templates"].push_back(absolute(t));

    // CRS: refuse a scan that names another horizontal CRS than the model, naming both.
    const int modelEpsg = horizontalEpsg(crsEpsgCode(model.crs));
    const int assumed = horizontalEpsg(crsEpsgCode(o.assumeCrs));
    if (!o.assumeCrs.empty() && assumed == 0) throw InvalidArgumentError("--assume-crs " + o.assumeCrs + ": not an EPSG code (e.g. EPSG:28992)");
    for (const std::string& s : m.scans) {
        const std::string ext = lowerExtension(s);
        if (ext != "las" && ext != "laz") continue;
        const int scanEpsg = horizontalEpsg(lasEpsg(s));
        if (assumed != 0 || scanEpsg == 0 || modelEpsg == 0) continue;
        if (scanEpsg != modelEpsg)
            throw InvalidArgumentError(s + ": the scan is in EPSG:" + std::to_string(scanEpsg) + " but the model " + o.model + " is in " + model.crs +
                                       " (EPSG:" + std::to_string(modelEpsg) + " horizontally); reproject one, or pass --assume-crs to treat them as one");
    }

    std::vector<BuildingFootprint> footprints;
    std::vector<Mesh> coarse;
    for (const std::string& id : ids) {
        // The building's best model: the highest LoD among it and its parts, all of that LoD (3D BAG
        // keeps an LoD0 footprint on the Building and LoD 1.2/1.3/2.2 solids on its BuildingPart:
        // mixing the footprint into the solid would leave a face inside the volume).
        double best = -1.0;
        for (const std::string& part : model.withDescendants(id))
            if (const CityObject* piece = model.find(part))
                for (const CityGeometry& g : piece->geometries) best = std::max(best, g.lodValue());
        coarse.push_back(cityObjectMesh(model, id, best));
        footprints.push_back(footprintOf(id, coarse.back()));
    }
    const FootprintIndex index(footprints, o.buffer);

    // Stream the tiles one by one: memory holds one tile (a COPC tile: one node) plus the points
    // assigned so far.
    std::vector<BuildingPoints> assigned(ids.size());
    nlohmann::json tiles = nlohmann::json::array();
    std::size_t total = 0, used = 0;
    std::vector<std::string> unreadable;  // tiles whose reading failed (named in the report)
    std::vector<std::uint32_t> hits;
    const auto assign = [&](const PointCloud& cloud) {
        std::size_t n = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const glm::dvec3 w = cloud.world(i);
            hits.clear();
            index.buildingsAt(w, hits);
            if (!hits.empty()) ++n;
            for (const std::uint32_t b : hits) {
                BuildingPoints& bp = assigned[b];
                if (!bp.originSet) {
                    bp.cloud.origin = glm::floor(glm::dvec3(footprints[b].boxMin, footprints[b].zMin));
                    bp.originSet = true;
                }
                bp.cloud.positions.emplace_back(glm::vec3(w - bp.cloud.origin));
            }
        }
        return n;
    };
    for (const std::string& s : m.scans) {
        const auto tt = Clock::now();
        const std::string ext = lowerExtension(s);
        glm::dvec3 lo, hi;
        if ((ext == "las" || ext == "laz") && lasBounds(s, lo, hi) && !index.overlapsBox(lo, hi)) {
            tiles.push_back({{"file", s}, {"points", 0}, {"assigned", 0}, {"seconds", secondsSince(tt)},
                             {"note", "its header's bounds meet no selected building (within " + metres(o.buffer) + " m): not decoded"}});
            continue;
        }
        std::size_t tilePoints = 0, tileUsed = 0;
        nlohmann::json copcReport;
        // A tile that cannot be read is reported, not fatal: one corrupt file of a survey must not
        // cost the plan of every other building. What it gave before the error stays assigned.
        try {
            if (ext == "laz" && laz::CopcReader::isCopc(s)) {
                // COPC: only the octree nodes whose cube meets a building's buffered box (and height
                // range) are read and decoded, each once however many buildings it meets.
                laz::CopcReader copc(s);
                std::map<std::uint64_t, laz::CopcNode> nodes;  // by chunk offset
                for (const BuildingFootprint& f : footprints) {
                    const double b = o.buffer;
                    const laz::CopcBox box{{f.boxMin.x - b, f.boxMin.y - b, f.zMin - b}, {f.boxMax.x + b, f.boxMax.y + b, f.zMax + b}};
                    for (const laz::CopcNode& n : copc.nodesIn(box, -1)) nodes.emplace(n.offset, n);
                }
                for (const auto& [offset, node] : nodes) {
                    const PointCloud part = copc.toCloud(copc.decodeNode(node));
                    tilePoints += part.size();
                    tileUsed += assign(part);
                }
                const laz::CopcReadStats st = copc.stats();  // before allNodes() reads the remaining hierarchy pages
                copcReport = {{"nodes_read", st.nodesDecoded}, {"bytes_read", st.totalBytes()}, {"file_bytes", copc.fileSize()}};
                copcReport["nodes"] = copc.allNodes().size();
            } else {
                const PointCloud tile = readPointCloud(s);
                tilePoints = tile.size();
                tileUsed = assign(tile);
            }
        } catch (const FileError& e) {
            total += tilePoints;
            used += tileUsed;
            unreadable.push_back(s);
            tiles.push_back({{"file", s}, {"points", tilePoints}, {"assigned", tileUsed}, {"seconds", secondsSince(tt)}, {"error", e.what()}});
            continue;
        }
        total += tilePoints;
        used += tileUsed;
        nlohmann::json tj = {{"file", s}, {"points", tilePoints}, {"assigned", tileUsed}, {"seconds", secondsSince(tt)}};
        if (!copcReport.is_null()) tj["copc"] = copcReport;
        if (tileUsed == 0) tj["note"] = "no point within " + metres(o.buffer) + " m of any selected building: the tile does not overlap the model";
        tiles.push_back(std::move(tj));
    }

    // Jobs: one per building, or consecutive small buildings packed up to groupPoints points.
    std::error_code ec;
    fs::create_directories(fs::path(o.jobDir) / "jobs", ec);
    if (ec) throw IoError(o.jobDir, "cannot create the job directory: " + ec.message());
    JobSpec current;
    std::size_t currentPoints = 0;
    auto flush = [&] {
        if (current.buildings.empty()) return;
        current.index = static_cast<int>(m.jobs.size());
        m.jobs.push_back(current);
        current = {};
        currentPoints = 0;
    };
    std::vector<std::pair<std::size_t, std::size_t>> placement;  // (job, slot) per building with a job
    for (std::size_t b = 0; b < ids.size(); ++b) {
        const std::size_t n = assigned[b].cloud.size();
        if (n < o.minPoints) {
            std::string reason = m.scans.empty() ? std::string("the plan was given no scan")
                                 : n == 0        ? "no scan point within " + metres(o.buffer) + " m of its footprint"
                                                 : std::to_string(n) + " scan points within the buffer, fewer than --min-points " + std::to_string(o.minPoints);
            if (!unreadable.empty())
                reason += " (" + std::to_string(unreadable.size()) + " scan tile(s) could not be read, e.g. " + unreadable.front() + ": see the plan report)";
            m.skipped.push_back({{"id", ids[b]}, {"points", n}, {"reason", reason}});
            continue;
        }
        if (o.groupPoints == 0 || currentPoints + n > o.groupPoints) flush();
        current.buildings.push_back({ids[b], "", "", n});
        currentPoints += n;
        placement.emplace_back(b, 0);
        if (o.groupPoints == 0) flush();
    }
    flush();
    // Write the inputs per job (B = the building's position in its job).
    std::size_t next = 0;
    for (JobSpec& job : m.jobs)
        for (std::size_t k = 0; k < job.buildings.size(); ++k, ++next) {
            const std::size_t b = placement[next].first;
            JobBuilding& jb = job.buildings[k];
            fs::create_directories(fs::path(o.jobDir) / job.folder(), ec);
            jb.coarse = job.folder() + "/" + std::to_string(k) + ".coarse.obj";
            jb.points = job.folder() + "/" + std::to_string(k) + ".points.ply";
            writeMesh(jobPath(o.jobDir, jb.coarse), coarse[b]);
            writePointCloud(jobPath(o.jobDir, jb.points), assigned[b].cloud);
        }
    m.planReport = {{"buildings_selected", ids.size()}, {"jobs", m.jobs.size()}, {"skipped", m.skipped.size()},
                    {"points_read", total}, {"points_assigned", used}, {"tiles", tiles}, {"tiles_unreadable", unreadable.size()},
                    {"seconds", secondsSince(t0)}};
    writeManifest(o.jobDir, m);
    return m;
}

// ---- one job --------------------------------------------------------------------------------------

int runJob(const std::string& jobDir, int index) {
    const Manifest m = readManifest(jobDir);
    if (index < 0 || index >= static_cast<int>(m.jobs.size()))
        throw InvalidArgumentError("--index " + std::to_string(index) + ": the job directory has jobs 0–" + std::to_string(m.jobs.size() - 1));
    const JobSpec& job = m.jobs[static_cast<std::size_t>(index)];
    const auto t0 = Clock::now();
    writeJobJson(jobDir, job.folder() + "/running.json",
                 {{"pid", static_cast<long>(::getpid())}, {"host", hostName()}, {"started", static_cast<long long>(std::time(nullptr))}});
    std::error_code ec;
    try {
        std::vector<CodedPlanarMesh> templates;
        for (const auto& t : m.params.at("templates")) templates.push_back(readCodedMesh(t.get<std::string>()));
        lidar::EnhanceParams p;
        p.split.mapping.walls = m.params.value("walls", 1);
        p.split.split.h = m.params.value("h", 2.0);
        p.split.split.w = m.params.value("w", 0.3);
        nlohmann::json buildings = nlohmann::json::array();
        for (std::size_t k = 0; k < job.buildings.size(); ++k) {
            const JobBuilding& b = job.buildings[k];
            const auto tb = Clock::now();
            nlohmann::json r = {{"id", b.id}, {"points", b.pointCount}};
            const PointCloud cloud = readPointCloud(jobPath(jobDir, b.points));
            const Mesh coarse = mergeCoplanarFaces(readMesh(jobPath(jobDir, b.coarse)));
            r["read_seconds"] = secondsSince(tb);
            try {
                const auto te = Clock::now();
                const lidar::EnhanceResult e = lidar::runEnhance(cloud, coarse, templates, p);
                r["enhance_seconds"] = secondsSince(te);
                std::size_t placed = 0;
                for (const auto& w : e.placements) placed += w.size();
                r["walls"] = e.split.walls.size();
                r["placements"] = placed;
                r["mesh"] = e.check.summary();
                if (placed == 0) {
                    r["state"] = "passed";
                    r["reason"] = "no opening found on the mapped wall(s): nothing to sculpt";
                } else if (!e.check.ok()) {
                    r["state"] = "passed";
                    r["reason"] = "the sculpted solid fails the mesh checks (" + e.check.summary() + ")";
                } else {
                    const std::string lod3 = job.folder() + "/" + std::to_string(k) + ".lod3.obj";
                    writeMesh(jobPath(jobDir, lod3), e.sculpted.mesh);
                    r["state"] = "enhanced";
                    r["lod3"] = lod3;
                }
            } catch (const InvalidArgumentError& err) {
                // What the points do not support (no wall plane, no wall on the model …) is a
                // result, not a failure: the building passes through with the reason.
                r["state"] = "passed";
                r["reason"] = err.what();
            }
            r["seconds"] = secondsSince(tb);
            buildings.push_back(std::move(r));
        }
        writeJobJson(jobDir, job.folder() + "/result.json",
                     {{"index", index}, {"buildings", buildings}, {"seconds", secondsSince(t0)}, {"host", hostName()}});
        fs::remove(jobPath(jobDir, job.folder() + "/failed.json"), ec);
        fs::remove(jobPath(jobDir, job.folder() + "/running.json"), ec);
        return 0;
    } catch (const std::exception& e) {
        writeJobJson(jobDir, job.folder() + "/failed.json", {{"index", index}, {"message", e.what()}, {"seconds", secondsSince(t0)}, {"host", hostName()}});
        fs::remove(jobPath(jobDir, job.folder() + "/running.json"), ec);
        std::cerr << "fenestra-cli: job " << index << ": " << e.what() << "\n";
        return 1;
    }
}

// ---- local pool -----------------------------------------------------------------------------------

namespace {

pid_t spawnJob(const std::string& exe, const std::string& jobDir, const JobSpec& job) {
    const std::string log = jobPath(jobDir, job.folder() + "/log.txt");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    const std::string idx = std::to_string(job.index);
    std::vector<std::string> args = {exe, "city", "job", jobDir, "--index", idx};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw IoError(exe, "cannot start a job process: " + std::string(std::strerror(rc)));
    return pid;
}

std::string clock(double s) {
    const long t = std::lround(std::max(0.0, s));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

}  // namespace

StatusCounts runLocal(const std::string& jobDir, const RunOptions& o) {
    const Manifest m = readManifest(jobDir);
    const std::string exe = selfExe();
    std::vector<const JobSpec*> todo;
    int alreadyDone = 0;
    for (const JobSpec& job : m.jobs) {
        const JobStatus s = jobStatus(jobDir, job);
        if (s.state == JobState::Done) ++alreadyDone;
        else if (s.state == JobState::Pending || (s.state == JobState::Failed && o.retryFailed)) todo.push_back(&job);
    }
    const bool tty = ::isatty(2);
    const int parallel = std::max(1, o.parallel);
    const auto t0 = Clock::now();
    std::map<pid_t, std::pair<const JobSpec*, Clock::time_point>> running;
    nlohmann::json processes = nlohmann::json::array();
    std::set<pid_t> timedOut;
    std::size_t next = 0;
    int finished = 0, failed = 0;
    auto report = [&](bool final) {
        if (!o.progress) return;
        const int n = static_cast<int>(todo.size());
        const double elapsed = secondsSince(t0);
        const int width = 30;
        const int filled = n == 0 ? width : width * (finished + failed) / n;
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.resize(width, '.');
        std::string eta = "--:--";
        if (finished + failed > 0) eta = clock(elapsed / (finished + failed) * (n - finished - failed));
        std::fprintf(stderr, "%s[%s] %d/%d jobs · %d failed · %zu running · %s elapsed · ETA %s%s", tty ? "\r" : "", bar.c_str(), finished + failed, n,
                     failed, running.size(), clock(elapsed).c_str(), final ? "0:00" : eta.c_str(), (tty && !final) ? "" : "\n");
        std::fflush(stderr);
    };
    if (o.progress && alreadyDone > 0) std::fprintf(stderr, "city run: %d job(s) already done, skipped\n", alreadyDone);
    report(false);
    while (next < todo.size() || !running.empty()) {
        while (next < todo.size() && static_cast<int>(running.size()) < parallel) {
            const JobSpec* job = todo[next++];
            running[spawnJob(exe, jobDir, *job)] = {job, Clock::now()};
        }
        int status = 0;
        struct rusage usage {};
        const pid_t pid = ::wait4(-1, &status, o.jobTimeout > 0 ? WNOHANG : 0, &usage);
        if (pid < 0) break;
        if (pid == 0) {
            // A job past its time limit is killed (a hang on odd data must not stall the city).
            for (const auto& [child, info] : running)
                if (secondsSince(info.second) > o.jobTimeout && timedOut.insert(child).second) ::kill(child, SIGKILL);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            continue;
        }
        const auto it = running.find(pid);
        if (it == running.end()) continue;
        const JobSpec* job = it->second.first;
        processes.push_back({{"index", job->index},
                             {"wall_seconds", secondsSince(it->second.second)},
                             {"cpu_seconds", usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec)},
                             {"max_rss_mb", usage.ru_maxrss / 1024.0},
                             {"exit", WIFEXITED(status) ? WEXITSTATUS(status) : -1}});
        running.erase(it);
        // The job records its own failure; a job killed by a signal could not, so record it here.
        if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
            ++failed;
            if (timedOut.count(pid) || jobStatus(jobDir, *job).state != JobState::Failed) {
                const std::string why = timedOut.count(pid) ? "timed out after " + metres(o.jobTimeout) + " s (--job-timeout) and was killed"
                                        : WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                                              : "exited with code " + std::to_string(WEXITSTATUS(status));
                writeJobJson(jobDir, job->folder() + "/failed.json", {{"index", job->index}, {"message", why + " (log: " + job->folder() + "/log.txt)"}});
                std::error_code ec;
                fs::remove(jobPath(jobDir, job->folder() + "/running.json"), ec);
            }
        } else {
            ++finished;
        }
        report(false);
    }
    report(true);
    // What each process cost (wall, CPU, peak memory): the runner's own record, for benchmarks.
    writeJobJson(jobDir, "run-report.json", {{"parallel", parallel}, {"seconds", secondsSince(t0)}, {"processes", processes}});
    return countStatus(jobDir, m);
}

// ---- Slurm ----------------------------------------------------------------------------------------

std::string submitSlurm(const std::string& jobDir, const SlurmOptions& o) {
    const Manifest m = readManifest(jobDir);
    const std::string dir = absolute(jobDir);
    std::vector<int> todo;
    for (const JobSpec& job : m.jobs)
        if (jobStatus(jobDir, job).state != JobState::Done && jobStatus(jobDir, job).state != JobState::Running) todo.push_back(job.index);
    if (todo.empty()) return "";
    // --array takes ranges: "0-4,7,9-11".
    std::string array;
    for (std::size_t i = 0; i < todo.size();) {
        std::size_t j = i;
        while (j + 1 < todo.size() && todo[j + 1] == todo[j] + 1) ++j;
        if (!array.empty()) array += ",";
        array += std::to_string(todo[i]) + (j > i ? "-" + std::to_string(todo[j]) : "");
        i = j + 1;
    }
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "slurm", ec);
    const std::string script = dir + "/slurm/array.sh";
    std::string s = "#!/bin/bash\n# Written by fenestra-cli city submit: one array task per job of " + dir + "\n";
    s += "#SBATCH --job-name=fenestra-city\n#SBATCH --output=" + dir + "/slurm/task-%a.log\n#SBATCH --cpus-per-task=1\n";
    if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
    s += "exec '" + selfExe() + "' city job '" + dir + "' --index \"$SLURM_ARRAY_TASK_ID\"\n";
    writeFileAtomically(script, s);
    fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read, ec);

    std::string cmd = "sbatch --parsable --array=" + array + " '" + script + "' 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) throw IoError("sbatch", "cannot run sbatch");
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int status = ::pclose(p);
    std::string id = out.substr(0, out.find_first_of(";\n"));
    const bool idOk = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!idOk || !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        while (!out.empty() && out.back() == '\n') out.pop_back();
        throw IoError("sbatch", out.empty() ? "submission failed (is Slurm installed and SLURM_CONF set?)" : out);
    }
    writeJobJson(dir, "slurm/submitted.json", {{"job_id", id}, {"array", array}, {"tasks", todo.size()}, {"submitted", static_cast<long long>(std::time(nullptr))}});
    if (o.wait) {
        // Wait on the job directory itself (every task ends by writing result.json or failed.json),
        // polling 4 times a second: sbatch --wait polls Slurm with growing intervals of up to 10 s
        // (measured: a 6-task array took 11 s against 2.3 s locally). A task Slurm ends before it can
        // write anything (time limit, node failure) leaves its job pending: once squeue no longer
        // lists the array, stop waiting and let status say so.
        int idle = 0;
        for (;;) {
            bool open = false;
            for (const int i : todo) {
                const JobState st = jobStatus(dir, m.jobs[static_cast<std::size_t>(i)]).state;
                if (st == JobState::Pending || st == JobState::Running) open = true;
            }
            if (!open) break;
            if (++idle % 20 == 0) {  // every 5 s, ask Slurm whether the array still exists
                FILE* q = ::popen(("squeue -h -j " + id + " 2>/dev/null").c_str(), "r");
                bool listed = false;
                if (q) {
                    while (std::fgets(buf, sizeof buf, q)) listed = true;
                    ::pclose(q);
                }
                if (!listed) break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(250));
        }
    }
    return id;
}

// ---- merge ----------------------------------------------------------------------------------------

nlohmann::json mergeCity(const std::string& jobDir, const std::string& out) {
    const Manifest m = readManifest(jobDir);
    CityModel model = readCityModel(m.model);
    std::map<std::string, nlohmann::json> state;  // per building id
    for (const auto& s : m.skipped) state[s.at("id").get<std::string>()] = {{"state", "passed"}, {"reason", s.at("reason")}};
    for (const JobSpec& job : m.jobs) {
        const JobStatus st = jobStatus(jobDir, job);
        for (std::size_t k = 0; k < job.buildings.size(); ++k) {
            const std::string& id = job.buildings[k].id;
            if (st.state == JobState::Failed) state[id] = {{"state", "failed"}, {"reason", st.message}};
            else if (st.state != JobState::Done) state[id] = {{"state", toString(st.state)}, {"reason", "job " + std::to_string(job.index) + " has not finished"}};
        }
        if (st.state != JobState::Done) continue;
        for (const auto& r : st.result.at("buildings")) {
            const std::string id = r.at("id").get<std::string>();
            if (r.value("state", std::string()) == "enhanced") {
                setLod3Solid(model, id, readMesh(jobPath(jobDir, r.at("lod3").get<std::string>())));
                state[id] = {{"state", "enhanced"}, {"placements", r.value("placements", 0)}};
            } else {
                state[id] = {{"state", "passed"}, {"reason", r.value("reason", std::string())}};
            }
        }
    }
    nlohmann::json rows = nlohmann::json::array();
    std::map<std::string, int> counts;
    for (const std::string& id : model.buildingIds()) {
        nlohmann::json row = state.count(id) ? state[id] : nlohmann::json{{"state", "passed"}, {"reason", "not selected in the plan"}};
        row["id"] = id;
        ++counts[row["state"].get<std::string>()];
        rows.push_back(std::move(row));
    }
    writeCityModel(model, out);
    nlohmann::json report = {{"out", out}, {"buildings", rows}, {"counts", counts}};
    writeJobJson(jobDir, "merge-report.json", report);
    return report;
}

}  // namespace fenestra::city
