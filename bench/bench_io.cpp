// bench_io: point-cloud reading and writing speed. Generates its own PLY and LAS files in a temp
// directory (warm page cache: the files were just written) and times Fenestra's readers, each
// beside a baseline measured in the same run; then times the real ASCII files of ../shared/data
// when present. Quote single-core numbers: taskset -c 0 ./bench_io [points]
// The CGAL comparison lives in bench_io_cgal.cpp (CGAL takes a long time to compile).

#include "io/point_cloud_io.h"
#include "model/atomic_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <time.h>
#include <sys/mman.h>
#include <unistd.h>

using namespace fenestra;
namespace fs = std::filesystem;

namespace {

double cpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Best CPU time of the last bestOf() call: on a loaded shared machine the wall time includes time
/// the process waited for the core, CPU time does not.
double g_lastCpu = 0;

double bestOf(int runs, const std::function<void()>& f) {
    double best = 1e30;
    g_lastCpu = 1e30;
    for (int r = 0; r < runs; ++r) {
        const double c0 = cpuSeconds();
        const auto t0 = std::chrono::steady_clock::now();
        f();
        const auto t1 = std::chrono::steady_clock::now();
        g_lastCpu = std::min(g_lastCpu, cpuSeconds() - c0);
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    return best;
}

/// Baseline: map the file and sum it as 64-bit words, the floor of any reader that looks at every
/// byte (read() into a buffer was tried first but is slower than this on the VM, so not a floor).
std::size_t scanFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    const std::size_t size = static_cast<std::size_t>(fs::file_size(path));
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (p == MAP_FAILED) return 0;
    const auto* w = static_cast<const std::uint64_t*>(p);
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < size / 8; ++i) sum += w[i];
    volatile std::uint64_t sink = sum;
    (void)sink;
    ::munmap(p, size);
    return size;
}

PointCloud syntheticFacade(std::size_t n, bool georef, bool extras) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    PointCloud c;
    c.origin = georef ? glm::dvec3(690953.0, 5335963.0, 510.0) : glm::dvec3(0.0);
    c.positions.resize(n);
    c.colors.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        c.positions[i] = glm::vec3(24.0f * u(rng), 0.05f * u(rng), 11.0f * u(rng));
        c.colors[i] = glm::u8vec3(static_cast<std::uint8_t>(255 * u(rng)), 128, static_cast<std::uint8_t>(i & 255));
    }
    if (extras) {
        c.normals.assign(n, glm::vec3(0, 1, 0));
        c.intensity.resize(n);
        for (std::size_t i = 0; i < n; ++i) c.intensity[i] = 1000.0f * u(rng);
    }
    return c;
}

template <class T>
void put(std::string& s, std::size_t off, T v) {
    std::memcpy(s.data() + off, &v, sizeof(T));
}

/// A LAS 1.2 (format 3: xyz, intensity, gps time, rgb) or 1.4 (format 6/7) file of n points.
void writeLas(const std::string& path, std::size_t n, int format) {
    const bool v14 = format >= 6;
    const std::size_t headerSize = v14 ? 375 : 227;
    const std::size_t rec = format == 3 ? 34 : (format == 6 ? 30 : 36);
    std::string h(headerSize, '\0');
    std::memcpy(h.data(), "LASF", 4);
    h[24] = 1;
    h[25] = v14 ? 4 : 2;
    put<std::uint16_t>(h, 94, static_cast<std::uint16_t>(headerSize));
    put<std::uint32_t>(h, 96, static_cast<std::uint32_t>(headerSize));
    h[104] = static_cast<char>(format);
    put<std::uint16_t>(h, 105, static_cast<std::uint16_t>(rec));
    put<std::uint32_t>(h, 107, v14 ? 0u : static_cast<std::uint32_t>(n));
    const double scale = 0.001;
    for (int k = 0; k < 3; ++k) {
        put<double>(h, 131 + 8 * k, scale);
        put<double>(h, 155 + 8 * k, k == 0 ? 690000.0 : (k == 1 ? 5335000.0 : 0.0));
    }
    put<double>(h, 179, 690000.0 + 24.0);
    put<double>(h, 187, 690000.0);
    put<double>(h, 195, 5335000.0 + 1.0);
    put<double>(h, 203, 5335000.0);
    put<double>(h, 211, 520.0);
    put<double>(h, 219, 500.0);
    if (v14) put<std::uint64_t>(h, 247, n);
    std::string out = h;
    out.resize(headerSize + n * rec);
    std::mt19937 rng(7);
    for (std::size_t i = 0; i < n; ++i) {
        char* r = out.data() + headerSize + i * rec;
        const std::int32_t x = static_cast<std::int32_t>(rng() % 24000), y = static_cast<std::int32_t>(rng() % 1000),
                           z = static_cast<std::int32_t>(500000 + rng() % 20000);
        std::memcpy(r, &x, 4);
        std::memcpy(r + 4, &y, 4);
        std::memcpy(r + 8, &z, 4);
        const std::uint16_t inten = static_cast<std::uint16_t>(rng());
        std::memcpy(r + 12, &inten, 2);
        r[14] = 0x11;
        r[format >= 6 ? 16 : 15] = 6;
        const double gps = 1.0e5 + 1e-4 * static_cast<double>(i);
        std::memcpy(r + (format >= 6 ? 22 : 20), &gps, 8);
        if (format == 3 || format == 7) {
            const std::uint16_t c[3] = {static_cast<std::uint16_t>(rng()), 30000, 1000};
            std::memcpy(r + (format == 3 ? 28 : 30), c, 6);
        }
    }
    writeFileAtomically(path, out);
}

