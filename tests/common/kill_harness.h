#pragma once
// Crash safety by killing real processes (issue 15): start a program, SIGKILL it at a chosen
// moment — a delay after launch, or a delay after the atomic writer (model/atomic_file.h) created
// its temporary file for a given target, which inotify reports the instant it happens — and let
// the caller check what is on disk. A writer that modifies the target itself (an in-place,
// non-atomic write) also starts the clock, so such a write is killed midway and the caller's check
// of the file sees it. POSIX/Linux only, like the rest of the test suite.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace fenestra::test {

/// `full` scaled by FENESTRA_KILL_SHARE (a fraction in (0, 1], default 1; anything else counts as
/// 1), at least 1. The kill tests size their kill counts and the minimum counts they assert with
/// it; the bounds on their attempts stay whole, since under load many attempts land no kill where
/// it was aimed (a quarter of 64 once gave 16 kills after the write and none inside it). The sanitized stage (scripts/sanitize.sh) runs a quarter: no sanitizer can report from a
/// process killed with SIGKILL, so more kills there only repeat the Release suite's full check,
/// at ~3 s per kill under ASan, while the recovery paths still run instrumented.
inline int killBudget(int full) {
    const char* env = std::getenv("FENESTRA_KILL_SHARE");
    double share = env ? std::atof(env) : 1.0;
    if (!(share > 0.0 && share <= 1.0)) share = 1.0;
    return std::max(1, static_cast<int>(std::ceil(full * share)));
}

/// Starts `argv[0]` with `argv`, stdout/stderr to `logPath`. Returns the pid (-1 on failure).
inline pid_t spawnProcess(const std::vector<std::string>& argv, const std::string& logPath) {
    const pid_t pid = ::fork();
    if (pid != 0) return pid;
    const int fd = ::open(logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
}

/// Leftover temporary files of the atomic writer for `target` (".~NAME.….tmp" beside it).
inline std::vector<std::string> atomicTempFiles(const std::filesystem::path& target) {
    std::vector<std::string> found;
    const std::string prefix = ".~" + target.filename().string() + ".";
    for (const auto& e : std::filesystem::directory_iterator(target.parent_path()))
        if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path().string());
    return found;
}

struct KillResult {
    bool exitedFirst = false;   // the process ended on its own before the kill
    bool sawWrite = false;      // the writer's temporary file for the target appeared (or the target was modified)
    bool sawInPlaceWrite = false;  // the target itself was modified: a write that is not atomic
    double writeSeenSeconds = -1;  // when, after launch
};

/// Runs `argv` to its end; returns the life in microseconds of the atomic writer's temporary file
/// for `target`, from its creation to its rename over the target (-1 if none was seen). With
/// `killAtRenameSeconds` > 0 (a program that does not end by itself, like the studio) the process is
/// killed right after that first rename, or after that many seconds without one.
inline long microsecondsFromWriteToExit(const std::vector<std::string>& argv, const std::filesystem::path& target,
                                        const std::string& logPath, double killAtRenameSeconds = 0);

