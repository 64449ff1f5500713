// Ground truth and coarse mesh of the synthetic scanner, and the bundled sample in assets/scans/.

#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "algo/synth/synth_geometry.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>

using namespace fenestra;
using namespace fenestra::synth;

namespace {

BuildingSpec placedBuilding() {
    BuildingSpec s = defaultBuilding();
    s.origin = {512345.0, 5401234.0, 87.5};
    s.yawDeg = -20.0;
    return s;
}

glm::dvec3 vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// The settings the bundled sample was made with:
//   fenestra-cli synth --out-dir assets/scans --points 50000 --sigma 0.02 --seed 1 --occluders paper
SynthSettings sampleSettings() {
    SynthSettings s;
    s.scan.targetPoints = 50000;
    s.scan.sigma = 0.02;
    s.scan.seed = 1;
    s.occluders = OccluderPreset::Paper;
    return s;
}

}  // namespace

TEST(SynthTruth, CoarseMeshIsAClosedBoxWithOutwardNormals) {
    const BuildingSpec spec = placedBuilding();
    const Mesh m = coarseMesh(spec);
    ASSERT_EQ(m.vertices.size(), 8u);
    ASSERT_EQ(m.faces.size(), 6u);
    EXPECT_EQ(m.faceLabels[4], "RoofSurface");
    // Closed and consistently oriented: every directed edge once, its reverse once.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const auto& f : m.faces)
        for (std::size_t i = 0; i < f.size(); ++i) ++edges[{f[i], f[(i + 1) % f.size()]}];
    for (const auto& [e, n] : edges) {
        EXPECT_EQ(n, 1);
        EXPECT_EQ(edges.count({e.second, e.first}), 1u);
    }
    glm::dvec3 centroid{0.0};
    for (const auto& v : m.vertices) centroid += v / 8.0;
    double volume = 0.0;
    for (std::size_t fi = 0; fi < m.faces.size(); ++fi) {
        const auto& f = m.faces[fi];
        glm::dvec3 n{0.0}, c{0.0};  // Newell normal
        for (std::size_t i = 0; i < f.size(); ++i) {
            const glm::dvec3 a = m.vertices[f[i]], b = m.vertices[f[(i + 1) % f.size()]];
            n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
            c += a / static_cast<double>(f.size());
        }
        EXPECT_GT(glm::dot(n, c - centroid), 0.0) << "face " << fi;
        volume += glm::dot(c, n) / 3.0;  // n has length 2·area … halved below
        if (fi < 4) {
            const WallFrame wf = scanWallFrame(spec, static_cast<int>(fi));
            EXPECT_NEAR(glm::dot(glm::normalize(n), wf.normal), 1.0, 1e-12);
        }
    }
    EXPECT_NEAR(0.5 * volume, spec.width * spec.depth * spec.height(), 1e-6);
}

