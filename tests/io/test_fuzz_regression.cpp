// Every input a fuzzer once failed on (fuzz/regression/<format>/) and every seed of the corpus
// (fuzz/corpus/<format>/) goes through the same reader as its fuzz_<format> target (issue 15,
// docs/reliability.md). A regression input may be refused, but only with a fenestra::Error; a seed
// is a valid file written by Fenestra's own writers and must read. Under FENESTRA_SANITIZE the same
// test catches a leak or an out-of-bounds access the fix was meant to remove.

#include "io/city_model_io.h"
#include "io/laz/copc.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/point_cloud_io.h"
#include "model/actions/script.h"
#include "model/atomic_file.h"
#include "model/error.h"
#include "model/project_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>

#include <unistd.h>

using namespace fenestra;
namespace fs = std::filesystem;

namespace {

const fs::path kFuzz = fs::path(FENESTRA_SOURCE_DIR) / "fuzz";

/// The reader each fuzz target calls, by format folder.
const std::map<std::string, std::function<void(const std::string&)>>& readers() {
    static const std::map<std::string, std::function<void(const std::string&)>> r = {
        {"ply", [](const std::string& p) { (void)readPointCloud(p); }},
        {"las", [](const std::string& p) { (void)readPointCloud(p); }},
        {"laz",
         [](const std::string& p) {
             (void)readPointCloud(p);
             if (laz::CopcReader::isCopc(p)) {
                 laz::CopcReader c(p);
                 (void)c.toCloud(c.query(c.rootCube(), 3));
             }
         }},
        {"pcd", [](const std::string& p) { (void)readPointCloud(p); }},
        {"xyz", [](const std::string& p) { (void)readPointCloud(p); }},
        {"obj", [](const std::string& p) { (void)readMesh(p); }},
        {"off", [](const std::string& p) { (void)readMesh(p); }},
        {"citygml", [](const std::string& p) { (void)readMesh(p); }},
        {"cityjson", [](const std::string& p) { (void)readMesh(p); }},
        {"citymodel", [](const std::string& p) { (void)readCityModel(p); }},
        {"offc", [](const std::string& p) { (void)readCodedMesh(p); }},
        {"project", [](const std::string& p) { (void)loadProject(p); }},
        {"script", [](const std::string& p) { (void)parseScript(readFile(p), p, fs::path(p).parent_path().string()); }},
    };
    return r;
}

/// A copy of a regression input named as its fuzz target names its input (the reader is chosen by
/// extension; libFuzzer's artifacts have none). Seeds keep their own names (cloud.csv is read as CSV).
std::string asFuzzInput(const fs::path& file, const std::string& format, const fs::path& dir) {
    static const std::map<std::string, std::string> ext = {{"ply", ".ply"}, {"las", ".las"}, {"laz", ".laz"}, {"pcd", ".pcd"},
                                                           {"xyz", ".xyz"}, {"obj", ".obj"}, {"off", ".off"}, {"citygml", ".gml"},
                                                           {"cityjson", ".city.json"}, {"citymodel", ".gml"}, {"offc", ".offc"}, {"project", ".fenestra"},
                                                           {"script", ".txt"}};
    const fs::path out = dir / (file.filename().string() + ext.at(format));
    fs::copy_file(file, out, fs::copy_options::overwrite_existing);
    return out.string();
}

struct TempFolder {
    fs::path path = fs::temp_directory_path() / ("fenestra_fuzz_regression_" + std::to_string(::getpid()));
    TempFolder() { fs::create_directories(path); }
    ~TempFolder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

}  // namespace

TEST(FuzzRegression, EveryOnceFailingInputIsRefusedCleanly) {
    TempFolder tmp;
    int replayed = 0;
    if (!fs::exists(kFuzz / "regression")) GTEST_SKIP() << "no regression inputs yet";
    for (const auto& dir : fs::directory_iterator(kFuzz / "regression")) {
        const std::string format = dir.path().filename().string();
        if (!readers().count(format)) continue;  // image: replayed by the algo suite's reader
        for (const auto& f : fs::directory_iterator(dir.path())) {
            const std::string path = asFuzzInput(f.path(), format, tmp.path);
            try {
                readers().at(format)(path);
            } catch (const Error&) {
            } catch (const std::exception& e) {
                ADD_FAILURE() << f.path() << ": not a fenestra::Error: " << e.what();
            }
            ++replayed;
        }
    }
    EXPECT_GE(replayed, 1);
}

TEST(FuzzRegression, EverySeedIsAValidFileItsReaderReads) {
    int seeds = 0;
    for (const auto& [format, read] : readers()) {
        const fs::path dir = kFuzz / "corpus" / format;
        if (!fs::exists(dir)) continue;
        for (const auto& f : fs::directory_iterator(dir)) {
            EXPECT_NO_THROW(read(f.path().string())) << f.path();
            ++seeds;
        }
    }
    EXPECT_GE(seeds, 20);
}
