// Whole-process time of Fenestra's front ends (issue 10, part 3): fork + exec + exit, measured from
// here, median and minimum of N runs, each beside two baselines measured in the same run:
//   empty   — a C++ program linking only libstdc++ (bench/startup_empty.cpp),
//   decode  — a process that only decodes the same image with io/image_io.h (startup_decode.cpp).
// Targets: start <= 10 ms for commands that need no heavy library; autosplit of a 500 x 600
// region <= 20 ms whole process and <= 5 ms inside (its --json "ms.total").
// "cpu med" is the child's user + system time: on a loaded machine the wall clock includes waiting
// for the CPU, the CPU time does not. Run on one core: taskset -c 0 build/bench/bench_startup [runs]

#include "io/image_io.h"

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Timing {
    double median = 0, min = 0;  ///< wall clock
    double cpu = 0;              ///< median user + system time of the child (less sensitive to other load)
};

/// Runs argv `runs` times (output to /dev/null) and returns wall-clock times in ms.
Timing timeProcess(const std::vector<std::string>& argv, int runs) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    std::vector<double> ms, cpu;
    for (int i = 0; i < runs + 2; ++i) {  // two warm-up runs fill the page cache
        const auto t0 = std::chrono::steady_clock::now();
        pid_t pid = 0;
        if (posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ) != 0) {
            std::fprintf(stderr, "cannot run %s\n", args[0]);
            std::exit(1);
        }
        int status = 0;
        rusage usage{};
        wait4(pid, &status, 0, &usage);
        const double t = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            std::fprintf(stderr, "%s exited with status %d\n", args[0], status);
            std::exit(1);
        }
        if (i >= 2) {
            ms.push_back(t);
            cpu.push_back((usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) * 1e3 + (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-3);
        }
    }
    posix_spawn_file_actions_destroy(&actions);
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    return {ms[ms.size() / 2], ms.front(), cpu[cpu.size() / 2]};
}

std::string output(const std::string& cmd) {
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return out;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    pclose(p);
    return out;
}

double insideMs(const std::string& cli, const std::string& image, int runs) {
    std::vector<double> v;
    for (int i = 0; i < runs; ++i) {
        std::string out = output(cli + " autosplit " + image + " --dir h --json 2>/dev/null");
        while (!out.empty() && out.back() == '\n') out.pop_back();
        const auto nl = out.rfind('\n');
        const auto j = nlohmann::json::parse(nl == std::string::npos ? out : out.substr(nl + 1));
        v.push_back(j["ms"]["total"].get<double>());
    }
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

fenestra::ImageRgb8 crop(const fenestra::ImageRgb8& in, int w, int h) {
    fenestra::ImageRgb8 out(std::min(w, in.width), std::min(h, in.height));
    for (int y = 0; y < out.height; ++y)
        std::copy_n(in.at(0, y), 3 * out.width, out.at(0, y));
    return out;
}

void row(const char* what, const Timing& t, const char* target) {
    std::printf("  %-58s %8.2f %8.2f %8.2f   %s\n", what, t.median, t.min, t.cpu, target);
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::max(3, std::atoi(argv[1])) : 21;
    const std::string cli = FENESTRA_CLI, studio = FENESTRA_STUDIO, empty = FENESTRA_STARTUP_EMPTY, decode = FENESTRA_STARTUP_DECODE;
    const fs::path dir = fs::temp_directory_path() / ("fenestra_bench_startup_" + std::to_string(getpid()));
    fs::create_directories(dir);
    // Inputs: a small PLY, the procedural façade cropped to 500 x 600 (PNG), and when the shared
    // data is there a CMP photo cropped the same way (JPEG, as the photos come).
    const std::string ply = (dir / "small.ply").string();
    {
        FILE* f = std::fopen(ply.c_str(), "wb");
        std::fputs("ply\nformat binary_little_endian 1.0\nelement vertex 900\nproperty float x\nproperty float y\nproperty float z\nend_header\n", f);
        for (int i = 0; i < 900; ++i) {
            const float p[3] = {float(i % 30) * 0.1f, float(i / 30) * 0.1f, 0.0f};
            std::fwrite(p, sizeof p, 1, f);
        }
        std::fclose(f);
    }
    const std::string full = (dir / "facade.png").string();
    if (std::system((cli + " make-sample " + full + " > /dev/null").c_str()) != 0) return 1;
    const std::string region = (dir / "region_500x600.png").string();
    fenestra::saveImage(region, crop(fenestra::loadImage(full), 500, 600));
    std::string cmpRegion;
    const std::string cmp = std::string(FENESTRA_SHARED_DATA) + "/cmp/cmp_b0001.jpg";
    if (fs::exists(cmp)) {
        cmpRegion = (dir / "cmp_b0001_500x600.jpg").string();
        fenestra::saveImage(cmpRegion, crop(fenestra::loadImage(cmp), 500, 600));
    }

    std::printf("whole-process time, %d runs each (ms)                           median      min  cpu med   target\n", runs);
    const Timing base = timeProcess({empty}, runs);
    row("baseline: empty C++ program", base, "");
    // FENESTRA_BENCH_BEFORE_CLI / _STUDIO: older binaries (e.g. copies from before a change),
    // timed in the same run for a before/after comparison.
    const char* beforeCli = std::getenv("FENESTRA_BENCH_BEFORE_CLI");
    const char* beforeStudio = std::getenv("FENESTRA_BENCH_BEFORE_STUDIO");
    if (beforeCli) row("before: fenestra-cli --help", timeProcess({beforeCli, "--help"}, runs), "");
    row("fenestra-cli --help", timeProcess({cli, "--help"}, runs), "<= 10");
    if (beforeStudio) row("before: fenestra --help", timeProcess({beforeStudio, "--help"}, runs), "");
    row("fenestra --help", timeProcess({studio, "--help"}, runs), "<= 10");
    if (beforeCli) row("before: fenestra-cli info small.ply", timeProcess({beforeCli, "info", ply}, runs), "");
    row("fenestra-cli info small.ply (900 points)", timeProcess({cli, "info", ply}, runs), "<= 10");
    std::vector<std::pair<std::string, std::string>> images{{"procedural 500x600 PNG", region}};
    if (!cmpRegion.empty()) images.emplace_back("CMP b0001 500x600 JPEG", cmpRegion);
    for (const auto& [name, path] : images) {
        row(("baseline: decode only, " + name).c_str(), timeProcess({decode, path}, runs), "");
        if (beforeCli) row(("before: fenestra-cli autosplit, " + name).c_str(), timeProcess({beforeCli, "autosplit", path, "--dir", "h"}, runs), "");
        row(("fenestra-cli autosplit --dir h, " + name).c_str(), timeProcess({cli, "autosplit", path, "--dir", "h"}, runs), "<= 20");
        std::printf("  %-58s %8.2f                     <= 5\n", ("  inside (--json ms.total), " + name).c_str(), insideMs(cli, path, std::min(runs, 9)));
    }
    fs::remove_all(dir);
    return 0;
}
