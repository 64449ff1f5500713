// fenestra-cli city … run as processes (FENESTRA_CLI) on a synthetic street (`synth --street`): the
// plan assigns every building its points, the local pool runs the jobs, status counts them, merge
// writes one model with every building; a killed or failed job re-runs while finished ones are
// skipped; bad input (no points, a tile off the model, a corrupt tile, a job directory of another
// version, a CRS mismatch) gives a clear message; and the same street submitted to a one-node Slurm
// cluster (scripts/slurm-cluster.sh) merges to the same model, building by building.

#include "cli/cli_runner.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

using fenestra::test::runCli;
using fenestra::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kSource = FENESTRA_SOURCE_DIR;

nlohmann::json lastJson(const fenestra::test::CliResult& r) { return nlohmann::json::parse(r.lastLine()); }

nlohmann::json readJson(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

// The points of a job's PLY as plan writes them (binary little-endian doubles x, y, z, world
// coordinates), rounded to millimetres and sorted: a point set that does not depend on read order.
std::vector<std::array<long long, 3>> pointSetOf(const std::string& ply) {
    std::ifstream in(ply, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t end = bytes.find("end_header\n");
    EXPECT_NE(bytes.find("property double x\nproperty double y\nproperty double z\nend_header"), std::string::npos) << ply;
    std::vector<std::array<long long, 3>> out;
    if (end == std::string::npos) return out;
    for (std::size_t at = end + 11; at + 24 <= bytes.size(); at += 24) {
        double v[3];
        std::memcpy(v, bytes.data() + at, sizeof v);
        out.push_back({std::llround(v[0] * 1000), std::llround(v[1] * 1000), std::llround(v[2] * 1000)});
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::string templatesOf(const std::string& dir) {
    std::string list;
    for (const char* t : {"street_window_a", "street_window_b", "street_window_c", "street_shop", "street_door"})
        list += (list.empty() ? "" : ",") + dir + "/templates/" + t + ".offc";
    return list;
}

// One street for all tests of this file (synthesising it is the slow part).
class CityStreet : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_dir = new TempDir();
        s_synth = runCli("synth --street 4 --points 60000 --seed 3 --tile-size 30 --out-dir " + s_dir->file("street"));
    }
    static void TearDownTestSuite() {
        delete s_dir;
        s_dir = nullptr;
    }
    static std::string street() { return s_dir->file("street"); }
    static std::string plan(const std::string& jobs, const std::string& extra = "") {
        const auto r = runCli("city plan " + street() + "/street.city.json --scans " + street() + "/scans --templates " + templatesOf(street()) +
                              " --out " + jobs + " " + extra);
        EXPECT_EQ(r.exitCode, 0) << r.output;
        return r.output;
    }
    static inline TempDir* s_dir = nullptr;
    static inline fenestra::test::CliResult s_synth;
};

std::map<std::string, std::string> statesOf(const nlohmann::json& report) {
    std::map<std::string, std::string> m;
    for (const auto& b : report.at("buildings")) m[b.at("id").get<std::string>()] = b.at("state").get<std::string>();
    return m;
}

// Per building of a merged CityJSON: the number of Window and Door surfaces of its LoD3 geometry
// (-1 when it has none), read straight from the JSON, independently of Fenestra's reader.
std::map<std::string, std::pair<int, int>> openingsPerBuilding(const std::string& cityJson) {
    const nlohmann::json j = readJson(cityJson);
    std::map<std::string, std::pair<int, int>> out;
    for (const auto& [id, o] : j.at("CityObjects").items()) {
        if (o.at("type") != "Building") continue;
        std::pair<int, int> n{-1, -1};
        for (const auto& g : o.value("geometry", nlohmann::json::array())) {
            if (g.at("lod").get<std::string>() != "3") continue;
            n = {0, 0};
            for (const auto& s : g.at("semantics").at("surfaces")) {
                if (s.at("type") == "Window") ++n.first;
                if (s.at("type") == "Door") ++n.second;
            }
        }
        out[id] = n;
    }
    return out;
}

TEST_F(CityStreet, SynthWritesModelsTilesTruthAndTemplates) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    const nlohmann::json summary = readJson(street() + "/street.json");
    ASSERT_EQ(summary.at("buildings").size(), 4u);
    std::size_t tilePoints = 0;
    for (const auto& t : summary.at("tiles")) {
        // Each tile is a LAS/LAZ file whose header (read here by hand) counts the points the summary says.
        std::ifstream in(t.at("file").get<std::string>(), std::ios::binary);
        std::array<char, 255> h{};
        ASSERT_TRUE(in.read(h.data(), h.size())) << t.dump();
        EXPECT_EQ(std::string(h.data(), 4), "LASF") << t.dump();
        std::uint32_t legacy = 0;
        std::uint64_t count14 = 0;
        std::memcpy(&legacy, h.data() + 107, 4);
        std::memcpy(&count14, h.data() + 247, 8);
        const std::uint64_t n = (h[24] == 1 && h[25] >= 4 && count14 > 0) ? count14 : legacy;
        EXPECT_EQ(n, t.at("points").get<std::uint64_t>()) << t.dump();
        tilePoints += t.at("points").get<std::size_t>();
    }
    EXPECT_EQ(tilePoints, summary.at("points").get<std::size_t>());
    EXPECT_GE(summary.at("tiles").size(), 2u);  // 4 buildings of ≥ 8.4 m in 30 m tiles
    const nlohmann::json city = readJson(street() + "/street.city.json");
    EXPECT_EQ(city.at("CityObjects").size(), 4u);
    // The CityGML twin holds the same four buildings.
    std::ifstream gml(street() + "/street.gml");
    const std::string gmlText((std::istreambuf_iterator<char>(gml)), std::istreambuf_iterator<char>());
    std::size_t buildings = 0;
    for (std::size_t at = gmlText.find("<bldg:Building "); at != std::string::npos; at = gmlText.find("<bldg:Building ", at + 1)) ++buildings;
    EXPECT_EQ(buildings, 4u);
    // Every building's truth names it and counts the points the summary gives it.
    for (const auto& b : summary.at("buildings")) {
        const nlohmann::json truth = readJson(b.at("truth").get<std::string>());
        EXPECT_EQ(truth.at("building").at("name"), b.at("id")) << b.dump();
        EXPECT_EQ(truth.at("scan").at("points"), b.at("points")) << b.dump();
        EXPECT_FALSE(truth.at("walls").empty()) << b.dump();
    }
}

TEST_F(CityStreet, PlanRunStatusMergeEnhanceEveryBuilding) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    TempDir t;
    const std::string jobs = t.file("jobs");
    plan(jobs);
    const nlohmann::json manifest = readJson(jobs + "/manifest.json");
    ASSERT_EQ(manifest.at("jobs").size(), 4u);
    // Each building got about its own scan's points: ≥ 80 % of what synth scanned of it.
    const nlohmann::json summary = readJson(street() + "/street.json");
    std::map<std::string, std::size_t> scanned;
    for (const auto& b : summary.at("buildings")) scanned[b.at("id")] = b.at("points");
    for (const auto& j : manifest.at("jobs")) {
        const auto& b = j.at("buildings").at(0);
        EXPECT_GE(b.at("point_count").get<double>(), 0.8 * scanned.at(b.at("id"))) << b.at("id");
    }

    auto status = runCli("city status " + jobs + " --json");
    ASSERT_EQ(status.exitCode, 0) << status.output;
    EXPECT_EQ(lastJson(status), (nlohmann::json{{"done", 0}, {"failed", 0}, {"pending", 4}, {"running", 0}}));

    const auto run = runCli("city run " + jobs + " -j 2 --json");
    ASSERT_EQ(run.exitCode, 0) << run.output;
    EXPECT_EQ(lastJson(run), (nlohmann::json{{"done", 4}, {"failed", 0}, {"pending", 0}, {"running", 0}}));
    EXPECT_NE(run.output.find("ETA"), std::string::npos);

    const auto merge = runCli("city merge " + jobs + " --out " + t.file("city.city.json") + " --json");
    ASSERT_EQ(merge.exitCode, 0) << merge.output;
    const nlohmann::json report = lastJson(merge);
    for (const auto& [id, state] : statesOf(report)) EXPECT_EQ(state, "enhanced") << id << ": " << merge.output;
    // Every building's LoD3 has its front's windows as Window surfaces (one wall mapped; counted
    // straight from the CityJSON), and nothing that is not an opening of the truth. Known limit: the
    // template fitting never chooses the door template for a door reaching the ground (its cluster
    // box is open at the bottom), so a door comes out as a Window (3 of these 4 buildings) or not at
    // all (1): 70 of the street's 71 openings are sculpted, its 67 windows among them.
    const auto openings = openingsPerBuilding(t.file("city.city.json"));
    ASSERT_EQ(openings.size(), 4u);
    int found = 0, truthOpenings = 0;
    for (const auto& b : summary.at("buildings")) {
        const nlohmann::json truth = readJson(b.at("truth").get<std::string>());
        const auto& front = truth.at("walls").at(0);
        const int windows = static_cast<int>(front.at("windows").size()), doors = static_cast<int>(front.at("doors").size());
        const auto [w, d] = openings.at(b.at("id"));
        EXPECT_GE(w + d, windows) << b.at("id");
        EXPECT_LE(w + d, windows + doors) << b.at("id");
        found += w + d;
        truthOpenings += windows + doors;
    }
    EXPECT_EQ(truthOpenings, 71);
    EXPECT_GE(found, 70);
}

