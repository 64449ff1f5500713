// The 2.5-D photo model as a textured glTF binary (issue 13): exportGlb / export-obj X.glb. The GLB
// is read back here by hand (header, JSON chunk, BIN chunk: glTF 2.0 §4.4), not through the writer's
// tinygltf, and checked by the Khronos validator.

#include "algo/algo_actions.h"
#include "algo/photo/facade_export.h"
#include "io/image_io.h"
#include "model/actions/script.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include "common/city_validators.h"
#include "common/oracles.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>

using namespace fenestra;
using fenestra::test::TempDir;

namespace {

// 400 × 300 px wall (grey-beige) with one dark window [100, 200) × [80, 180) whose top-left pixel
// (100, 80) is pure red: the "known façade pixel" the texcoords must find.
std::string writeFacadeImage(const TempDir& d) {
    ImageRgb8 img(400, 300);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const bool win = x >= 100 && x < 200 && y >= 80 && y < 180;
            std::uint8_t* p = img.at(x, y);
            p[0] = win ? 40 : 200, p[1] = win ? 60 : 190, p[2] = win ? 90 : 170;
        }
    std::uint8_t* corner = img.at(100, 80);
    corner[0] = 255, corner[1] = 0, corner[2] = 0;
    const std::string path = d.file("facade.png");
    saveImage(path, img);
    return path;
}

const char* const kSplits =
    "split 0 dir=h at=80\nsplit 0/1 dir=h at=180\nsplit 0/1/0 dir=v at=100\nsplit 0/1/0/1 dir=v at=200\n";

struct Glb {
    nlohmann::json json;
    std::string bin;
    // Accessor `a` as floats (FLOAT components only), or as uint32 (UNSIGNED_INT).
    std::vector<float> floats(int a) const {
        const auto& acc = json["accessors"][a];
        const auto& bv = json["bufferViews"][acc["bufferView"].get<int>()];
        const std::size_t n = acc["count"].get<std::size_t>() * (acc["type"] == "VEC3" ? 3 : acc["type"] == "VEC2" ? 2 : 1);
        EXPECT_EQ(acc["componentType"], 5126);
        std::vector<float> out(n);
        std::memcpy(out.data(), bin.data() + bv.value("byteOffset", 0) + acc.value("byteOffset", 0), n * sizeof(float));
        return out;
    }
    std::vector<std::uint32_t> uints(int a) const {
        const auto& acc = json["accessors"][a];
        const auto& bv = json["bufferViews"][acc["bufferView"].get<int>()];
        EXPECT_EQ(acc["componentType"], 5125);
        std::vector<std::uint32_t> out(acc["count"].get<std::size_t>());
        std::memcpy(out.data(), bin.data() + bv.value("byteOffset", 0) + acc.value("byteOffset", 0), out.size() * 4);
        return out;
    }
};

Glb readGlb(const std::string& path) {
    const std::string bytes = readFile(path);
    Glb g;
    auto u32 = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, bytes.data() + at, 4);
        return v;
    };
    EXPECT_EQ(bytes.substr(0, 4), "glTF");
    EXPECT_EQ(u32(4), 2u);
    EXPECT_EQ(u32(8), bytes.size());
    const std::uint32_t jsonLen = u32(12);
    EXPECT_EQ(u32(16), 0x4E4F534Au);  // "JSON"
    g.json = nlohmann::json::parse(bytes.substr(20, jsonLen));
    const std::size_t binAt = 20 + jsonLen;
    EXPECT_EQ(u32(binAt + 4), 0x004E4942u);  // "BIN\0"
    g.bin = bytes.substr(binAt + 8, u32(binAt));
    return g;
}

}  // namespace

