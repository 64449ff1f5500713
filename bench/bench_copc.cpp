// bench_copc: what a COPC box query costs against reading the whole file, on a COPC file made by
// our writer (default 20 M points, PDRF 7, a terrain-like airborne strip in scan order).
//
// Issue 12 target: "a box query touching 1 % of a 20 M-point file reads <= 3 % of its bytes".
// Printed per query: points returned (% of the file), bytes read (% of the file: header + VLRs,
// hierarchy pages, node chunks), nodes decoded, time; beside the baseline measured in the same run,
// the whole-file decode a plain LAZ crop needs (every byte read, every point decoded). Also the
// compressor-3 single-core decode speed of that file and, when the oracle is installed, laz-perf
// (npm, WebAssembly) decoding the same file. Run pinned: `taskset -c 0 build/bench/bench_copc`.
//
// Environment: FENESTRA_BENCH_COPC_POINTS (default 20000000), FENESTRA_BENCH_COPC_LAZPERF=0 skips
// the laz-perf run (about 30 s for 20 M points).

#include "io/laz/copc.h"
#include "io/laz/copc_writer.h"
#include "io/laz/laz_reader.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using namespace fenestra;
using namespace fenestra::laz;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
/// CPU time of this process: on the shared machine wall time includes other people's work.
double cpu() { return double(std::clock()) / CLOCKS_PER_SEC; }

/// An airborne-like strip: scan lines across x (2 km), advancing in y (4 km), terrain with hills and
/// noise, two returns on a fifth of the pulses, colours following the terrain.
std::vector<uint8_t> strip(std::size_t n) {
    std::vector<uint8_t> out(n * 36, 0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::size_t perLine = 2000;
    for (std::size_t i = 0; i < n; ++i) {
        uint8_t* p = out.data() + i * 36;
        const double x = 2000.0 * double(i % perLine) / double(perLine) + u(rng) * 0.5;
        const double y = 4000.0 * double(i / perLine) / double((n + perLine - 1) / perLine) + u(rng) * 0.5;
        const double z = 100.0 + 20.0 * std::sin(x / 150.0) * std::cos(y / 210.0) + u(rng) * 0.1;
        const int32_t X = int32_t(std::lround(x * 100)), Y = int32_t(std::lround(y * 100)), Z = int32_t(std::lround(z * 100));
        std::memcpy(p, &X, 4);
        std::memcpy(p + 4, &Y, 4);
        std::memcpy(p + 8, &Z, 4);
        const uint16_t intensity = uint16_t(200 + rng() % 300);
        std::memcpy(p + 12, &intensity, 2);
        p[14] = (i % 5 == 0) ? 0x21 : 0x11;
        p[16] = uint8_t(2 + (rng() % 4 == 0));
        const double gps = 3.0e5 + double(i) * 2e-6;
        std::memcpy(p + 22, &gps, 8);
        const uint16_t rgb[3] = {uint16_t(z * 300), uint16_t(x * 30), uint16_t(y * 15)};
        std::memcpy(p + 30, rgb, 6);
    }
    return out;
}

}  // namespace