TEST_F(CityStreet, FinishedJobsAreSkippedAndAFailedJobRecordsItsMessageAndReruns) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    TempDir t;
    const std::string jobs = t.file("jobs");
    plan(jobs);
    // Break job 1's points: it must fail with a message naming the file, the others finish.
    const std::string points = jobs + "/jobs/0001/0.points.ply";
    const std::string saved = t.file("saved.ply");
    fs::copy_file(points, saved);
    { std::ofstream(points, std::ios::trunc) << "ply\nformat ascii 1.0\nelement vertex 5\n"; }
    auto run = runCli("city run " + jobs + " -j 2 --no-progress --json");
    EXPECT_EQ(run.exitCode, 1);
    EXPECT_EQ(lastJson(run), (nlohmann::json{{"done", 3}, {"failed", 1}, {"pending", 0}, {"running", 0}}));
    const nlohmann::json failed = readJson(jobs + "/jobs/0001/failed.json");
    EXPECT_NE(failed.at("message").get<std::string>().find("0.points.ply"), std::string::npos) << failed.dump();
    auto status = runCli("city status " + jobs);
    EXPECT_NE(status.output.find("job 1 (street-0001): failed"), std::string::npos) << status.output;
    // A merge now passes the failed building through with its reason, and keeps the others.
    auto merge = runCli("city merge " + jobs + " --out " + t.file("partial.city.json") + " --json");
    ASSERT_EQ(merge.exitCode, 0) << merge.output;
    EXPECT_EQ(statesOf(lastJson(merge)).at("street-0001"), "failed");

    // Repaired, a second run does exactly the one job left (the three done ones are skipped).
    fs::copy_file(saved, points, fs::copy_options::overwrite_existing);
    const auto before = fs::last_write_time(jobs + "/jobs/0000/result.json");
    run = runCli("city run " + jobs + " --no-progress --json");
    ASSERT_EQ(run.exitCode, 0) << run.output;
    EXPECT_EQ(lastJson(run), (nlohmann::json{{"done", 4}, {"failed", 0}, {"pending", 0}, {"running", 0}}));
    EXPECT_EQ(fs::last_write_time(jobs + "/jobs/0000/result.json"), before);
    EXPECT_FALSE(fs::exists(jobs + "/jobs/0001/failed.json"));
}

