// Crash safety (issue 15): `fenestra-cli run`, `convert` and `export` are killed with SIGKILL at many
// moments — most of them inside the atomic write of their output (inotify reports the writer's
// temporary file the instant it is created, the kill follows 0 … 1.5× the measured write time
// later), the others anywhere in the run. After every kill the project on disk must load and equal
// the state before or after the run (tests/common/document_compare.h, not the serialiser), and every
// output must be absent or byte-identical to the output of an uninterrupted run.

#include "cli_runner.h"
#include "common/big_project.h"
#include "common/document_compare.h"
#include "common/kill_harness.h"
#include "common/temp_dir.h"

#include "model/atomic_file.h"
#include "model/project_file.h"
#include "model/session.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

using namespace fenestra;
using namespace fenestra::test;
namespace fs = std::filesystem;

namespace {

struct Tally {
    int kills = 0, insideWrite = 0, old = 0, fresh = 0, absent = 0;
    std::string str() const {
        return std::to_string(kills) + " kills, " + std::to_string(insideWrite) + " inside the write (temporary file left), outcome: " +
               std::to_string(old) + " previous, " + std::to_string(fresh) + " new, " + std::to_string(absent) + " absent";
    }
};

/// Microseconds the writer's temporary file lives (creation to rename) in an uninterrupted run.
long measureWriteUs(const std::vector<std::string>& argv, const fs::path& target, const std::string& log) {
    const long us = microsecondsFromWriteToExit(argv, target, log);
    EXPECT_GT(us, 0) << "no atomic write of " << target << " seen";
    return std::max(1000L, us);
}

}  // namespace

