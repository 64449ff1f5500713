#pragma once
// The real studio window for xdotool tests (tests/app): started in the background under the test's
// Xvfb, waited for until X shows it.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

namespace fenestra::test {

/// Runs `studio args` in `dir` in the background, stdout and stderr into `log` (args are pasted into
/// a shell line: quote paths), and waits until a window named Fenestra is visible and 1.5 s more for
/// its first frames. Returns the process id, or "" when it did not start or no window came.
inline std::string launchStudioWindow(const std::string& studio, const std::filesystem::path& dir, const std::string& args,
                                      const std::filesystem::path& log) {
    const std::string launch = "cd '" + dir.string() + "' && '" + studio + "' " + args + " > '" + log.string() + "' 2>&1 & echo $!";
    FILE* p = popen(launch.c_str(), "r");
    if (!p) return "";
    char pid[32] = {0};
    const bool ok = fgets(pid, sizeof pid, p) != nullptr;
    pclose(p);
    if (!ok || std::system("xdotool search --sync --onlyvisible --name Fenestra > /dev/null") != 0) return "";
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    std::string id(pid);
    while (!id.empty() && (id.back() == '\n' || id.back() == '\r')) id.pop_back();
    return id;
}

}  // namespace fenestra::test