TEST_F(CityStreet, AJobKilledMidwayIsPendingAgainAndReruns) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    TempDir t;
    const std::string jobs = t.file("jobs");
    plan(jobs, "--buildings street-0002");
    // A running.json whose process is gone (the job was killed with SIGKILL) reads as interrupted.
    { std::ofstream(jobs + "/jobs/0000/running.json") << R"({"pid": 999999999, "host": ")" << [] {
            char b[256] = {};
            gethostname(b, sizeof b - 1);
            return std::string(b);
        }() << R"(", "started": 0})"; }
    auto status = runCli("city status " + jobs + " --json");
    EXPECT_EQ(lastJson(status), (nlohmann::json{{"done", 0}, {"failed", 0}, {"pending", 1}, {"running", 0}}));
    EXPECT_NE(status.output.find("interrupted"), std::string::npos) << status.output;
    const auto run = runCli("city run " + jobs + " --no-progress --json");
    EXPECT_EQ(lastJson(run).at("done"), 1) << run.output;
}

TEST_F(CityStreet, BadInputGivesClearMessages) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    TempDir t;
    // A job directory of another format version.
    const std::string jobs = t.file("jobs");
    plan(jobs, "--buildings street-0000");
    nlohmann::json m = readJson(jobs + "/manifest.json");
    m["version"] = 99;
    std::ofstream(jobs + "/manifest.json") << m.dump();
    auto r = runCli("city run " + jobs);
    EXPECT_EQ(r.exitCode, 5) << r.output;
    EXPECT_NE(r.output.find("format version 99"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("reads version 1"), std::string::npos) << r.output;
    // Not a job directory.
    r = runCli("city status " + t.file("nowhere"));
    EXPECT_EQ(r.exitCode, 3) << r.output;
    EXPECT_NE(r.output.find("not a job directory"), std::string::npos) << r.output;
    // An unknown building id.
    r = runCli("city plan " + street() + "/street.city.json --scans " + street() + "/scans --templates " + templatesOf(street()) + " --out " +
               t.file("j2") + " --buildings nosuch");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("nosuch"), std::string::npos) << r.output;
    // A corrupt tile among good ones is named in the output and the plan report; the buildings the
    // good tiles cover still get their jobs, and exit code 1 says an input was missing.
    fs::create_directories(t.file("badscans"));
    for (const auto& e : fs::directory_iterator(street() + "/scans")) fs::copy_file(e.path(), t.file("badscans") + "/" + e.path().filename().string());
    std::ofstream(t.file("badscans/tile.ply")) << "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nend_header\nxx";
    r = runCli("city plan " + street() + "/street.city.json --scans " + t.file("badscans") + " --templates " + templatesOf(street()) + " --out " +
               t.file("j3") + " --buildings street-0000");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("tile.ply"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("could not be read"), std::string::npos) << r.output;
    m = readJson(t.file("j3") + "/manifest.json");
    EXPECT_EQ(m["jobs"].size(), 1u) << m.dump();
    EXPECT_EQ(m["plan"]["tiles_unreadable"], 1) << m.dump();
    int reported = 0;
    for (const auto& tile : m["plan"]["tiles"])
        if (tile.contains("error")) {
            ++reported;
            EXPECT_NE(tile["error"].get<std::string>().find("tile.ply"), std::string::npos) << tile.dump();
        }
    EXPECT_EQ(reported, 1) << m.dump();
    // Only the corrupt tile: the building has no points, and its reason says why there may be none.
    fs::create_directories(t.file("onlybad"));
    fs::copy_file(t.file("badscans/tile.ply"), t.file("onlybad/tile.ply"));
    r = runCli("city plan " + street() + "/street.city.json --scans " + t.file("onlybad") + " --templates " + templatesOf(street()) + " --out " +
               t.file("j4") + " --buildings street-0000");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    m = readJson(t.file("j4") + "/manifest.json");
    ASSERT_EQ(m["skipped"].size(), 1u) << m.dump();
    EXPECT_NE(m["skipped"][0]["reason"].get<std::string>().find("could not be read"), std::string::npos) << m.dump();
}

