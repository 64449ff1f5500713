// bench_laz: LAZ decode and encode speed, single core, beside laz-perf (npm, WebAssembly under
// node) decoding the same file in the same run; and the peak memory of a streaming `info` on a
// large LAZ. Run pinned: `taskset -c 0 build/bench/bench_laz` (the laz-perf child inherits the
// pinning). Speeds are given in wall time and in CPU time (ours: this thread's, laz-perf: its
// process's during the decode loop); with other processes on the machine the CPU-time ratio is the
// fairer one, as wall time then includes the slices the core spent on them. Files are made by our writer from scan-like synthetic records (a random walk along
// scan lines with multiple returns, two interleaved GPS sequences, colour patches).
//
// Environment: FENESTRA_BENCH_LAZ_POINTS (default 5000000), FENESTRA_BENCH_LAZ_BIG_POINTS
// (points of the memory file, default 105000000: about 1.04 GB of LAZ at these records' 9.9 bytes
// per point, the "info on a 1 GB LAZ"; 0 skips it; the file is deleted afterwards).

#include "io/laz/laz_point_cloud.h"
#include "io/laz/laz_reader.h"
#include "io/laz/laz_writer.h"
#include "model/error.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

using namespace fenestra;
using namespace fenestra::laz;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double threadCpu() {
    timespec t{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

uint64_t envCount(const char* name, uint64_t fallback) {
    const char* v = std::getenv(name);
    return v ? std::strtoull(v, nullptr, 10) : fallback;
}

/// Scan-like records, generated block by block (so big files need no big buffer).
class ScanGenerator {
public:
    ScanGenerator(int pdrf, uint32_t seed) : m_pdrf(pdrf), m_rng(seed) {}
    uint16_t recordLength() const {
        static constexpr uint16_t kLen[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
        return kLen[m_pdrf];
    }
    void fill(uint8_t* out, std::size_t n) {
        const std::size_t len = recordLength();
        const bool legacy = m_pdrf <= 5;
        std::memset(out, 0, n * len);
        for (std::size_t i = 0; i < n; ++i, ++m_index) {
            uint8_t* r = out + i * len;
            if (m_ret >= m_num) {
                m_num = uni(1, 4);
                m_ret = 1;
            } else {
                ++m_ret;
            }
            m_x += uni(-40, 60);
            m_y += uni(-5, 5) + (m_index % 500 == 0 ? uni(-3000, 3000) : 0);
            m_z += uni(-20, 20) - (m_ret > 1 ? uni(0, 300) : 0);
            std::memcpy(r, &m_x, 4);
            std::memcpy(r + 4, &m_y, 4);
            std::memcpy(r + 8, &m_z, 4);
            const uint16_t inten = uint16_t(m_ret == 1 ? uni(200, 4000) : uni(0, 500));
            std::memcpy(r + 12, &inten, 2);
            const uint8_t cls = uint8_t(std::array<int, 4>{1, 2, 5, 6}[uni(0, 3)]);
            const int s = int(m_index / 300) % 2;
            if (m_ret == 1) m_t[s] += 1.0e-5 * uni(1, 3);
            if (m_index % 50 == 0)
                for (uint16_t& c : m_rgb) c = uint16_t(uni(0, 255) * 257);
            std::size_t rgbOff = 0;
            if (legacy) {
                r[14] = uint8_t(m_ret | (m_num << 3) | ((m_index / 1000) % 2 ? 0x40 : 0));
                r[15] = cls;
                r[16] = uint8_t(int8_t(uni(-30, 30)));
                std::memcpy(r + 18, &m_psid, 2);
                if (m_pdrf == 1 || m_pdrf == 3) std::memcpy(r + 20, &m_t[s], 8);
                rgbOff = m_pdrf == 2 ? 20 : 28;
            } else {
                r[14] = uint8_t(m_ret | (m_num << 4));
                r[15] = uint8_t((m_index / 1000) % 2 ? 0x40 : 0);
                r[16] = cls;
                const int16_t angle = int16_t(uni(-5000, 5000));
                std::memcpy(r + 18, &angle, 2);
                std::memcpy(r + 20, &m_psid, 2);
                std::memcpy(r + 22, &m_t[s], 8);
                rgbOff = 30;
            }
            const bool rgb = m_pdrf == 2 || m_pdrf == 3 || m_pdrf == 7 || m_pdrf == 8;
            if (rgb) {
                const bool grey = m_index % 7 == 0;
                for (int c = 0; c < 3; ++c) {
                    const uint16_t v = grey ? m_rgb[0] : uint16_t(m_rgb[c] + uni(-600, 600));
                    std::memcpy(r + rgbOff + 2 * c, &v, 2);
                }
            }
        }
    }

private:
    int uni(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(m_rng); }
    int m_pdrf;
    std::mt19937 m_rng;
    uint64_t m_index = 0;
    int32_t m_x = 100000, m_y = -50000, m_z = 3000;
    double m_t[2] = {250000.125, 251000.5};
    uint16_t m_rgb[3] = {100, 200, 300};
    int m_ret = 1, m_num = 1;
    uint16_t m_psid = 7;
};

LasHeader headerFor(int pdrf, uint16_t len) {
    LasHeader h;
    h.versionMinor = pdrf >= 6 ? 4 : 2;
    h.pdrf = pdrf;
    h.recordLength = len;
    for (int a = 0; a < 3; ++a) {
        h.scale[a] = 0.01;
        h.offset[a] = 1000.0 * (a + 1);
    }
    return h;
}

struct NodeResult {
    bool ran = false;
    double pointsPerSecond = 0, pointsPerCpuSecond = 0;
    std::string sha, note;
};

NodeResult runLazPerf(const std::string& file) {
    NodeResult r;
    const std::string dir = std::string(FENESTRA_SOURCE_DIR) + "/tests/oracles";
    if (!std::filesystem::exists(dir + "/node_modules/laz-perf")) {
        r.note = "laz-perf not installed (scripts/install-oracles.sh)";
        return r;
    }
    FILE* p = ::popen(("node " + dir + "/laz_decode.js " + file + " 2>&1").c_str(), "r");
    if (!p) return r;
    std::string out;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int status = ::pclose(p);
    if (status != 0) {
        r.note = "laz-perf failed: " + out;
        return r;
    }
    auto field = [&](const std::string& key) {
        const std::size_t at = out.find("\"" + key + "\":");
        return at == std::string::npos ? std::string() : out.substr(at + key.size() + 3);
    };
    const double points = std::atof(field("points").c_str());
    const double seconds = std::atof(field("seconds").c_str());
    const double cpuSeconds = std::atof(field("cpuSeconds").c_str());
    const std::string sha = field("sha256");
    r.sha = sha.size() > 65 ? sha.substr(1, 64) : "";
    r.ran = seconds > 0;
    r.pointsPerSecond = r.ran ? points / seconds : 0;
    r.pointsPerCpuSecond = r.ran && cpuSeconds > 0 ? points / cpuSeconds : 0;
    return r;
}

/// SHA-256 would need the test helper; a cheap order-sensitive checksum is enough to show the
/// decode touched every byte.
uint64_t checksum(const uint8_t* p, std::size_t n, uint64_t h) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

void speed(int pdrf, uint64_t points, const std::string& dir) {
    ScanGenerator gen(pdrf, 42);
    const uint16_t len = gen.recordLength();
    std::vector<uint8_t> records(points * len);
    gen.fill(records.data(), points);
    const std::string file = dir + "/bench_pdrf" + std::to_string(pdrf) + ".laz";
    double t0 = now(), c0 = threadCpu();
    try {
        writeLaz(file, headerFor(pdrf, len), records.data(), points);
    } catch (const UnsupportedError& e) {
        std::printf("PDRF %d: encoder not available (%s)\n", pdrf, e.what());
        return;
    }
    const double encodeSeconds = now() - t0, encodeCpu = threadCpu() - c0;
    const double bytes = double(std::filesystem::file_size(file));

    const LazReader reader(file);
    uint64_t sum = 1469598103934665603ull;
    t0 = now();
    c0 = threadCpu();
    const uint64_t decoded = reader.forEachChunk([&](const uint8_t* recs, uint64_t n, uint64_t) { sum = checksum(recs + (n - 1) * len, len, sum); });
    const double streamSeconds = now() - t0, streamCpu = threadCpu() - c0;
    t0 = now();
    const std::vector<uint8_t> all = reader.decodeAll(1);
    const double allSeconds = now() - t0;
    const bool same = all == records;
    t0 = now();
    const std::vector<uint8_t> par = reader.decodeAll(0);
    const double parSeconds = now() - t0;

    const NodeResult lp = runLazPerf(file);
    std::printf("\nPDRF %d, %llu points, %.1f MB LAZ (%.2f bytes/point, %.1f%% of LAS records)\n", pdrf, (unsigned long long)points, bytes / 1e6,
                bytes / double(points), 100.0 * bytes / double(records.size()));
    std::printf("  %-44s %8.2f M points/s  (CPU time: %.2f)\n", "encode (ours, 1 thread)", points / encodeSeconds / 1e6, points / encodeCpu / 1e6);
    std::printf("  %-44s %8.2f M points/s  (CPU time: %.2f; %llu points)\n", "decode streaming (ours, 1 thread)", decoded / streamSeconds / 1e6,
                decoded / streamCpu / 1e6, (unsigned long long)decoded);
    std::printf("  %-44s %8.2f M points/s  (records %s the written ones)\n", "decode whole file (ours, 1 thread)", points / allSeconds / 1e6,
                same ? "equal" : "DIFFER FROM");
    std::printf("  %-44s %8.2f M points/s  (%u hardware threads)\n", "decode whole file (ours, chunk-parallel)", points / parSeconds / 1e6,
                std::thread::hardware_concurrency());
    if (lp.ran) {
        std::printf("  %-44s %8.2f M points/s  (CPU time: %.2f; decoded SHA-256 %s...)\n", "decode (laz-perf 0.0.7, WASM under node)",
                    lp.pointsPerSecond / 1e6, lp.pointsPerCpuSecond / 1e6, lp.sha.substr(0, 16).c_str());
        std::printf("  ratio ours/laz-perf: decode %.2fx (streaming), encode %.2fx (laz-perf's npm build has no encoder: against its decode)\n",
                    decoded / streamSeconds / lp.pointsPerSecond, points / encodeSeconds / lp.pointsPerSecond);
        if (lp.pointsPerCpuSecond > 0)
            std::printf("  ratio in CPU time:   decode %.2fx, encode %.2fx\n", decoded / streamCpu / lp.pointsPerCpuSecond,
                        points / encodeCpu / lp.pointsPerCpuSecond);
    } else {
        std::printf("  laz-perf: %s\n", lp.note.c_str());
    }
    (void)sum;
}

void memory(uint64_t points, const std::string& dir) {
    if (points == 0) return;
    const std::string file = dir + "/bench_big.laz";
    ScanGenerator gen(3, 7);
    const uint16_t len = gen.recordLength();
    {
        LazWriter w(file, headerFor(3, len));
        std::vector<uint8_t> block(50000 * std::size_t(len));
        for (uint64_t done = 0; done < points;) {
            const uint64_t n = std::min<uint64_t>(50000, points - done);
            gen.fill(block.data(), n);
            w.write(block.data(), n);
            done += n;
        }
        w.finish();
    }
    const double bytes = double(std::filesystem::file_size(file));
    // The CLI's `info` in a fresh process: its peak RSS is what a user sees.
    const std::filesystem::path self = std::filesystem::canonical("/proc/self/exe");
    const std::filesystem::path cli = self.parent_path().parent_path() / "src" / "cli" / "fenestra-cli";
    const double t0 = now();
    const pid_t pid = ::fork();
    if (pid == 0) {
        if (std::filesystem::exists(cli)) {
            const int devnull = ::open("/dev/null", O_WRONLY);
            ::dup2(devnull, 1);
            ::execl(cli.c_str(), "fenestra-cli", "info", file.c_str(), (char*)nullptr);
        }
        // No CLI built: the same streaming summary in this child (RSS then includes this process).
        const LazSummary s = summarizeLaz(file);
        ::_exit(s.readPoints == points ? 0 : 1);
    }
    int status = 0;
    struct rusage ru {};
    ::wait4(pid, &status, 0, &ru);
    const double seconds = now() - t0;
    std::printf("\nmemory: `%s info` on a %.0f MB LAZ (%llu points, PDRF 3): peak RSS %.1f MB, %.1f s, exit %d\n",
                std::filesystem::exists(cli) ? "fenestra-cli" : "summarizeLaz (no CLI built)", bytes / 1e6, (unsigned long long)points,
                double(ru.ru_maxrss) / 1024.0, seconds, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    std::filesystem::remove(file);
}

}  // namespace

int main() {
    const uint64_t points = envCount("FENESTRA_BENCH_LAZ_POINTS", 5000000);
    const uint64_t big = envCount("FENESTRA_BENCH_LAZ_BIG_POINTS", 105000000);
    const std::string dir = (std::filesystem::temp_directory_path() / ("bench_laz_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir);
    std::printf("bench_laz: single-core speeds (run under taskset -c 0); load average at start: ");
    double load[3] = {0, 0, 0};
    if (::getloadavg(load, 3) == 3) std::printf("%.2f %.2f %.2f\n", load[0], load[1], load[2]);
    try {
        speed(3, points, dir);
        speed(7, points, dir);
        memory(big, dir);
    } catch (const std::exception& e) {
        std::printf("bench_laz: %s\n", e.what());
    }
    std::filesystem::remove_all(dir);
    return 0;
}