/// Runs `argv`; if `afterWriteStartUs` >= 0, kills `afterWriteStartUs` microseconds after the
/// atomic writer created its temporary file for `target` or the target was modified in place (or
/// at `timeoutSeconds` if neither happens); else kills `afterLaunchUs` after launch. Waits for the
/// process to end.
inline KillResult runAndKill(const std::vector<std::string>& argv, const std::filesystem::path& target, long afterWriteStartUs,
                             long afterLaunchUs, const std::string& logPath, double timeoutSeconds = 60) {
    using Clock = std::chrono::steady_clock;
    KillResult r;
    const int in = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (in >= 0) ::inotify_add_watch(in, target.parent_path().c_str(), IN_CREATE | IN_MODIFY);
    const std::string prefix = ".~" + target.filename().string() + ".";
    const auto start = Clock::now();
    const pid_t pid = spawnProcess(argv, logPath);
    auto elapsedUs = [&] { return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start).count(); };
    auto exited = [&] {
        int status = 0;
        return ::waitpid(pid, &status, WNOHANG) == pid;
    };
    if (afterWriteStartUs >= 0) {
        alignas(inotify_event) char buf[4096];
        while (!r.sawWrite && elapsedUs() < static_cast<long>(timeoutSeconds * 1e6)) {
            pollfd p{in, POLLIN, 0};
            if (::poll(&p, 1, 5) > 0) {
                const ssize_t n = ::read(in, buf, sizeof buf);
                for (ssize_t off = 0; off < n;) {
                    const auto* ev = reinterpret_cast<const inotify_event*>(buf + off);
                    if (ev->len && (ev->mask & IN_CREATE) && std::string(ev->name).rfind(prefix, 0) == 0) r.sawWrite = true;
                    if (ev->len && (ev->mask & IN_MODIFY) && ev->name == target.filename().string()) r.sawWrite = r.sawInPlaceWrite = true;
                    off += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
                }
            } else if (exited()) {
                r.exitedFirst = true;
                break;
            }
        }
        r.writeSeenSeconds = static_cast<double>(elapsedUs()) * 1e-6;
        const long until = elapsedUs() + afterWriteStartUs;
        while (r.sawWrite && !r.exitedFirst && elapsedUs() < until) {
            if (exited()) r.exitedFirst = true;
            else std::this_thread::sleep_for(std::chrono::microseconds(50));
        }
    } else {
        while (elapsedUs() < afterLaunchUs) {
            if (exited()) {
                r.exitedFirst = true;
                break;
            }
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
    }
    if (!r.exitedFirst) {
        ::kill(pid, SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        r.exitedFirst = WIFEXITED(status);  // finished just before the signal
    }
    if (in >= 0) ::close(in);
    return r;
}

inline long microsecondsFromWriteToExit(const std::vector<std::string>& argv, const std::filesystem::path& target,
                                        const std::string& logPath, double killAtRenameSeconds) {
    // The window is the temporary file's life: created (IN_CREATE) until renamed over the target
    // (IN_MOVED_FROM), both seen by inotify as they happen.
    using Clock = std::chrono::steady_clock;
    const int in = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    ::inotify_add_watch(in, target.parent_path().c_str(), IN_CREATE | IN_MOVED_FROM);
    const std::string prefix = ".~" + target.filename().string() + ".";
    const auto start = Clock::now();
    const pid_t pid = spawnProcess(argv, logPath);
    Clock::time_point created{}, renamed{};
    bool seenCreate = false, seenRename = false, done = false;
    alignas(inotify_event) char buf[4096];
    while (!seenRename && !done) {
        pollfd p{in, POLLIN, 0};
        if (::poll(&p, 1, 2) > 0) {
            const ssize_t n = ::read(in, buf, sizeof buf);
            const auto now = Clock::now();
            for (ssize_t off = 0; off < n;) {
                const auto* ev = reinterpret_cast<const inotify_event*>(buf + off);
                if (ev->len && std::string(ev->name).rfind(prefix, 0) == 0) {
                    if ((ev->mask & IN_CREATE) && !seenCreate) seenCreate = true, created = now;
                    if ((ev->mask & IN_MOVED_FROM) && seenCreate) seenRename = true, renamed = now;
                }
                off += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
            }
        } else {
            int status = 0;
            done = ::waitpid(pid, &status, WNOHANG) == pid;
            if (!done && killAtRenameSeconds > 0 && std::chrono::duration<double>(Clock::now() - start).count() > killAtRenameSeconds) break;
        }
    }
    if (!done && killAtRenameSeconds > 0) ::kill(pid, SIGKILL);
    if (!done) {
        int status = 0;
        ::waitpid(pid, &status, 0);
    }
    ::close(in);
    if (!seenRename) return -1;
    return std::chrono::duration_cast<std::chrono::microseconds>(renamed - created).count();
}

}  // namespace fenestra::test