TEST_F(CityStreet, ABuildingWithoutPointsAndATileOffTheModelAreReported) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    TempDir t;
    // Only the first tile: buildings beyond it have no points and pass through with the reason.
    const nlohmann::json summary = readJson(street() + "/street.json");
    const std::string firstTile = summary.at("tiles").at(0).at("file");
    // A tile 4 km away from the street overlaps no building: planned anyway, with a note.
    {
        std::ofstream far(t.file("far.xyz"));
        for (int i = 0; i < 100; ++i) far << 89000 + i * 0.1 << " " << 450000 << " " << 5 << "\n";
    }
    const std::string jobs = t.file("jobs");
    auto r = runCli("city plan " + street() + "/street.city.json --scans " + firstTile + "," + t.file("far.xyz") + " --templates " +
                    templatesOf(street()) + " --out " + jobs);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("far.xyz: no point within"), std::string::npos) << r.output;
    const nlohmann::json m = readJson(jobs + "/manifest.json");
    ASSERT_GE(m.at("skipped").size(), 1u);
    EXPECT_NE(m.at("skipped").at(0).at("reason").get<std::string>().find("scan point"), std::string::npos);
    r = runCli("city merge " + jobs + " --out " + t.file("m.city.json") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto states = statesOf(lastJson(r));
    EXPECT_EQ(states.size(), 4u);
    EXPECT_EQ(states.at(m.at("skipped").at(0).at("id").get<std::string>()), "passed");
}

