// LAS: files written by the test helper (scale/offset, every colour format, extra bytes with
// normals), truncation, a compressed bit without a LASzip VLR.

#include "io/point_cloud_io.h"
#include "las_test_writer.h"

using namespace fenestra;
using namespace fenestra::test;

namespace {

LasSpec sampleSpec(int minor, int format, std::size_t n) {
    LasSpec s;
    s.minor = minor;
    s.format = format;
    s.scale = glm::dvec3(0.001, 0.001, 0.0005);
    s.offset = glm::dvec3(690000.0, 5336000.0, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        s.points.emplace_back(690123.456 + 0.01 * static_cast<double>(i), 5336789.012 - 0.002 * static_cast<double>(i),
                              520.5 + 0.0005 * static_cast<double>(i));
        s.intensity.push_back(static_cast<std::uint16_t>(100 * i));
        s.rgb.push_back({static_cast<std::uint16_t>(257 * (i % 256)), 65535, 0});
        s.classification.push_back(static_cast<std::uint8_t>(i % 20));
    }
    return s;
}

}  // namespace

TEST(Las, EveryPointFormatReadsCoordinatesIntensityAndColour) {
    TempDir dir;
    for (int minor : {2, 3, 4})
        for (int format = 0; format <= 10; ++format) {
            if (minor < 4 && format > 5) continue;
            const LasSpec spec = sampleSpec(minor, format, 64);
            std::string name = "f";  // appended piecewise: "lit" + std::string trips GCC 12's -Wrestrict
            name += std::to_string(minor) + "_" + std::to_string(format) + ".las";
            const std::string path = dir.file(name);
            writeBytes(path, makeLas(spec));
            PointCloudFileInfo info;
            const PointCloud c = readPointCloud(path, &info);
            EXPECT_EQ(info.format, "LAS 1." + std::to_string(minor) + " format " + std::to_string(format));
            ASSERT_EQ(c.size(), spec.points.size());
            // The global shift is the header's bounding-box minimum rounded to whole metres.
            EXPECT_EQ(c.origin, glm::round(spec.points.back() * glm::dvec3(0, 1, 0) + spec.points.front() * glm::dvec3(1, 0, 1)));
            for (std::size_t i = 0; i < c.size(); ++i) {
                ASSERT_NEAR(c.world(i).x, spec.points[i].x, 1e-4);
                ASSERT_NEAR(c.world(i).y, spec.points[i].y, 1e-4);
                ASSERT_NEAR(c.world(i).z, spec.points[i].z, 1e-4);
                ASSERT_EQ(c.intensity[i], spec.intensity[i]);
            }
            ASSERT_NE(c.scalar("classification"), nullptr);
            EXPECT_EQ(c.scalar("classification")->values[13], 13.0f);
            EXPECT_EQ(c.scalar("return_number")->values[0], 1.0f);
            EXPECT_EQ(c.scalar("number_of_returns")->values[0], 2.0f);
            const bool rgb = format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
            ASSERT_EQ(c.hasColors(), rgb) << format;
            if (rgb) {
                EXPECT_EQ(c.colors[10], glm::u8vec3(10, 255, 0));  // 16-bit → 8-bit
            }
            EXPECT_EQ(c.scalar("gps_time") != nullptr, format == 1 || format >= 3);
        }
}

TEST(Las, EightBitColoursStoredIn16BitsAreKept) {
    TempDir dir;
    LasSpec spec = sampleSpec(2, 2, 10);
    for (std::size_t i = 0; i < spec.rgb.size(); ++i) spec.rgb[i] = {static_cast<std::uint16_t>(i * 20), 7, 255};
    writeBytes(dir.file("c.las"), makeLas(spec));
    const PointCloud c = readPointCloud(dir.file("c.las"));
    EXPECT_EQ(c.colors[3], glm::u8vec3(60, 7, 255));
}

