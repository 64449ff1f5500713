// fenestra-cli export --out X.glb: the 2.5-D model as a textured glTF binary, chosen by extension
// (issue 13); the texcoords and the embedded photo are checked in tests/algo/test_facade_glb.cpp.

#include "cli_runner.h"

#include "common/city_validators.h"
#include "common/oracles.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace fenestra::test;
namespace fs = std::filesystem;

TEST(CliExport, OutGlbWritesAValidTexturedModelAndAnUnknownExtensionIsRefused) {
    TempDir d;
    fs::copy_file(std::string(FENESTRA_SOURCE_DIR) + "/assets/facade_sample.png", d.file("facade.png"));
    std::ofstream(d.file("s.txt")) << "open-image facade.png\nsplit 0 dir=h rel=0.5\nset 0/1 depth=-20 class=wall\n";
    ASSERT_EQ(runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt")).exitCode, 0);
    const CliResult e = runCli("export " + d.file("p.fenestra") + " --out " + d.file("m.glb"));
    ASSERT_EQ(e.exitCode, 0) << e.output;
    // Two leaves: two fronts, the four reveals of the recessed half, no skirt at z = 0 … same as --obj.
    EXPECT_NE(e.output.find("(2 leaves, 6 faces, 24 vertices)"), std::string::npos) << e.output;
    // The 1024 x 768 sample embedded as PNG makes the file larger than its geometry alone (~1 kB).
    EXPECT_GT(fs::file_size(d.file("m.glb")), fs::file_size(d.file("facade.png")) / 2);

    const CliResult bad = runCli("export " + d.file("p.fenestra") + " --out " + d.file("m.fbx"));
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.output.find("m.fbx"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find(".glb"), std::string::npos) << bad.output;  // says what it can write
    EXPECT_FALSE(fs::exists(d.file("m.fbx")));

    FENESTRA_ORACLE_OR_SKIP(validator, "gltf-validator");
    const auto v = gltfValidate(d.file("m.glb"));
    EXPECT_EQ(v.exitCode, 0) << v.output;
    EXPECT_NE(v.output.find("\"errors\":0"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("\"warnings\":0"), std::string::npos) << v.output;
}
