// fenestra-cli on COPC files, through the binary: info --json reports the octree, convert --crop
// extracts exactly the points a brute-force filter of the whole file keeps, bad arguments exit 2.

#include "cli/cli_runner.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using fenestra::test::runCli;

const std::string kLaz = std::string(FENESTRA_SHARED_DATA) + "/laz/";

#define SKIP_WITHOUT_LAZ_DATA()                                                          \
    if (!std::filesystem::exists(kLaz + "README.md")) GTEST_SKIP() << "no " << kLaz;

using Point = std::array<double, 3>;

/// x y z of every point of an .xyz file written by convert.
std::vector<Point> readXyz(const std::string& path) {
    std::ifstream f(path);
    std::vector<Point> out;
    std::string line;
    while (std::getline(f, line)) {
        if (line.empty() || line[0] == '/' || line[0] == '#') continue;
        std::istringstream ss(line);
        Point p;
        ss >> p[0] >> p[1] >> p[2];
        out.push_back(p);
    }
    return out;
}

/// A box face on axis `a` near the q-quantile of the points, in a gap between coordinates at least
/// 2 cm wide, so float rounding in the output cannot move a point across it.
double faceInGap(std::vector<Point> pts, int a, double q) {
    std::vector<double> v;
    for (const Point& p : pts) v.push_back(p[std::size_t(a)]);
    std::sort(v.begin(), v.end());
    for (std::size_t i = std::size_t(q * double(v.size())); i + 1 < v.size(); ++i)
        if (v[i + 1] - v[i] > 0.02) return 0.5 * (v[i] + v[i + 1]);
    return v.back() + 1.0;
}

std::size_t insideCount(const std::vector<Point>& pts, const Point& lo, const Point& hi) {
    std::size_t n = 0;
    for (const Point& p : pts) n += p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] && p[2] <= hi[2];
    return n;
}

std::string cropArg(const Point& lo, const Point& hi) {
    std::ostringstream s;
    s.precision(17);
    s << lo[0] << "," << lo[1] << "," << lo[2] << "," << hi[0] << "," << hi[1] << "," << hi[2];
    return s.str();
}

TEST(CliCopc, InfoJsonReportsBoundsDepthAndNodes) {
    SKIP_WITHOUT_LAZ_DATA();
    for (const auto& [file, pages] : {std::pair<const char*, int>{"laspy/simple.copc.laz", 1}, {"laspy/simple_with_page.copc.laz", 2}}) {
        SCOPED_TRACE(file);
        const auto r = runCli("info --json " + kLaz + file);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        const auto j = nlohmann::json::parse(r.lastLine());
        ASSERT_TRUE(j.contains("copc")) << r.output;
        EXPECT_EQ(j["copc"]["nodes"], 65);
        EXPECT_EQ(j["copc"]["depth"], 3);
        EXPECT_EQ(j["copc"]["hierarchy_pages"], pages);
        EXPECT_EQ(j["copc"]["points"], 1065);
        EXPECT_EQ(j["points"], 1065);
        // The header bounds agree with the decoded points' box.
        for (int k = 0; k < 6; ++k) EXPECT_NEAR(j["copc"]["bounds"][k].get<double>(), j["bbox"][k].get<double>(), 1e-6) << k;
        // The root cube holds them.
        for (int k = 0; k < 3; ++k) {
            EXPECT_LE(j["copc"]["cube"][k].get<double>(), j["bbox"][k].get<double>() + 1e-9);
            EXPECT_GE(j["copc"]["cube"][k + 3].get<double>(), j["bbox"][k + 3].get<double>() - 1e-9);
        }
        EXPECT_NE(r.output.find("copc:         65 nodes, depth 0-3"), std::string::npos) << r.output;
    }
    // A LAZ that is not COPC has no copc block.
    const auto plain = runCli("info --json " + kLaz + "laspy/1_4_w_evlr.laz");
    ASSERT_EQ(plain.exitCode, 0) << plain.output;
    EXPECT_FALSE(nlohmann::json::parse(plain.lastLine()).contains("copc"));
}