// A 12-building street on a one-node Slurm cluster merges to the local runner's model.
TEST_F(CityStreet, SlurmJobArrayMergesToTheLocalRunnersModel) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    const bool required = std::getenv("FENESTRA_REQUIRE_SLURM") && std::string(std::getenv("FENESTRA_REQUIRE_SLURM")) == "1";
    if (std::system("command -v sbatch >/dev/null 2>&1 && command -v slurmctld >/dev/null 2>&1 && [ \"$(id -u)\" = 0 ]") != 0) {
        if (required) FAIL() << "Slurm is not installed or not root (scripts/packages.txt, scripts/slurm-cluster.sh)";
        GTEST_SKIP() << "Slurm not installed or not root";
    }
    TempDir t;
    const std::string cluster = t.file("slurm");
    const std::string script = kSource + "/scripts/slurm-cluster.sh";
    ASSERT_EQ(std::system((script + " start " + cluster + " > " + t.file("slurm-start.log") + " 2>&1").c_str()), 0)
        << std::ifstream(t.file("slurm-start.log")).rdbuf();
    ::setenv("SLURM_CONF", (cluster + "/slurm.conf").c_str(), 1);
    // A street of 12 buildings of its own (fewer points each: the cluster's scheduling is what is tested).
    const std::string street12 = t.file("street12");
    auto synth = runCli("synth --street 12 --points 20000 --seed 5 --out-dir " + street12);
    ASSERT_EQ(synth.exitCode, 0) << synth.output;
    const std::string local = t.file("local"), slurm = t.file("slurmjobs");
    for (const std::string& jobs : {local, slurm}) {
        const auto p = runCli("city plan " + street12 + "/street.city.json --scans " + street12 + "/scans --templates " + templatesOf(street12) +
                              " --min-points 500 --out " + jobs);
        ASSERT_EQ(p.exitCode, 0) << p.output;
        ASSERT_EQ(readJson(jobs + "/manifest.json").at("jobs").size(), 12u) << p.output;
    }
    auto r = runCli("city run " + local + " -j 2 --no-progress");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    r = runCli("city submit " + slurm + " --slurm --wait");
    const int stopped = std::system((script + " stop " + cluster + " >/dev/null 2>&1").c_str());
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(stopped, 0);
    EXPECT_NE(r.output.find("submitted Slurm job array"), std::string::npos) << r.output;
    r = runCli("city status " + slurm + " --json");
    EXPECT_EQ(lastJson(r), (nlohmann::json{{"done", 12}, {"failed", 0}, {"pending", 0}, {"running", 0}})) << r.output;
    ASSERT_EQ(runCli("city merge " + local + " --out " + t.file("local.city.json")).exitCode, 0);
    ASSERT_EQ(runCli("city merge " + slurm + " --out " + t.file("slurm.city.json")).exitCode, 0);
    const nlohmann::json a = readJson(t.file("local.city.json")), b = readJson(t.file("slurm.city.json"));
    ASSERT_EQ(a.at("CityObjects").size(), b.at("CityObjects").size());
    for (const auto& [id, o] : a.at("CityObjects").items()) EXPECT_EQ(o, b.at("CityObjects").at(id)) << id;
    EXPECT_EQ(a.at("vertices"), b.at("vertices"));
}

}  // namespace