void line(const char* what, std::size_t points, double seconds, double baseline, const char* baselineName, double cpu = -1) {
    std::printf("%-44s %10zu pts %8.3f s %8.1f Mpts/s", what, points, seconds, points / seconds / 1e6);
    if (cpu >= 0) std::printf(" (cpu %.3f s, %.1f Mpts/s)", cpu, points / cpu / 1e6);
    if (baseline > 0) std::printf("   %s %.3f s (ratio %.2f)", baselineName, baseline, seconds / baseline);
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 4'700'000;
    const std::size_t nLas = argc > 2 ? std::stoul(argv[2]) : 10'000'000;
    const fs::path dir = fs::temp_directory_path() / ("fenestra_bench_io_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::printf("bench_io: best of 5 runs, warm page cache, files in %s\n\n", dir.c_str());

    // --- PLY binary, xyz float + rgb uchar (the 0.25 s target at 4.7 M points) ---
    {
        const std::string path = (dir / "xyz_rgb.ply").string();
        const PointCloud c = syntheticFacade(n, false, false);
        const double w = bestOf(3, [&] { writePointCloud(path, c); });
        std::size_t got = 0;
        const double t = bestOf(5, [&] { got = readPointCloud(path).size(); });
        const double cpu = g_lastCpu;
        const double base = bestOf(5, [&] { scanFile(path); });
        line("PLY binary read  (xyz float, rgb uchar)", got, t, base, "scan of the mapped file", cpu);
        std::printf("%-44s %s (%.3f s vs 0.25 s, %zu MB)\n", "  target: 4.7 M points under 0.25 s", t < 0.25 * n / 4.7e6 ? "MET" : "MISSED", t,
                    static_cast<std::size_t>(fs::file_size(path) >> 20));
        line("PLY binary write (xyz float, rgb uchar)", n, w, 0, "");
    }
    // --- PLY binary, georeferenced: double xyz + normals + rgb + intensity ---
    {
        const std::string path = (dir / "geo_full.ply").string();
        const PointCloud c = syntheticFacade(n, true, true);
        writePointCloud(path, c);
        std::size_t got = 0;
        const double t = bestOf(5, [&] { got = readPointCloud(path).size(); });
        const double cpu = g_lastCpu;
        const double base = bestOf(5, [&] { scanFile(path); });
        line("PLY binary read  (double xyz, n, rgb, int.)", got, t, base, "scan of the mapped file", cpu);
    }
    // --- LAS ---
    for (int format : {3, 6, 7}) {
        std::string name = "f";  // appended piecewise: "lit" + std::string trips GCC 12's -Wrestrict
        name += std::to_string(format) + ".las";
        const std::string path = (dir / name).string();
        writeLas(path, nLas, format);
        std::size_t got = 0;
        const double t = bestOf(5, [&] { got = readPointCloud(path).size(); });
        const double cpu = g_lastCpu;
        const double base = bestOf(5, [&] { scanFile(path); });
        std::string what = "LAS read (format ";
        what += std::to_string(format) + ")";
        line(what.c_str(), got, t, base, "scan of the mapped file", cpu);
        std::printf("%-44s %s (wall %.1f, cpu %.1f Mpts/s vs 20)\n", "  target: >= 20 M points/s", got / t >= 20e6 ? "MET" : "MISSED",
                    got / t / 1e6, got / cpu / 1e6);
    }
    // --- ASCII: synthetic, against an iostream parser as the baseline ---
    {
        const std::string path = (dir / "synthetic.xyz").string();
        const std::size_t na = std::min<std::size_t>(n, 1'000'000);
        PointCloud c = syntheticFacade(na, true, false);
        c.colors.clear();
        c.intensity.assign(na, 17.5f);
        writePointCloud(path, c);
        std::size_t got = 0;
        const double t = bestOf(3, [&] { got = readPointCloud(path).size(); });
        const double base = bestOf(3, [&] {
            std::ifstream in(path);
            std::string header;
            std::getline(in, header);
            double x, y, z, i, sum = 0;
            while (in >> x >> y >> z >> i) sum += x;
            volatile double sink = sum;
            (void)sink;
        });
        line("ASCII xyz+intensity read (synthetic)", got, t, base, "ifstream >> double");
        std::printf("%-44s %.1f MB/s\n", "", fs::file_size(path) / t / 1e6);
    }
    // --- ASCII: the real files ---
    const fs::path shared(FENESTRA_SHARED_DATA);
    if (fs::exists(shared)) {
        std::vector<fs::path> files;
        for (const char* sub : {"nuist", "sa_gibbs"}) {
            if (!fs::exists(shared / sub)) continue;
            for (const auto& e : fs::recursive_directory_iterator(shared / sub))
                if (e.is_regular_file() && e.path().extension() == ".txt") files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        std::size_t total = 0, bytes = 0;
        double seconds = 0;
        std::printf("\nreal ASCII files (%s):\n", shared.c_str());
        for (const auto& f : files) {
            std::size_t got = 0;
            const double t = bestOf(3, [&] { got = readPointCloud(f.string()).size(); });
            total += got;
            bytes += fs::file_size(f);
            seconds += t;
            const std::string rel = fs::relative(f, shared).string();
            line(rel.c_str(), got, t, 0, "");
        }
        std::printf("%-44s %10zu pts %8.3f s %8.1f Mpts/s %8.1f MB/s\n", "all real ASCII files", total, seconds, total / seconds / 1e6,
                    bytes / seconds / 1e6);
    } else {
        std::printf("\nreal ASCII files: skipped (%s absent)\n", shared.c_str());
    }
    fs::remove_all(dir);
    return 0;
}
