// Crash safety of the studio's autosave (issue 15). The real studio (FENESTRA_STUDIO, under this
// suite's Xvfb, --autosave-seconds 0.05) opens a project of 10 101 shapes, replays a script, and
// its window loop autosaves the edited document to the recovery file; the process is killed with
// SIGKILL 0 … 2 × the measured autosave write time after the atomic writer's temporary file
// appears (inotify, tests/common/kill_harness.h). Runs alternate between two scripts, so each
// autosave replaces the recovery file the previous run left with a different state (and some runs
// start without one). After every kill, field by field (tests/common/document_compare.h):
// - a kill inside the write (the temporary file is left) leaves the previous recovery file intact
//   (or none, if there was none); a kill after it leaves exactly the new state;
// - a new Studio on the same state folder offers recovery (the start-up prompt) exactly when the
//   file exists, and recovers exactly what is on disk.
// An autosave written in place (not atomic) fails this test: its kills leave a truncated file.

#include "app/studio.h"

#include "algo/photo/facade_generator.h"
#include "common/big_project.h"
#include "common/document_compare.h"
#include "common/kill_harness.h"
#include "common/small_facade.h"
#include "common/temp_dir.h"
#include "io/image_io.h"
#include "model/atomic_file.h"
#include "model/project_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>

namespace fenestra {

/// What the studio's start-up shows: the recovery prompt (studio.h names this class its friend).
class StudioTestAccess {
public:
    static bool recoveryOffered(const Studio& s) { return s.m_recoveryPrompt; }
};

}  // namespace fenestra

using namespace fenestra;
using namespace fenestra::test;
namespace fs = std::filesystem;

namespace {

/// The document the studio holds after opening `project` and running `script`, computed in this
/// process through the same actions (no window, no autosave).
std::unique_ptr<Studio> editedInProcess(const std::string& project, const std::string& script, const std::string& scratchState) {
    StudioOptions o;
    o.enableAutosave = false;
    o.offerRecovery = false;
    o.stateDir = scratchState;
    auto st = std::make_unique<Studio>(o);
    EXPECT_TRUE(st->openFile(project));
    st->runScriptFile(script);
    return st;
}

}  // namespace