namespace {

// Real tiles (../shared/data/citymodels; skipped when absent).
const std::string kCityModels = std::string(FENESTRA_SHARED_DATA) + "/citymodels";

// The NRW LoD2 tile has no scan: every one of its 83 buildings passes through, and the merged model
// is exactly what converting the input gives (same reader and writer, nothing added).
TEST(CityRealData, NrwTileWithoutScansPassesEveryBuildingThroughUnchanged) {
    const std::string nrw = kCityModels + "/citygml-de/nrw_LoD2_32_280_5657_1_NW.citygml2.gml";
    if (!fs::exists(nrw)) GTEST_SKIP() << "shared data absent: " << nrw;
    TempDir t;
    auto r = runCli("city plan " + nrw + " --templates " + kSource + "/assets/templates/sample_window.offc --out " + t.file("jobs"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json m = readJson(t.file("jobs/manifest.json"));
    EXPECT_EQ(m.at("jobs").size(), 0u);
    ASSERT_EQ(m.at("skipped").size(), 83u);
    EXPECT_EQ(m.at("skipped").at(0).at("reason"), "the plan was given no scan");
    r = runCli("city merge " + t.file("jobs") + " --out " + t.file("merged.city.json") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(lastJson(r).at("counts"), (nlohmann::json{{"passed", 83}}));
    ASSERT_EQ(runCli("convert " + nrw + " " + t.file("converted.city.json")).exitCode, 0);
    const nlohmann::json merged = readJson(t.file("merged.city.json")), converted = readJson(t.file("converted.city.json"));
    EXPECT_EQ(merged.at("CityObjects").size(), 133u);  // 83 Buildings + 50 BuildingParts
    EXPECT_EQ(merged, converted);
}

// The 3D BAG Delft tile with the AHN3 airborne crops: every job ends with a result — airborne points
// are sparse on façades, so most buildings pass through, each with its reason. Three of these jobs
// used to die with SIGSEGV or run past any time limit inside CGAL's Nef booleans (the coarse
// model's nearly planar faces were triangulated into a non-manifold soup; a rectified model that
// folds through itself went to Nef_polyhedron_3 unchecked): now no job fails or times out.
TEST(CityRealData, DelftTileWithAirborneLazFinishesAndGivesEveryBuildingAReason) {
    const std::string model = kCityModels + "/3dbag/3dbag_v210908_tile5908_delft_99bldg.v2.city.json";
    const std::string scans = kCityModels + "/pointclouds";
    if (!fs::exists(model) || !fs::exists(scans)) GTEST_SKIP() << "shared data absent: " << model;
    TempDir t;
    const std::string tpl = " --templates " + kSource + "/assets/templates/sample_window.offc";
    auto r = runCli("city plan " + model + " --scans " + scans + tpl + " --out " + t.file("jobs"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json m = readJson(t.file("jobs/manifest.json"));
    EXPECT_EQ(m.at("plan").at("points_read"), 848942);  // 640,510 + 208,432 AHN3 points
    EXPECT_EQ(m.at("jobs").size(), 15u);
    EXPECT_EQ(m.at("jobs").size() + m.at("skipped").size(), 99u);
    r = runCli("city run " + t.file("jobs") + " -j 2 --no-progress --json --job-timeout 60");
    EXPECT_EQ(lastJson(r), (nlohmann::json{{"done", 15}, {"failed", 0}, {"pending", 0}, {"running", 0}})) << r.output;
    r = runCli("city merge " + t.file("jobs") + " --out " + t.file("merged.city.json") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json report = lastJson(r);
    ASSERT_EQ(report.at("buildings").size(), 99u);
    int enhanced = 0;
    for (const auto& b : report.at("buildings")) {
        EXPECT_TRUE(b.at("state") == "enhanced" || b.at("state") == "passed") << b.dump();
        if (b.at("state") == "enhanced") ++enhanced;
        else EXPECT_FALSE(b.value("reason", std::string()).empty()) << b.dump();
    }
    EXPECT_GE(enhanced, 1);

    // The same crops as COPC: the plan gives every job the same points, reading part of the files.
    fs::create_directories(t.file("copc"));
    for (const char* crop : {"ahn3_delft_c37en1_crop", "ahn3_delft_c37en2_crop"})
        ASSERT_EQ(runCli("convert " + scans + "/" + crop + ".laz " + t.file("copc/") + crop + ".copc.laz").exitCode, 0);
    r = runCli("city plan " + model + " --scans " + t.file("copc") + tpl + " --out " + t.file("copc-jobs"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json c = readJson(t.file("copc-jobs/manifest.json"));
    ASSERT_EQ(c.at("jobs").size(), m.at("jobs").size());
    for (std::size_t j = 0; j < m.at("jobs").size(); ++j) {
        const auto& ba = m.at("jobs").at(j).at("buildings").at(0);
        const auto& bc = c.at("jobs").at(j).at("buildings").at(0);
        EXPECT_EQ(ba.at("id"), bc.at("id"));
        EXPECT_TRUE(pointSetOf(t.file("jobs/") + ba.at("points").get<std::string>()) == pointSetOf(t.file("copc-jobs/") + bc.at("points").get<std::string>()))
            << ba.at("id");
    }
    EXPECT_LT(c.at("plan").at("points_read").get<double>(), 0.6 * 848942);  // measured: 369,340
}

}  // namespace

namespace {

// A minimal LAS 1.2 file (format 0, `n` points at (x, y, z) + i·(0.1, 0, 0)) whose GeoTIFF key
// directory VLR names the projected CRS `epsg`, written byte by byte as the LAS 1.2 spec lays it out.
void writeLasWithCrs(const std::string& path, int epsg, double x, double y, double z, int n) {
    std::string h(227, '\0');
    auto put = [](std::string& s, std::size_t at, const void* v, std::size_t len) { std::memcpy(s.data() + at, v, len); };
    auto u8 = [&](std::string& s, std::size_t at, std::uint8_t v) { put(s, at, &v, 1); };
    auto u16 = [&](std::string& s, std::size_t at, std::uint16_t v) { put(s, at, &v, 2); };
    auto u32 = [&](std::string& s, std::size_t at, std::uint32_t v) { put(s, at, &v, 4); };
    auto f64 = [&](std::string& s, std::size_t at, double v) { put(s, at, &v, 8); };
    put(h, 0, "LASF", 4);
    u8(h, 24, 1);
    u8(h, 25, 2);
    u16(h, 94, 227);
    std::string vlr(54 + 16, '\0');
    put(vlr, 2, "LASF_Projection", 15);
    u16(vlr, 18, 34735);
    u16(vlr, 20, 16);
    const std::uint16_t keys[8] = {1, 1, 0, 1, 3072, 0, 1, static_cast<std::uint16_t>(epsg)};
    put(vlr, 54, keys, 16);
    u32(h, 96, static_cast<std::uint32_t>(227 + vlr.size()));
    u32(h, 100, 1);
    u8(h, 104, 0);
    u16(h, 105, 20);
    u32(h, 107, static_cast<std::uint32_t>(n));
    u32(h, 111, static_cast<std::uint32_t>(n));
    for (int k = 0; k < 3; ++k) f64(h, 131 + 8 * k, 0.001);
    f64(h, 155, x), f64(h, 163, y), f64(h, 171, z);
    f64(h, 179, x + 0.1 * n), f64(h, 187, x), f64(h, 195, y), f64(h, 203, y), f64(h, 211, z), f64(h, 219, z);
    std::string points(20 * static_cast<std::size_t>(n), '\0');
    for (int i = 0; i < n; ++i) u32(points, 20 * static_cast<std::size_t>(i), static_cast<std::uint32_t>(100 * i));  // X = 0.1 m · i
    std::ofstream(path, std::ios::binary) << h << vlr << points;
}

// A 16-building street scanned into one tile, converted to COPC (`convert x.laz x.copc.laz`): plan
// queries each building's buffered box from the octree instead of decoding the tile, and every
// building gets exactly the points the LAZ plan gives it; planning one building reads a small part
// of the file (measured here: 25 % of the bytes, 36 of 191 nodes).
TEST(CityCopc, CopcTilesGiveThePlanTheSamePointsReadingOnlyTheNodesItNeeds) {
    TempDir t;
    auto r = runCli("synth --street 16 --points 40000 --seed 5 --tile-size 1000 --out-dir " + t.file("street"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    fs::create_directories(t.file("copc"));
    r = runCli("convert " + t.file("street/scans/tile_000.laz") + " " + t.file("copc/tile_000.copc.laz"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::uintmax_t fileBytes = fs::file_size(t.file("copc/tile_000.copc.laz"));
    const std::string model = t.file("street/street.city.json"), tpl = " --templates " + templatesOf(t.file("street"));
    const nlohmann::json summary = readJson(t.file("street/street.json"));
    const std::string id = summary.at("buildings").at(7).at("id");
    const std::size_t scanned = summary.at("points");
    for (const std::string& selection : {std::string(), " --buildings " + id}) {
        const std::string lazJobs = t.file("laz" + std::to_string(selection.size())), copcJobs = t.file("copc" + std::to_string(selection.size()));
        r = runCli("city plan " + model + " --scans " + t.file("street/scans") + tpl + " --out " + lazJobs + selection);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        r = runCli("city plan " + model + " --scans " + t.file("copc") + tpl + " --out " + copcJobs + selection);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        const nlohmann::json a = readJson(lazJobs + "/manifest.json"), b = readJson(copcJobs + "/manifest.json");
        ASSERT_EQ(a.at("jobs").size(), selection.empty() ? 16u : 1u);
        ASSERT_EQ(b.at("jobs").size(), a.at("jobs").size());
        for (std::size_t j = 0; j < a.at("jobs").size(); ++j) {
            const auto& ba = a.at("jobs").at(j).at("buildings").at(0);
            const auto& bb = b.at("jobs").at(j).at("buildings").at(0);
            ASSERT_EQ(ba.at("id"), bb.at("id"));
            EXPECT_EQ(ba.at("point_count"), bb.at("point_count")) << ba.at("id");
            const auto pa = pointSetOf(lazJobs + "/" + ba.at("points").get<std::string>());
            const auto pb = pointSetOf(copcJobs + "/" + bb.at("points").get<std::string>());
            EXPECT_GT(pa.size(), 20000u);
            EXPECT_TRUE(pa == pb) << ba.at("id") << ": " << pa.size() << " LAZ points, " << pb.size() << " COPC points";
        }
        // What the COPC plan read: the header, the hierarchy and the chunks of the nodes it needed.
        const auto& copc = b.at("plan").at("tiles").at(0).at("copc");
        const auto read = copc.at("bytes_read").get<std::uint64_t>();
        EXPECT_EQ(copc.at("file_bytes").get<std::uint64_t>(), fileBytes);
        EXPECT_EQ(a.at("plan").at("points_read"), scanned);  // the LAZ plan decodes the whole tile
        std::cout << (selection.empty() ? "16 buildings" : "1 building") << ": COPC plan read " << read << " of " << fileBytes << " bytes, "
                  << copc.at("nodes_read") << " of " << copc.at("nodes") << " nodes, decoded " << b.at("plan").at("points_read") << " of "
                  << a.at("plan").at("points_read") << " points\n";
        if (!selection.empty()) {
            EXPECT_LT(read, fileBytes / 3) << "one building of sixteen needs a small part of the tile";
            EXPECT_LT(b.at("plan").at("points_read").get<double>(), a.at("plan").at("points_read").get<double>() / 3);
        }
    }
}

// A scan in another CRS than the model is refused naming both; --assume-crs overrides the check.
TEST_F(CityStreet, AScanInAnotherCrsIsRefusedNamingBoth) {
    ASSERT_EQ(s_synth.exitCode, 0) << s_synth.output;
    TempDir t;
    writeLasWithCrs(t.file("utm.las"), 25832, 85000.0, 445990.0, 5.0, 10);
    const std::string args = "city plan " + street() + "/street.city.json --scans " + t.file("utm.las") + " --templates " + templatesOf(street());
    auto r = runCli(args + " --out " + t.file("j1"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("EPSG:25832"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("7415"), std::string::npos) << r.output;  // the model names it as an OGC URL
    EXPECT_FALSE(fs::exists(t.file("j1/manifest.json")));
    // The same file naming the model's horizontal CRS (7415 = 28992 + NAP) is accepted.
    writeLasWithCrs(t.file("rd.las"), 28992, 85000.0, 445990.0, 5.0, 10);
    r = runCli("city plan " + street() + "/street.city.json --scans " + t.file("rd.las") + " --templates " + templatesOf(street()) + " --out " + t.file("j2"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    // Its points lie 10 m in front of the street (the buffer is 3 m): the header's bounds say so, and
    // the tile is not decoded at all.
    EXPECT_NE(r.output.find("rd.las: its header's bounds meet no selected building (within 3 m): not decoded"), std::string::npos) << r.output;
    r = runCli(args + " --assume-crs EPSG:28992 --out " + t.file("j3"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
}

}  // namespace