TEST(KillSafety, RunKilledAnywhereLeavesTheProjectBeforeOrAfter) {
    TempDir dir;
    const std::string original = dir.file("original.fenestra"), project = dir.file("p.fenestra"), script = dir.file("edit.txt");
    writeBigProject(original, dir.file("facade.png"));
    writeFileAtomically(script, "set 0 class=wall depth=-3\nsplit 0/0/0 dir=v at=2\n");
    const std::unique_ptr<Document> before = loadProject(original);
    // The state after: an uninterrupted run on a copy.
    fs::copy_file(original, project);
    const auto done = runCli("run " + project + " " + script);
    ASSERT_EQ(done.exitCode, 0) << done.output;
    const std::unique_ptr<Document> after = loadProject(project);
    ASSERT_NE(firstDifference(*before, *after), "");
    const std::vector<std::string> argv = {FENESTRA_CLI, "run", project, script};

    fs::copy_file(original, project, fs::copy_options::overwrite_existing);
    const long writeUs = measureWriteUs(argv, project, dir.file("log.txt"));
    std::cout << "run: the save's temporary file lives ~" << writeUs << " us\n";

    std::mt19937 rng(15);
    Tally t;
    const int aimed = killBudget(30), anywhere = killBudget(10);
    int aimedRuns = 0, anywhereRuns = 0;
    while (anywhereRuns < anywhere) {
        // Aimed at the save: the first `aimed` runs, and more (up to 40) until enough kills landed
        // inside it, since a loaded machine may wake this process after the write. Then anywhere.
        const bool inWrite = aimedRuns < aimed || (t.insideWrite < killBudget(5) && aimedRuns < 40);
        const int i = aimedRuns + anywhereRuns;
        (inWrite ? aimedRuns : anywhereRuns)++;
        fs::copy_file(original, project, fs::copy_options::overwrite_existing);
        const long delay = static_cast<long>(rng() % static_cast<unsigned>(inWrite ? writeUs * 3 / 2 : 400'000));
        const KillResult r = runAndKill(argv, project, inWrite ? delay : -1, delay, dir.file("log.txt"));
        if (r.exitedFirst) continue;
        ASSERT_FALSE(r.sawInPlaceWrite) << "run modified " << project << " in place instead of renaming a complete file over it";
        ++t.kills;
        if (!atomicTempFiles(project).empty()) ++t.insideWrite;
        std::unique_ptr<Document> onDisk;
        ASSERT_NO_THROW(onDisk = loadProject(project)) << "kill " << i << " after " << delay << " us left an unreadable project";
        const std::string toBefore = firstDifference(*onDisk, *before), toAfter = firstDifference(*onDisk, *after);
        ASSERT_TRUE(toBefore.empty() || toAfter.empty()) << "kill " << i << ": neither before (" << toBefore << ") nor after (" << toAfter << ")";
        (toBefore.empty() ? t.old : t.fresh)++;
        for (const std::string& tmp : atomicTempFiles(project)) fs::remove(tmp);
    }
    std::cout << "run: " << t.str() << "\n";
    EXPECT_GE(t.kills, killBudget(25));
    EXPECT_GE(t.insideWrite, killBudget(5)) << "too few kills landed inside the save to say anything about it";
}

TEST(KillSafety, ConvertAndExportOutputsAreCompleteOrAbsent) {
    TempDir dir;
    // A 150 000-point text cloud (convert reads it, then writes a PLY of ~1.8 MB).
    std::string xyz;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 20.0);
    for (int i = 0; i < 150000; ++i) xyz += std::to_string(u(rng)) + " " + std::to_string(u(rng)) + " " + std::to_string(u(rng) * 0.1) + "\n";
    writeFileAtomically(dir.file("cloud.xyz"), xyz);
    const auto sample = runCli("make-sample " + dir.file("facade.png"));
    ASSERT_EQ(sample.exitCode, 0) << sample.output;
    writeBigProject(dir.file("p.fenestra"), dir.file("facade.png"));

    struct Writer {
        std::string name;
        std::vector<std::string> argv;
        std::vector<std::string> outputs;  // the first is the one whose write the kill aims at
    };
    const std::vector<Writer> writers = {
        {"convert", {FENESTRA_CLI, "convert", dir.file("cloud.xyz"), dir.file("out/cloud.ply")}, {dir.file("out/cloud.ply")}},
        {"export --obj", {FENESTRA_CLI, "export", dir.file("p.fenestra"), "--obj", dir.file("out/model.obj")}, {dir.file("out/model.obj"), dir.file("out/model.mtl")}},
        {"export --labels", {FENESTRA_CLI, "export", dir.file("p.fenestra"), "--labels", dir.file("out/labels.png")}, {dir.file("out/labels.png")}},
    };
    for (const Writer& w : writers) {
        fs::remove_all(dir.file("out"));
        fs::create_directories(dir.file("out"));
        // Reference outputs of an uninterrupted run (the kill harness only waits for it).
        const long writeUs = measureWriteUs(w.argv, w.outputs[0], dir.file("log.txt"));
        std::vector<std::string> reference;
        for (const std::string& o : w.outputs) {
            ASSERT_TRUE(fs::exists(o)) << w.name << " wrote no " << o;
            reference.push_back(readFile(o));
        }
        Tally t;
        // Under load (ctest -j, CI) a process may finish before its kill lands: keep killing, within a
        // bound, until enough kills landed, so the counts below do not depend on the machine's load.
        for (int i = 0; i < 64 && (t.kills < killBudget(12) || t.insideWrite < killBudget(6)); ++i) {
            fs::remove_all(dir.file("out"));
            fs::create_directories(dir.file("out"));
            const long delay = static_cast<long>(rng() % static_cast<unsigned>(writeUs * 3 / 2));
            const KillResult r = runAndKill(w.argv, w.outputs[0], delay, 0, dir.file("log.txt"));
            if (r.exitedFirst) continue;
            ASSERT_FALSE(r.sawInPlaceWrite) << w.name << " wrote " << w.outputs[0] << " in place";
            ++t.kills;
            if (!atomicTempFiles(w.outputs[0]).empty()) ++t.insideWrite;
            for (std::size_t k = 0; k < w.outputs.size(); ++k) {
                if (!fs::exists(w.outputs[k])) {
                    ++t.absent;
                    continue;
                }
                ASSERT_EQ(readFile(w.outputs[k]), reference[k]) << w.name << ": kill " << i << " after " << delay << " us left a partial " << w.outputs[k];
                ++t.fresh;
            }
        }
        std::cout << w.name << ": write ~" << writeUs << " us; " << t.str() << "\n";
        EXPECT_GE(t.kills, killBudget(6)) << w.name;
        EXPECT_GE(t.insideWrite, killBudget(3)) << w.name << ": too few kills inside the write";
    }
}

// enhance's outputs (the detailed model, here as CityJSON, and its JSON report) are complete or
// absent after a SIGKILL at any moment of their writing, and a complete one equals an uninterrupted
// run's byte for byte (the bundled sample scan and its coarse model).
TEST(KillSafety, EnhanceOutputsAreCompleteOrAbsent) {
    TempDir dir;
    const std::string src = FENESTRA_SOURCE_DIR;
    std::ofstream(dir.file("window.offc")) << "OFFC\n4 1 4\n0 0 0\n1.4 0 0\n1.4 1.8 0\n0 1.8 0\n4 0 1 2 3 \"{-(0.25/0)$}\"\n";
    const std::vector<std::string> argv = {FENESTRA_CLI, "enhance", "--scan", src + "/assets/scans/scan.ply", "--mesh", src + "/assets/scans/coarse.obj",
                                           "--templates", dir.file("window.offc"), "--out", dir.file("out/detailed.city.json")};
    const std::string out = dir.file("out/detailed.city.json");
    fs::create_directories(dir.file("out"));
    const long writeUs = measureWriteUs(argv, out, dir.file("log.txt"));
    ASSERT_TRUE(fs::exists(out));
    const std::string reference = readFile(out);
    ASSERT_NE(reference.find("\"Window\""), std::string::npos) << "the detailed model has Window surfaces";
    std::mt19937 rng(11);
    Tally t;
    for (int i = 0; i < 40 && (t.kills < killBudget(8) || t.insideWrite < killBudget(4)); ++i) {
        fs::remove_all(dir.file("out"));
        fs::create_directories(dir.file("out"));
        const long delay = static_cast<long>(rng() % static_cast<unsigned>(writeUs * 3 / 2 + 1));
        const KillResult r = runAndKill(argv, out, delay, 0, dir.file("log.txt"));
        if (r.exitedFirst) continue;
        ASSERT_FALSE(r.sawInPlaceWrite) << "enhance wrote " << out << " in place";
        ++t.kills;
        if (!atomicTempFiles(out).empty()) ++t.insideWrite;
        if (!fs::exists(out)) {
            ++t.absent;
            continue;
        }
        ASSERT_EQ(readFile(out), reference) << "kill " << i << " after " << delay << " us left a partial " << out;
        ++t.fresh;
    }
    std::cout << "enhance: write ~" << writeUs << " us; " << t.str() << "\n";
    EXPECT_GE(t.kills, killBudget(4));
    EXPECT_GE(t.insideWrite, killBudget(2)) << "too few kills inside the write";
}