TEST(KillSafety, StudioKilledDuringAutosaveKeepsTheLastAutosaveAndOffersIt) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display (the suite runs under tests/app/run_under_xvfb.sh)";
    TempDir dir;
    const std::string image = dir.file("facade.png"), project = dir.file("big.fenestra"), state = dir.file("state");
    saveImage(image, generateFacade(smallFacadeParams()).image);
    writeBigProject(project, image);
    const std::string scripts[2] = {dir.file("a.txt"), dir.file("b.txt")};
    writeFileAtomically(scripts[0], "set 0 class=wall depth=-3\n");
    writeFileAtomically(scripts[1], "set 0 class=roof depth=-5\nsplit 0/0/0 dir=v at=2\n");
    const std::unique_ptr<Studio> expected[2] = {editedInProcess(project, scripts[0], dir.file("scratch")),
                                                 editedInProcess(project, scripts[1], dir.file("scratch"))};
    const Document* states[2] = {&expected[0]->session().document(), &expected[1]->session().document()};
    ASSERT_NE(firstDifference(*states[0], *states[1]), "");
    const CompareOptions cmp{.counters = false};
    auto argvFor = [&](int s) {
        return std::vector<std::string>{FENESTRA_STUDIO, project,   "--script",           scripts[s], "--size", "800x600",
                                        "--state-dir",   state,     "--autosave-seconds", "0.05",     "--no-recovery"};
    };
    const fs::path recovery = fs::path(state) / "recovery.fenestra";

    // Uninterrupted autosaves (the studio is killed once the temporary file was renamed): how long
    // the write takes, and that it writes state a (kept: runs that should replace an autosave but
    // find none start from this file).
    fs::create_directories(state);
    long writeUs = 1000;
    for (int s : {1, 0}) {
        fs::remove(recovery);
        const long us = microsecondsFromWriteToExit(argvFor(s), recovery, dir.file("studio.log"), 60);
        EXPECT_GT(us, 0) << "the autosave of state " << "ab"[s] << " did not go through a temporary file renamed over the recovery file";
        writeUs = std::max(writeUs, us);
        ASSERT_TRUE(fs::exists(recovery)) << "no autosave within 60 s: " << readFile(dir.file("studio.log"));
        ASSERT_EQ(firstDifference(*loadProject(recovery.string()), *states[s], cmp), "") << "uninterrupted autosave of state " << "ab"[s];
    }
    const std::string autosaveOfA = dir.file("autosave_a.fenestra");
    fs::copy_file(recovery, autosaveOfA);
    std::cout << "studio autosave: the recovery file's temporary file lives ~" << writeUs << " us\n";

    std::mt19937 rng(15);
    // The kills aim 0 … `aim` µs after the temporary file appeared. On a loaded machine this process
    // may wake later than aimed, so most kills land after the write: each kill that came too late
    // shrinks the range, each one inside grows it back (up to 2 × the measured write), so enough
    // kills land inside the write whatever the load (3 of 40 did with a fixed range at load 6).
    double aim = 2.0 * static_cast<double>(writeUs);
    int prev = 0;  // the state the recovery file holds before the next run (-1: none)
    int runs = 0, inside = 0, keptPrevious = 0, wroteNew = 0, absent = 0;
    // Under load a kill may land later in the write than aimed: keep going (bounded) until enough
    // kills landed inside it.
    for (int i = 0; i < 40 && (runs < killBudget(16) || inside < killBudget(6) || wroteNew < killBudget(3)); ++i) {
        if (i % 4 == 3) {
            fs::remove(recovery);  // every fourth run is the session's first autosave
            prev = -1;
        } else if (prev < 0) {
            fs::copy_file(autosaveOfA, recovery);
            prev = 0;
        }
        const int next = prev == 0 ? 1 : 0;
        const long delay = static_cast<long>(rng() % static_cast<unsigned>(std::max(1.0, aim)));
        const KillResult r = runAndKill(argvFor(next), recovery, delay, 0, dir.file("studio.log"), 60);
        ASSERT_FALSE(r.exitedFirst) << "the studio ended before the kill: " << readFile(dir.file("studio.log"));
        ASSERT_TRUE(r.sawWrite) << "run " << i << ": no autosave within 60 s: " << readFile(dir.file("studio.log"));
        ++runs;
        const bool killedInside = !atomicTempFiles(recovery).empty();
        inside += killedInside;
        aim = killedInside ? std::min(2.0 * static_cast<double>(writeUs), aim * 1.25) : std::max(1.0, aim * 0.7);
        const int want = killedInside ? prev : next;  // what the recovery file must hold now
        const std::string at = "run " + std::to_string(i) + " (" + (killedInside ? "inside" : "after") + " the write, " +
                               std::to_string(delay) + " us after it began): ";
        if (want < 0) {
            EXPECT_FALSE(fs::exists(recovery)) << at << "a recovery file appeared without a completed autosave";
            ++absent;
        } else {
            ASSERT_TRUE(fs::exists(recovery)) << at << "the recovery file is gone";
            std::unique_ptr<Document> onDisk;
            try {
                onDisk = loadProject(recovery.string());
            } catch (const std::exception& e) {
                FAIL() << at << "the recovery file does not load: " << e.what();
            }
            ASSERT_EQ(firstDifference(*onDisk, *states[want], cmp), "") << at << "the recovery file is not state " << "ab"[want];
            (killedInside ? keptPrevious : wroteNew)++;
        }
        EXPECT_FALSE(r.sawInPlaceWrite) << at << "autosave modified the recovery file in place";
        // The next start of the studio offers the file, and recovering gives exactly it.
        StudioOptions o;
        o.stateDir = state;
        o.enableAutosave = false;
        Studio again(o);
        EXPECT_EQ(StudioTestAccess::recoveryOffered(again), want >= 0) << at << "recovery offer";
        if (want >= 0) {
            ASSERT_TRUE(again.recoverLastSession()) << at << again.logEntries().back().text;
            EXPECT_EQ(firstDifference(again.session().document(), *states[want], cmp), "") << at << "recovered document";
        }
        for (const std::string& tmp : atomicTempFiles(recovery)) fs::remove(tmp);
        prev = want;
    }
    std::cout << "studio autosave: " << runs << " kills, " << inside << " inside the write; recovery file afterwards: " << keptPrevious
              << " the previous autosave, " << wroteNew << " the new one, " << absent << " none (killed in the first autosave)\n";
    EXPECT_GE(runs, killBudget(16));
    EXPECT_GE(inside, killBudget(4)) << "too few kills landed inside the autosave to say anything about it";
    EXPECT_GE(wroteNew, killBudget(3));
}