TEST(SynthTruth, TruthJsonDescribesTheBuildingInTheScanFrame) {
    const BuildingSpec spec = placedBuilding();
    SynthSettings st;
    st.scan.targetPoints = 30000;
    st.occluders = OccluderPreset::Paper;
    const SynthOutput out = synthesize(spec, st);
    const nlohmann::json t = nlohmann::json::parse(out.truthJson);
    EXPECT_EQ(t["format"], "fenestra-synthetic-truth");
    EXPECT_EQ(t["scan"]["points"].get<std::size_t>(), out.scan.cloud.size());
    std::size_t sum = 0;
    for (const auto& [k, v] : t["scan"]["countPerClass"].items()) sum += v.get<std::size_t>();
    EXPECT_EQ(sum, out.scan.cloud.size());
    ASSERT_EQ(t["walls"].size(), 4u);
    const glm::dvec3 centre = BuildingPlacement(spec).toScan({spec.width / 2, spec.depth / 2, spec.height() / 2});
    for (int w = 0; w < 4; ++w) {
        const auto& wj = t["walls"][static_cast<std::size_t>(w)];
        const glm::dvec3 o = vec(wj["origin"]), u = vec(wj["u"]), v = vec(wj["v"]), n = vec(wj["normal"]);
        EXPECT_NEAR(glm::length(glm::cross(u, v) - n), 0.0, 1e-12);
        EXPECT_NEAR(glm::dot(u, v), 0.0, 1e-12);
        EXPECT_GT(glm::dot(o + 0.5 * wj["width"].get<double>() * u - centre, n), 0.0);  // outward
        EXPECT_EQ(wj["floorLines"].get<std::vector<double>>(), spec.floorLines());
    }
    const auto& front = t["walls"][0];
    EXPECT_EQ(front["windows"].size(), 29u);
    EXPECT_EQ(front["doors"].size(), 1u);
    EXPECT_EQ(front["balconies"].size(), 6u);
    const auto lines = front["columnLines"].get<std::vector<double>>();
    ASSERT_EQ(lines.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(lines[i], 4.0 * static_cast<double>(i + 1), 1e-9);
    // Every grid window knows its floor and column.
    for (const auto& win : front["windows"]) {
        EXPECT_GE(win["floor"].get<int>(), 0);
        EXPECT_GE(win["column"].get<int>(), 0);
    }
    EXPECT_NEAR(front["occlusion"]["occludedFraction"].get<double>(), 0.25, 0.01);
    EXPECT_FALSE(front["occlusion"]["regions"].empty());
    EXPECT_EQ(front["occlusion"]["mask"].size(), static_cast<std::size_t>(front["occlusion"]["rows"].get<int>()));
    EXPECT_EQ(t["occluders"].size(), 5u);

    // The spec embedded in the truth (with the preset's occluders) reproduces the scan exactly.
    const BuildingSpec again = buildingSpecFromJson(t["spec"].dump(), "truth spec");
    SynthSettings st2 = st;
    st2.occluders = OccluderPreset::Spec;
    const SynthOutput out2 = synthesize(again, st2);
    EXPECT_TRUE(out2.scan.cloud.positions == out.scan.cloud.positions);
}

TEST(SynthTruth, WindowRectanglesMatchTheHolesInTheCloud) {
    // Truth rectangles mapped to the scan frame: the cloud has wall points just outside each fully
    // visible front window and none inside it.
    const BuildingSpec spec = placedBuilding();
    SynthSettings st;
    st.scan.targetPoints = 200000;
    const SynthOutput out = synthesize(spec, st);
    const nlohmann::json t = nlohmann::json::parse(out.truthJson);
    const auto& front = t["walls"][0];
    const glm::dvec3 o = vec(front["origin"]), u = vec(front["u"]), v = vec(front["v"]), n = vec(front["normal"]);
    const auto& cls = out.scan.cloud.scalar("class")->values;
    std::size_t inside = 0, around = 0;
    const auto& win = front["windows"][0];  // floor 1, column 0: no balcony in front
    const double u0 = win["u"], v0 = win["v"], w = win["width"], h = win["height"];
    for (std::size_t i = 0; i < out.scan.cloud.size(); ++i) {
        if (cls[i] != 0.0f) continue;
        const glm::dvec3 d = out.scan.cloud.world(i) - o;
        const double pu = glm::dot(d, u), pv = glm::dot(d, v), pn = glm::dot(d, n);
        if (std::abs(pn) > 1e-3) continue;
        if (pu > u0 && pu < u0 + w && pv > v0 && pv < v0 + h) ++inside;
        else if (pu > u0 - 0.3 && pu < u0 + w + 0.3 && pv > v0 - 0.3 && pv < v0 + h + 0.3) ++around;
    }
    EXPECT_EQ(inside, 0u);
    EXPECT_GT(around, 50u);
}

TEST(SynthTruth, BundledSampleIsReproduced) {
    const std::filesystem::path dir = std::filesystem::path(FENESTRA_SOURCE_DIR) / "assets" / "scans";
    ASSERT_TRUE(std::filesystem::exists(dir / "truth.json")) << "assets/scans/truth.json is missing";
    const SynthOutput out = synthesize(defaultBuilding(), sampleSettings());
    const char* regenerate =
        "regenerate: fenestra-cli synth --out-dir assets/scans --points 50000 --sigma 0.02 --seed 1 --occluders paper";
    EXPECT_TRUE(out.truthJson == readFile((dir / "truth.json").string())) << "assets/scans/truth.json differs; " << regenerate;

    const std::filesystem::path tmp = std::filesystem::temp_directory_path() / "fenestra_synth_sample";
    std::filesystem::create_directories(tmp);
    writePointCloud((tmp / "scan.ply").string(), out.scan.cloud);
    writeMesh((tmp / "coarse.obj").string(), out.coarse);
    const std::string ply = readFile((dir / "scan.ply").string());
    EXPECT_LT(ply.size(), 2u * 1024u * 1024u);
    EXPECT_TRUE(readFile((tmp / "scan.ply").string()) == ply) << "assets/scans/scan.ply differs; " << regenerate;
    EXPECT_TRUE(readFile((tmp / "coarse.obj").string()) == readFile((dir / "coarse.obj").string()))
        << "assets/scans/coarse.obj differs; " << regenerate;

    // And the committed cloud reads back with its labels.
    const PointCloud cloud = readPointCloud((dir / "scan.ply").string());
    ASSERT_EQ(cloud.size(), out.scan.cloud.size());
    ASSERT_NE(cloud.scalar("class"), nullptr);
    ASSERT_NE(cloud.scalar("wall"), nullptr);
    EXPECT_TRUE(cloud.scalar("class")->values == out.scan.cloud.scalar("class")->values);
}