TEST(Las, ExtraBytesBecomeScalarsAndNormals) {
    TempDir dir;
    LasSpec spec = sampleSpec(4, 6, 30);
    LasExtraDim nx{"NormalX", 9, 0.0, {}}, ny{"NormalY", 9, 0.0, {}}, nz{"NormalZ", 9, 0.0, {}};
    LasExtraDim refl{"Reflectance", 4, 0.01, {}}, dev{"Deviation", 10, 0.0, {}};
    for (std::size_t i = 0; i < 30; ++i) {
        const glm::dvec3 n = glm::normalize(glm::dvec3(1.0, 0.1 * static_cast<double>(i), 0.3));
        nx.values.push_back(n.x);
        ny.values.push_back(n.y);
        nz.values.push_back(n.z);
        refl.values.push_back(-500.0 + 10.0 * static_cast<double>(i));  // stored value, scale 0.01
        dev.values.push_back(1e-3 * static_cast<double>(i));
    }
    spec.extras = {refl, nx, ny, nz, dev};
    writeBytes(dir.file("e.las"), makeLas(spec));
    PointCloudFileInfo info;
    const PointCloud c = readPointCloud(dir.file("e.las"), &info);
    ASSERT_EQ(c.size(), 30u);
    ASSERT_TRUE(c.hasNormals());
    for (std::size_t i = 0; i < 30; ++i) {
        EXPECT_NEAR(c.normals[i].x, nx.values[i], 1e-6);
        EXPECT_NEAR(c.normals[i].y, ny.values[i], 1e-6);
        EXPECT_NEAR(c.normals[i].z, nz.values[i], 1e-6);
    }
    ASSERT_NE(c.scalar("Reflectance"), nullptr);
    EXPECT_NEAR(c.scalar("Reflectance")->values[3], (-500.0 + 30.0) * 0.01, 1e-5);
    ASSERT_NE(c.scalar("Deviation"), nullptr);
    EXPECT_NEAR(c.scalar("Deviation")->values[29], 0.029, 1e-7);
    EXPECT_EQ(c.scalar("NormalX"), nullptr);  // used as normals, not duplicated as scalars
    EXPECT_NE(std::find(info.properties.begin(), info.properties.end(), "NormalZ"), info.properties.end());
}

TEST(Las, TruncatedFilesNameTheByteAndThePoint) {
    TempDir dir;
    const LasSpec spec = sampleSpec(2, 3, 100);
    const std::string full = makeLas(spec);
    const std::size_t start = full.size() - 100 * 34;
    for (std::size_t cut : {start + 1, start + 34 * 57, full.size() - 1}) {
        writeBytes(dir.file("t.las"), full.substr(0, cut));
        const std::string msg = messageOf<ParseError>([&] { readPointCloud(dir.file("t.las")); });
        EXPECT_NE(msg.find("t.las: byte " + std::to_string(cut) + ": file ends"), std::string::npos) << msg;
        EXPECT_NE(msg.find("point " + std::to_string((cut - start) / 34) + " of 100"), std::string::npos) << msg;
    }
    writeBytes(dir.file("h.las"), full.substr(0, 100));
    EXPECT_NE(messageOf<ParseError>([&] { readPointCloud(dir.file("h.las")); }).find("h.las: byte 100: file ends inside the LAS header"),
              std::string::npos);
    writeBytes(dir.file("x.las"), "PLY junk");
    EXPECT_NE(messageOf<ParseError>([&] { readPointCloud(dir.file("x.las")); }).find("no LASF signature"), std::string::npos);
}

TEST(Las, CompressedBitWithoutLaszipVlrIsRefused) {
    TempDir dir;
    const LasSpec spec = sampleSpec(2, 1, 5);
    // An uncompressed LAS named .laz is read as what it is.
    writeBytes(dir.file("a.laz"), makeLas(spec));
    EXPECT_EQ(readPointCloud(dir.file("a.laz")).size(), 5u);
    LasSpec compressed = spec;
    compressed.compressedBit = true;  // claims LAZ but has no LASzip VLR: nothing says how to decode it
    writeBytes(dir.file("renamed.las"), makeLas(compressed));
    EXPECT_NE(messageOf<UnsupportedError>([&] { readPointCloud(dir.file("renamed.las")); })
                  .find("renamed.las: no LASzip VLR (user id 'laszip encoded', record 22204): not a LAZ file"),
              std::string::npos);
}
