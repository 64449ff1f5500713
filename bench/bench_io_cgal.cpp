// bench_io_cgal: Fenestra's binary PLY reader beside CGAL's in the same run, on a generated
// 4.7-million-point file (xyz float + rgb uchar). The only CGAL translation unit of the io
// benchmarks (it takes ~90 s to compile). Run: taskset -c 0 ./bench_io_cgal [points]

#include "io/point_cloud_io.h"

#include <CGAL/IO/read_ply_points.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <tuple>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

double bestOf(int runs, const std::function<void()>& f) {
    double best = 1e30;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 4'700'000;
    const fs::path dir = fs::temp_directory_path() / ("fenestra_bench_io_cgal_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "xyz_rgb.ply").string();
    {
        std::mt19937 rng(42);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        fenestra::PointCloud c;
        c.positions.resize(n);
        c.colors.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            c.positions[i] = glm::vec3(24.0f * u(rng), 0.05f * u(rng), 11.0f * u(rng));
            c.colors[i] = glm::u8vec3(static_cast<std::uint8_t>(255 * u(rng)), 128, static_cast<std::uint8_t>(i & 255));
        }
        fenestra::writePointCloud(path, c);
    }
    std::printf("bench_io_cgal: %zu points, xyz float + rgb uchar, binary little endian, %zu MB, best of 3, warm cache\n\n", n,
                static_cast<std::size_t>(fs::file_size(path) >> 20));

    std::size_t ours = 0;
    const double tOurs = bestOf(3, [&] { ours = fenestra::readPointCloud(path).size(); });

    using Kernel = CGAL::Simple_cartesian<float>;
    using Point = Kernel::Point_3;
    using PointColor = std::tuple<Point, std::array<unsigned char, 3>>;
    std::size_t cgalPm = 0;
    const double tPm = bestOf(3, [&] {
        std::vector<PointColor> pts;
        std::ifstream in(path, std::ios::binary);
        CGAL::IO::read_PLY_with_properties(
            in, std::back_inserter(pts), CGAL::make_ply_point_reader(CGAL::Nth_of_tuple_property_map<0, PointColor>()),
            std::make_tuple(CGAL::Nth_of_tuple_property_map<1, PointColor>(), CGAL::Construct_array(),
                            CGAL::IO::PLY_property<unsigned char>("red"), CGAL::IO::PLY_property<unsigned char>("green"),
                            CGAL::IO::PLY_property<unsigned char>("blue")));
        cgalPm = pts.size();
    });
    std::size_t cgalPs = 0;
    const double tPs = bestOf(3, [&] {
        CGAL::Point_set_3<Point> ps;
        std::ifstream in(path, std::ios::binary);
        CGAL::IO::read_PLY(in, ps);
        cgalPs = ps.size();
    });
    std::printf("%-52s %10zu pts %8.3f s %7.1f Mpts/s\n", "fenestra::readPointCloud", ours, tOurs, ours / tOurs / 1e6);
    std::printf("%-52s %10zu pts %8.3f s %7.1f Mpts/s  (%.1fx slower than ours)\n",
                "CGAL::IO::read_PLY_with_properties (point + rgb)", cgalPm, tPm, cgalPm / tPm / 1e6, tPm / tOurs);
    std::printf("%-52s %10zu pts %8.3f s %7.1f Mpts/s  (%.1fx slower than ours)\n", "CGAL::IO::read_PLY into Point_set_3", cgalPs, tPs,
                cgalPs / tPs / 1e6, tPs / tOurs);
    std::printf("\ntarget: 4.7 M points under 0.25 s: %s\n", tOurs < 0.25 * static_cast<double>(n) / 4.7e6 ? "MET" : "MISSED");
    fs::remove_all(dir);
    return (ours == n && cgalPm == n && cgalPs == n) ? 0 : 1;
}