TEST(FacadeGlb, TexcoordsMapTheWindowCornerPixelAndTheEmbeddedPhotoIsTheSource) {
    TempDir d;
    writeFacadeImage(d);
    Session s;
    const ActionRegistry r = makeStandardActions();
    // Rows [0,80) | [80,180) [180,300), the window row's columns [0,100) | [100,200) [200,400): the
    // window cell 0/1/0/1/0 recessed by 10 px (0.2 m at 2 cm per pixel).
    runScript(r, s,
              parseScript("open-image facade.png metres-per-pixel=0.02\n" + std::string(kSplits) +
                          "set 0/1/0/1/0 depth=-10 class=window\n"
                          "export-obj model.glb\n",
                          "t", d.path().string()),
              "t");
    const Glb g = readGlb(d.file("model.glb"));
    ASSERT_EQ(g.json["meshes"].size(), 1u);
    const auto& prim = g.json["meshes"][0]["primitives"][0];
    const std::vector<float> pos = g.floats(prim["attributes"]["POSITION"].get<int>());
    const std::vector<float> uv = g.floats(prim["attributes"]["TEXCOORD_0"].get<int>());
    const std::vector<std::uint32_t> idx = g.uints(prim["indices"].get<int>());
    ASSERT_EQ(pos.size() / 3, uv.size() / 2);
    // The same quads as the OBJ export (5 fronts, the 4 reveals around the window, the skirt where
    // leaves meet the façade border), two triangles and four vertices each.
    const ObjExportStats obj = exportObj(s.document(), d.file("model.obj"));
    EXPECT_EQ(idx.size(), obj.faces * 6);
    EXPECT_EQ(pos.size() / 3, obj.faces * 4);

    // The window's front face at depth -0.2 m: its top-left corner is pixel (100, 80) → metres
    // (2.0, (300 - 80) * 0.02 = 4.4, -0.2), texcoord (100 / 400, 80 / 300) in glTF's top-left origin.
    int found = 0;
    for (std::size_t v = 0; v < pos.size() / 3; ++v) {
        if (std::abs(pos[3 * v] - 2.0f) > 1e-5f || std::abs(pos[3 * v + 1] - 4.4f) > 1e-5f || std::abs(pos[3 * v + 2] + 0.2f) > 1e-5f) continue;
        ++found;
        EXPECT_NEAR(uv[2 * v], 100.0 / 400.0, 1e-6);
        EXPECT_NEAR(uv[2 * v + 1], 80.0 / 300.0, 1e-6);
    }
    // The front quad plus the two reveals meeting at that corner (left and top) each have a vertex there.
    EXPECT_EQ(found, 3);

    // The texture is the photo itself (PNG, lossless), and the texel under that texcoord is the red corner.
    ASSERT_EQ(g.json["images"].size(), 1u);
    EXPECT_EQ(g.json["images"][0]["mimeType"], "image/png");
    const auto& bv = g.json["bufferViews"][g.json["images"][0]["bufferView"].get<int>()];
    writeFileAtomically(d.file("embedded.png"), g.bin.substr(bv.value("byteOffset", 0), bv["byteLength"].get<std::size_t>()));
    const ImageRgb8 tex = loadImage(d.file("embedded.png"));
    const ImageRgb8 src = loadImage(d.file("facade.png"));
    ASSERT_EQ(tex.width, 400);
    ASSERT_EQ(tex.height, 300);
    EXPECT_EQ(tex.data, src.data);
    const int px = static_cast<int>(100.0 / 400.0 * tex.width), py = static_cast<int>(80.0 / 300.0 * tex.height);
    EXPECT_EQ(tex.at(px, py)[0], 255);
    EXPECT_EQ(tex.at(px, py)[1], 0);
    const auto& mat = g.json["materials"][prim["material"].get<int>()];
    EXPECT_EQ(mat["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
}

TEST(FacadeGlb, KhronosValidatorFindsNoErrors) {
    FENESTRA_ORACLE_OR_SKIP(validator, "gltf-validator");
    TempDir d;
    writeFacadeImage(d);
    Session s;
    const ActionRegistry r = makeStandardActions();
    runScript(r, s,
              parseScript("open-image facade.png metres-per-pixel=0.02\n"
                          + std::string(kSplits) + "set 0/1/0/1/0 depth=-10\nset 0/0 depth=4\n"
                          "export-obj model.GLB\n",
                          "t", d.path().string()),
              "t");
    const auto v = fenestra::test::gltfValidate(d.file("model.GLB"));
    EXPECT_EQ(v.exitCode, 0) << v.output;
    EXPECT_NE(v.output.find("\"errors\":0"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("\"warnings\":0"), std::string::npos) << v.output;
}

TEST(FacadeGlb, UnknownExtensionAndMissingImageAreRefusedByName) {
    TempDir d;
    writeFacadeImage(d);
    Session s;
    const ActionRegistry r = makeStandardActions();
    runScript(r, s, parseScript("open-image facade.png\n", "t", d.path().string()), "t");
    try {
        exportFacadeModel(s.document(), d.file("model.fbx"));
        FAIL() << "no error for .fbx";
    } catch (const UnsupportedError& e) {
        EXPECT_NE(std::string(e.what()).find("model.fbx"), std::string::npos) << e.what();
    }
    std::filesystem::remove(d.file("facade.png"));
    EXPECT_THROW(exportFacadeModel(s.document(), d.file("model.glb")), IoError);
    EXPECT_FALSE(std::filesystem::exists(d.file("model.glb")));
}