TEST(CliCopc, ConvertCropKeepsExactlyTheBruteForcePoints) {
    SKIP_WITHOUT_LAZ_DATA();
    fenestra::test::TempDir dir;
    for (const char* file : {"laspy/simple.copc.laz", "laspy/simple_with_page.copc.laz", "pdal/autzen_clip_native.copc.laz"}) {
        SCOPED_TRACE(file);
        const std::string in = kLaz + file;
        const std::string all = dir.file("all.xyz");
        ASSERT_EQ(runCli("convert " + in + " " + all).exitCode, 0);
        const std::vector<Point> pts = readXyz(all);
        ASSERT_GT(pts.size(), 40u);
        for (const auto& [qlo, qhi] : {std::pair{0.2, 0.7}, std::pair{0.05, 0.4}, std::pair{0.5, 0.95}}) {
            Point lo, hi;
            for (int a = 0; a < 3; ++a) {
                lo[std::size_t(a)] = faceInGap(pts, a, qlo);
                hi[std::size_t(a)] = faceInGap(pts, a, qhi);
            }
            const std::size_t want = insideCount(pts, lo, hi);
            const std::string out = dir.file("crop.xyz");
            const auto r = runCli("convert " + in + " " + out + " --crop " + cropArg(lo, hi));
            ASSERT_EQ(r.exitCode, 0) << r.output;
            const std::vector<Point> got = readXyz(out);
            EXPECT_EQ(got.size(), want) << r.output;
            EXPECT_EQ(insideCount(got, lo, hi), got.size());  // and all of them inside
            EXPECT_NE(r.output.find("COPC:"), std::string::npos) << r.output;
        }
    }
}

TEST(CliCopc, CropDepthReadsCoarserLevels) {
    SKIP_WITHOUT_LAZ_DATA();
    fenestra::test::TempDir dir;
    const std::string in = kLaz + "laspy/simple.copc.laz";
    const auto info = nlohmann::json::parse(runCli("info --json " + in).lastLine());
    const auto& b = info["copc"]["bounds"];
    const std::string box = cropArg({b[0].get<double>(), b[1].get<double>(), b[2].get<double>()}, {b[3].get<double>(), b[4].get<double>(), b[5].get<double>()});
    std::vector<std::size_t> counts;
    for (int d = 0; d <= 3; ++d) {
        const std::string out = dir.file("d" + std::to_string(d) + ".xyz");
        const auto r = runCli("convert " + in + " " + out + " --crop " + box + " --depth " + std::to_string(d));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        counts.push_back(readXyz(out).size());
    }
    for (int d = 1; d <= 3; ++d) EXPECT_GT(counts[std::size_t(d)], counts[std::size_t(d - 1)]) << "depth " << d;
    EXPECT_EQ(counts[3], 1065u);  // the deepest level: every point
    EXPECT_LT(counts[0], 400u);
}

TEST(CliCopc, CropOfAPlainLazFiltersTheWholeFile) {
    SKIP_WITHOUT_LAZ_DATA();
    fenestra::test::TempDir dir;
    const std::string in = kLaz + "laspy/1_4_w_evlr.laz";
    const std::string all = dir.file("all.xyz");
    ASSERT_EQ(runCli("convert " + in + " " + all).exitCode, 0);
    const std::vector<Point> pts = readXyz(all);
    Point lo, hi;
    for (int a = 0; a < 3; ++a) {
        lo[std::size_t(a)] = faceInGap(pts, a, 0.1);
        hi[std::size_t(a)] = faceInGap(pts, a, 0.8);
    }
    const std::string out = dir.file("crop.xyz");
    const auto r = runCli("convert " + in + " " + out + " --crop " + cropArg(lo, hi));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(readXyz(out).size(), insideCount(pts, lo, hi));
    EXPECT_GT(readXyz(out).size(), 10u);
}

TEST(CliCopc, BadCropArgumentsExitTwoWithAMessage) {
    SKIP_WITHOUT_LAZ_DATA();
    fenestra::test::TempDir dir;
    const std::string in = kLaz + "laspy/simple.copc.laz";
    const std::string out = dir.file("o.xyz");
    struct Case {
        std::string args, needle;
    };
    for (const Case& c : {Case{"--crop 1,2,3", "expected 6 numbers"}, Case{"--crop 1,2,3,4,5,6,7", "expected 6 numbers"},
                          Case{"--crop a,0,0,1,1,1", "'a' is not a finite number"}, Case{"--crop 0,0,0,1,nan,1", "not a finite number"},
                          Case{"--crop 0,0,0,1,1,", "expected 6 numbers"}, Case{"--crop 0,0,5,1,1,1", "minimum exceeds its maximum on z"},
                          Case{"--crop 0,0,0,1,1,1 --depth -1", "a depth is 0 or more"}, Case{"--depth 2", "--depth applies with --crop only"}}) {
        SCOPED_TRACE(c.args);
        const auto r = runCli("convert " + in + " " + out + " " + c.args);
        EXPECT_EQ(r.exitCode, 2) << r.output;
        EXPECT_NE(r.output.find(c.needle), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("fenestra-cli: "), std::string::npos) << r.output;
    }
    // --depth on a file without an octree.
    const auto r = runCli("convert " + kLaz + "laspy/1_4_w_evlr.laz " + out + " --crop 0,0,0,1,1,1 --depth 1");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("needs a COPC file"), std::string::npos) << r.output;
}

}  // namespace