int main() {
    const char* env = std::getenv("FENESTRA_BENCH_COPC_POINTS");
    const std::size_t n = env ? std::strtoull(env, nullptr, 10) : 20000000;
    const std::string dir = (std::filesystem::temp_directory_path() / "fenestra_bench_copc").string();
    std::filesystem::create_directories(dir);
    const std::string file = dir + "/strip.copc.laz";

    double t = now();
    std::vector<uint8_t> recs = strip(n);
    LasHeader h;
    h.pdrf = 7;
    h.recordLength = 36;
    h.scale[0] = h.scale[1] = h.scale[2] = 0.01;
    const CopcWriteResult w = writeCopc(file, h, recs.data(), n);
    const double writeSeconds = now() - t;
    recs.clear();
    recs.shrink_to_fit();
    std::printf("COPC file: %zu points, %llu nodes, depth %d, %.1f MB (%.2f bytes/point), written in %.1f s\n", n, (unsigned long long)w.nodes,
                w.depth, double(w.bytes) / 1e6, double(w.bytes) / double(n), writeSeconds);

    // Baseline: the whole file, as a crop of a plain LAZ has to read it (single core).
    t = now();
    const double c0 = cpu();
    const LazReader whole(file);
    const std::vector<uint8_t> all = whole.decodeAll(1);
    const double wholeSeconds = now() - t, wholeCpu = cpu() - c0;
    std::printf("baseline: whole-file decode, 1 thread: %.2f s wall, %.2f s CPU: %.2f / %.2f M points/s, 100%% of the bytes\n", wholeSeconds,
                wholeCpu, double(n) / wholeSeconds / 1e6, double(n) / wholeCpu / 1e6);

    std::printf("\n%-34s %10s %8s %12s %8s %7s %9s\n", "query (xy box, all z, all depths)", "points", "% pts", "bytes read", "% bytes", "nodes",
                "seconds");
    const CopcBox cube = CopcReader(file).rootCube();
    (void)cube;
    struct Q {
        const char* name;
        double x0, y0, w, h;  // metres in the strip's frame
    };
    // 10 % x 10 % of the strip's extent: 1 % of its area and points.
    const Q queries[] = {{"1 % box, centre", 950, 1800, 200, 400},  {"1 % box, corner", 0, 0, 200, 400},     {"1 % box, off grid", 1317, 2791, 200, 400},
                         {"0.25 % box", 600, 1000, 100, 200},      {"4 % box", 400, 1200, 400, 800},       {"25 % box (quarter)", 0, 0, 1000, 2000}};
    for (const Q& q : queries) {
        CopcReader r(file);
        const CopcBox box{{q.x0, q.y0, -1e9}, {q.x0 + q.w, q.y0 + q.h, 1e9}};
        t = now();
        const std::vector<uint8_t> got = r.query(box, -1);
        const double s = now() - t;
        const CopcReadStats& st = r.stats();
        const double pts = double(got.size() / 36);
        std::printf("%-34s %10.0f %7.2f%% %12llu %7.2f%% %7llu %9.3f\n", q.name, pts, 100.0 * pts / double(n), (unsigned long long)st.totalBytes(),
                    100.0 * double(st.totalBytes()) / double(r.fileSize()), (unsigned long long)st.nodesDecoded, s);
    }
    // Coarse levels only, as a viewer's first frame.
    for (int d = 0; d <= 3; ++d) {
        CopcReader r(file);
        t = now();
        const std::vector<uint8_t> got = r.query(r.rootCube(), d);
        const double s = now() - t;
        std::printf("whole cube, depth <= %d                %10zu %7.2f%% %12llu %7.2f%% %7llu %9.3f\n", d, got.size() / 36,
                    100.0 * double(got.size() / 36) / double(n), (unsigned long long)r.stats().totalBytes(),
                    100.0 * double(r.stats().totalBytes()) / double(r.fileSize()), (unsigned long long)r.stats().nodesDecoded, s);
    }

    const char* lp = std::getenv("FENESTRA_BENCH_COPC_LAZPERF");
    const std::string script = std::string(FENESTRA_SOURCE_DIR) + "/tests/oracles/laz_decode.js";
    if ((!lp || std::string(lp) != "0") && std::filesystem::exists(std::string(FENESTRA_SOURCE_DIR) + "/tests/oracles/node_modules/laz-perf")) {
        std::printf("\nlaz-perf (npm 0.0.7, WebAssembly under node) decoding the same file:\n");
        std::fflush(stdout);
        const std::string cmd = "node " + script + " " + file;
        FILE* p = ::popen(cmd.c_str(), "r");
        char line[512] = {};
        std::string out;
        while (p && std::fgets(line, sizeof line, p)) out += line;
        if (p) ::pclose(p);
        const auto at = out.find("\"seconds\":");
        if (at != std::string::npos) {
            const double ls = std::strtod(out.c_str() + at + 10, nullptr);
            std::printf("laz-perf: %.2f s, %.2f M points/s; ours (above, same file, 1 thread): %.2f M points/s = %.1fx\n", ls, double(n) / ls / 1e6,
                        double(n) / wholeSeconds / 1e6, ls / wholeSeconds);
        } else {
            std::printf("laz-perf run failed: %s\n", out.c_str());
        }
    }
    std::filesystem::remove(file);
    return 0;
}
