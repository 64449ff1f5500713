// fenestra-cli info/convert run as a process (FENESTRA_CLI): the --json last line, exit codes and
// one-line error messages.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace {

struct CliRun {
    int exitCode;
    std::string out;
};

CliRun runCli(const std::string& args) {
    const std::string cmd = std::string(FENESTRA_CLI) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return {-1, {}};
    std::string out;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

nlohmann::json lastLineJson(const std::string& out) {
    std::string s = out;
    while (!s.empty() && s.back() == '\n') s.pop_back();
    const auto nl = s.rfind('\n');
    return nlohmann::json::parse(nl == std::string::npos ? s : s.substr(nl + 1));
}

class CliInfo : public ::testing::Test {
protected:
    void SetUp() override {
        std::random_device rd;
        m_dir = std::filesystem::temp_directory_path() / ("fenestra_cli_info_" + std::to_string(rd()));
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override { std::filesystem::remove_all(m_dir); }
    std::string write(const std::string& name, const std::string& text) {
        const std::string path = (m_dir / name).string();
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }
    std::filesystem::path m_dir;
};

}  // namespace

TEST_F(CliInfo, PointCloudJsonHasCountBboxFormatProperties) {
    const std::string f = write("p.xyz", "//X Y Z Intensity\n718727.25 4295399.5 121.75 10\n718728.5 4295401.25 125 20\n718730 4295400 123 30\n");
    const CliRun r = runCli("info " + f + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto j = lastLineJson(r.out);
    EXPECT_EQ(j["points"], 3);
    EXPECT_EQ(j["kind"], "point_cloud");
    EXPECT_NE(j["format"].get<std::string>().find("ASCII"), std::string::npos);
    EXPECT_EQ(j["properties"], nlohmann::json::array({"X", "Y", "Z", "Intensity"}));
    const auto b = j["bbox"];
    ASSERT_EQ(b.size(), 6u);
    // In the file's own coordinates: the global shift is added back, at full precision.
    EXPECT_DOUBLE_EQ(b[0].get<double>(), 718727.25);
    EXPECT_DOUBLE_EQ(b[1].get<double>(), 4295399.5);
    EXPECT_DOUBLE_EQ(b[2].get<double>(), 121.75);
    EXPECT_DOUBLE_EQ(b[3].get<double>(), 718730.0);
    EXPECT_DOUBLE_EQ(b[4].get<double>(), 4295401.25);
    EXPECT_DOUBLE_EQ(b[5].get<double>(), 125.0);
    EXPECT_NE(j["origin"][0].get<double>(), 0.0);
    EXPECT_NE(r.out.find("global shift:"), std::string::npos);  // the human-readable part comes first
}

TEST_F(CliInfo, MeshJsonHasFaces) {
    const std::string f = write("m.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 2\n3 0 1 2\n3 0 2 3\n");
    const CliRun r = runCli("info " + f + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto j = lastLineJson(r.out);
    EXPECT_EQ(j["faces"], 2);
    EXPECT_EQ(j["kind"], "mesh");
    EXPECT_EQ(j["format"], "OFF");
    EXPECT_EQ(j["bbox"], nlohmann::json::array({0.0, 0.0, 0.0, 1.0, 1.0, 2.0}));
}

TEST_F(CliInfo, ConvertThenInfo) {
    const std::string in = write("p.txt", "1 2 3 255 0 0\n4 5 6 0 255 0\n");
    const std::string out = (m_dir / "p.ply").string();
    CliRun r = runCli("convert " + in + " " + out);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    r = runCli("info " + out + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto j = lastLineJson(r.out);
    EXPECT_EQ(j["points"], 2);
    EXPECT_EQ(j["format"], "PLY binary_little_endian 1.0");
    EXPECT_EQ(j["has_colors"], true);
    // A mesh cannot become a point format, and the message says so.
    const std::string mesh = write("m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    r = runCli("convert " + mesh + " " + (m_dir / "m.xyz").string());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find("cannot write a mesh as '.xyz'"), std::string::npos) << r.out;
    r = runCli("convert " + mesh + " " + (m_dir / "m.obj").string());
    EXPECT_EQ(r.exitCode, 0) << r.out;
}

TEST_F(CliInfo, ErrorsMapToExitCodesWithOneLine) {
    CliRun r = runCli("info " + (m_dir / "missing.ply").string());
    EXPECT_EQ(r.exitCode, 3) << r.out;
    EXPECT_NE(r.out.find("fenestra-cli: " + (m_dir / "missing.ply").string() + ": cannot open"), std::string::npos) << r.out;
    r = runCli("info " + write("a.laz", "LASF"));
    EXPECT_EQ(r.exitCode, 4) << r.out;
    EXPECT_NE(r.out.find("a.laz: byte 4: file ends inside the LAS header (4 of 227 bytes)"), std::string::npos) << r.out;
    r = runCli("info " + write("bad.xyz", "1 2 3\n4 5\n"));
    EXPECT_EQ(r.exitCode, 4) << r.out;
    EXPECT_NE(r.out.find("bad.xyz: line 2: expected 3 values, found 2"), std::string::npos) << r.out;
}

TEST_F(CliInfo, TumCityGml) {
    const std::string gml = std::string(FENESTRA_SHARED_DATA) + "/tum_lod2/DEBY_LOD2_4959457.gml";
    if (!std::filesystem::exists(gml)) GTEST_SKIP() << "no shared data";
    const CliRun r = runCli("info " + gml + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto j = lastLineJson(r.out);
    EXPECT_EQ(j["faces"], 84);
    EXPECT_EQ(j["labels"]["WallSurface"], 63);
    EXPECT_EQ(j["crs"], "EPSG:25832");
    EXPECT_GT(j["bbox"][0].get<double>(), 690000.0);
}
