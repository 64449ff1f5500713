// PCD written by hand: ASCII and binary, packed rgb, multi-count fields, NaN points of organised
// clouds, binary_compressed refusal, truncation.

#include "io/point_cloud_io.h"
#include "io_test_util.h"

using namespace fenestra;
using namespace fenestra::test;

namespace {

float packedRgb(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const std::uint32_t bits = (std::uint32_t(r) << 16) | (std::uint32_t(g) << 8) | b;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

std::string header(const std::string& fields, const std::string& size, const std::string& type, const std::string& count,
                   std::size_t w, std::size_t h, const std::string& data) {
    return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type +
           "\nCOUNT " + count + "\nWIDTH " + std::to_string(w) + "\nHEIGHT " + std::to_string(h) +
           "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(w * h) + "\nDATA " + data + "\n";
}

}  // namespace

TEST(Pcd, AsciiWithIntensityAndNormals) {
    TempDir dir;
    writeBytes(dir.file("a.pcd"), header("x y z intensity normal_x normal_y normal_z", "4 4 4 4 4 4 4", "F F F F F F F",
                                         "1 1 1 1 1 1 1", 3, 1, "ascii") +
                                      "1 2 3 10 0 0 1\n4 5 6 20 0 1 0\n7 8 9 30 1 0 0\n");
    PointCloudFileInfo info;
    const PointCloud c = readPointCloud(dir.file("a.pcd"), &info);
    EXPECT_EQ(info.format, "PCD ascii");
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c.positions[2], glm::vec3(7, 8, 9));
    EXPECT_EQ(c.intensity[1], 20.0f);
    EXPECT_EQ(c.normals[1], glm::vec3(0, 1, 0));
}

TEST(Pcd, BinaryWithPackedRgbMultiCountAndNanPoints) {
    TempDir dir;
    std::string s = header("x y z rgb label hist", "4 4 4 4 2 4", "F F F F U F", "1 1 1 1 1 2", 2, 2, "binary");
    for (int i = 0; i < 4; ++i) {
        appendLE<float>(s, i == 2 ? std::nanf("") : 0.5f * static_cast<float>(i));
        appendLE<float>(s, 1.0f);
        appendLE<float>(s, -2.0f);
        appendLE<float>(s, packedRgb(static_cast<std::uint8_t>(10 * i), 200, 7));
        appendLE<std::uint16_t>(s, static_cast<std::uint16_t>(1000 + i));
        appendLE<float>(s, 0.25f * static_cast<float>(i));
        appendLE<float>(s, 42.0f);
    }
    writeBytes(dir.file("b.pcd"), s);
    PointCloudFileInfo info;
    const PointCloud c = readPointCloud(dir.file("b.pcd"), &info);
    EXPECT_EQ(info.format, "PCD binary");
    EXPECT_EQ(info.droppedPoints, 1u);
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c.colors[2], glm::u8vec3(30, 200, 7));  // the fourth point, after the NaN one
    ASSERT_NE(c.scalar("label"), nullptr);
    EXPECT_EQ(c.scalar("label")->values[2], 1003.0f);
    ASSERT_NE(c.scalar("hist_1"), nullptr);
    EXPECT_EQ(c.scalar("hist_1")->values[0], 42.0f);
    EXPECT_EQ(c.scalar("hist_0")->values[1], 0.25f);

    // Truncated: byte and point named.
    const std::size_t cut = s.size() - 10;
    writeBytes(dir.file("t.pcd"), s.substr(0, cut));
    const std::string msg = messageOf<ParseError>([&] { readPointCloud(dir.file("t.pcd")); });
    EXPECT_NE(msg.find("t.pcd: byte " + std::to_string(cut) + ": file ends inside point 3 of 4"), std::string::npos) << msg;
}

TEST(Pcd, CompressedIsUnsupportedAndBadHeadersNameTheLine) {
    TempDir dir;
    writeBytes(dir.file("c.pcd"), header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "binary_compressed") + "xxxxxxxx");
    EXPECT_NE(messageOf<UnsupportedError>([&] { readPointCloud(dir.file("c.pcd")); }).find("c.pcd: PCD DATA binary_compressed is not supported"),
              std::string::npos);
    writeBytes(dir.file("d.pcd"), "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\n");
    EXPECT_NE(messageOf<ParseError>([&] { readPointCloud(dir.file("d.pcd")); }).find("d.pcd: line 3: SIZE lists 2 entries for 3 fields"),
              std::string::npos);
    writeBytes(dir.file("e.pcd"), header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "ascii") + "1 2 3\n4 5\n");
    EXPECT_NE(messageOf<ParseError>([&] { readPointCloud(dir.file("e.pcd")); }).find("e.pcd: line 13: expected 3 values, found 2"),
              std::string::npos);
    // A COUNT no field has (found by fuzz_pcd: the reader named 8e17 columns and ran out of memory),
    // and a COUNT of 0, name the field and the line.
    writeBytes(dir.file("f.pcd"), header("x y z i", "4 4 4 4", "F F F F", "1 1 1 829924277581757", 1, 1, "ascii") + "1 2 3 4\n");
    EXPECT_NE(messageOf<ParseError>([&] { readPointCloud(dir.file("f.pcd")); }).find("f.pcd: line 6: PCD COUNT of field 'i' is 829924277581757, expected 1 to 4096"),
              std::string::npos);
    writeBytes(dir.file("g.pcd"), header("x y z", "4 4 4", "F F F", "1 0 1", 1, 1, "ascii") + "1 2 3\n");
    EXPECT_NE(messageOf<ParseError>([&] { readPointCloud(dir.file("g.pcd")); }).find("PCD COUNT of field 'y' is 0"), std::string::npos);
}
