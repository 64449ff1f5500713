// PLY point clouds: writer → reader round trips, hand-written big-endian and ASCII files, faces in
// a cloud, global shift, NaN handling, truncated and corrupt files.

#include "io/point_cloud_io.h"
#include "io_test_util.h"

#include <cmath>

using namespace fenestra;
using namespace fenestra::test;

namespace {

PointCloud sampleCloud(std::size_t n, glm::dvec3 origin) {
    PointCloud c;
    c.origin = origin;
    ScalarField cls{"classification", {}};
    for (std::size_t i = 0; i < n; ++i) {
        const float t = static_cast<float>(i);
        c.positions.emplace_back(0.25f * t, 1.5f - 0.125f * t, 0.001f * t);
        c.normals.push_back(glm::normalize(glm::vec3(1.0f, 0.1f * t, 0.5f)));
        c.colors.emplace_back(i % 256, (3 * i) % 256, 255 - i % 256);
        c.intensity.push_back(100.0f + t);
        cls.values.push_back(static_cast<float>(i % 7));
    }
    c.scalars.push_back(cls);
    return c;
}

void expectSameCloud(const PointCloud& a, const PointCloud& b, double tol) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        const glm::dvec3 wa = a.world(i), wb = b.world(i);
        ASSERT_NEAR(wa.x, wb.x, tol) << i;
        ASSERT_NEAR(wa.y, wb.y, tol) << i;
        ASSERT_NEAR(wa.z, wb.z, tol) << i;
    }
    ASSERT_EQ(a.hasNormals(), b.hasNormals());
    ASSERT_EQ(a.hasColors(), b.hasColors());
    ASSERT_EQ(a.hasIntensity(), b.hasIntensity());
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a.hasNormals()) {
            ASSERT_NEAR(glm::length(a.normals[i] - b.normals[i]), 0.0f, 1e-6f);
        }
        if (a.hasColors()) {
            ASSERT_EQ(a.colors[i], b.colors[i]);
        }
        if (a.hasIntensity()) {
            ASSERT_FLOAT_EQ(a.intensity[i], b.intensity[i]);
        }
    }
    ASSERT_EQ(a.scalars.size(), b.scalars.size());
    for (std::size_t s = 0; s < a.scalars.size(); ++s) {
        EXPECT_EQ(a.scalars[s].name, b.scalars[s].name);
        EXPECT_EQ(a.scalars[s].values, b.scalars[s].values);
    }
}

}  // namespace

TEST(PlyPoints, BinaryRoundTripKeepsEveryAttribute) {
    TempDir dir;
    const PointCloud c = sampleCloud(500, glm::dvec3(0.0));
    writePointCloud(dir.file("a.ply"), c);
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("a.ply"), &info);
    EXPECT_EQ(info.format, "PLY binary_little_endian 1.0");
    EXPECT_EQ(r.origin, glm::dvec3(0.0));
    expectSameCloud(c, r, 0.0);
    ASSERT_EQ(info.properties.size(), 11u);
    EXPECT_EQ(info.properties.back(), "classification");
}

TEST(PlyPoints, GeoreferencedCloudKeepsMillimetresThroughDoubleCoordinates) {
    TempDir dir;
    const PointCloud c = sampleCloud(50, glm::dvec3(718727.0, 4295399.0, 121.0));
    writePointCloud(dir.file("geo.ply"), c);
    const std::string bytes = readBytes(dir.file("geo.ply"));
    EXPECT_NE(bytes.find("property double x"), std::string::npos);
    const PointCloud r = readPointCloud(dir.file("geo.ply"));
    // The first point rounded to whole metres.
    EXPECT_EQ(r.origin, glm::round(c.world(0)));
    expectSameCloud(c, r, 1e-4);
    // Without the shift, float positions would be off by centimetres at this magnitude.
    EXPECT_LT(std::abs(r.positions[1].x), 10.0f);
}

TEST(PlyPoints, HandWrittenBigEndianWithDoubleAndUshortColours) {
    TempDir dir;
    std::string s = "ply\nformat binary_big_endian 1.0\ncomment hand made\nelement vertex 3\n"
                    "property double x\nproperty double y\nproperty double z\n"
                    "property ushort red\nproperty ushort green\nproperty ushort blue\n"
                    "property float scalar_Intensity\nproperty int label\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const double xyz[3][3] = {{1.5, 2.5, 3.5}, {-1.0, 0.0, 1e-3}, {100.25, 200.5, -3.0}};
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) appendBE<double>(s, xyz[i][k]);
        appendBE<std::uint16_t>(s, static_cast<std::uint16_t>(65535));
        appendBE<std::uint16_t>(s, static_cast<std::uint16_t>(257 * 10 * i));
        appendBE<std::uint16_t>(s, static_cast<std::uint16_t>(0));
        appendBE<float>(s, 0.5f * static_cast<float>(i));
        appendBE<std::int32_t>(s, -7 * i);
    }
    s.push_back(3);
    for (int i = 0; i < 3; ++i) appendBE<std::int32_t>(s, i);
    writeBytes(dir.file("be.ply"), s);
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("be.ply"), &info);
    EXPECT_EQ(info.format, "PLY binary_big_endian 1.0");
    ASSERT_EQ(r.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_DOUBLE_EQ(r.world(i).x, static_cast<double>(static_cast<float>(xyz[i][0])));
        EXPECT_NEAR(r.world(i).z, xyz[i][2], 1e-6);
        EXPECT_EQ(r.colors[i], glm::u8vec3(255, 10 * i, 0));
        EXPECT_FLOAT_EQ(r.intensity[i], 0.5f * static_cast<float>(i));
    }
    ASSERT_NE(r.scalar("label"), nullptr);
    EXPECT_FLOAT_EQ(r.scalar("label")->values[2], -14.0f);
}

TEST(PlyPoints, AsciiWithFacesAndUnknownProperties) {
    TempDir dir;
    writeBytes(dir.file("a.ply"),
               "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
               "property uchar red\r\nproperty uchar green\r\nproperty uchar blue\r\nproperty float quality\r\n"
               "element face 2\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
               "0 0 0 255 0 0 0.5\r\n1 0 0 0 255 0 0.25\r\n1 1 0 0 0 255 1\r\n0 1 0 9 9 9 nan\r\n3 0 1 2\r\n3 0 2 3\r\n");
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("a.ply"), &info);
    EXPECT_EQ(info.format, "PLY ascii 1.0");
    ASSERT_EQ(r.size(), 4u);
    EXPECT_EQ(r.colors[1], glm::u8vec3(0, 255, 0));
    EXPECT_EQ(r.positions[2], glm::vec3(1, 1, 0));
    ASSERT_NE(r.scalar("quality"), nullptr);
    EXPECT_FLOAT_EQ(r.scalar("quality")->values[1], 0.25f);
    EXPECT_TRUE(std::isnan(r.scalar("quality")->values[3]));  // NaN attributes are kept
}

TEST(PlyPoints, NonFiniteCoordinatesAreDroppedAndCounted) {
    TempDir dir;
    PointCloud c = sampleCloud(10, glm::dvec3(0.0));
    c.positions[3].y = std::nanf("");
    c.positions[7].z = INFINITY;
    writePointCloud(dir.file("nan.ply"), c);
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("nan.ply"), &info);
    EXPECT_EQ(info.droppedPoints, 2u);
    ASSERT_EQ(r.size(), 8u);
    EXPECT_EQ(r.colors[3], c.colors[4]);  // attributes stay aligned with their points
    EXPECT_EQ(r.scalars[0].values[6], c.scalars[0].values[8]);

    writeBytes(dir.file("nan_ascii.ply"),
               "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
               "nan 0 0\n1 2 3\n");
    const PointCloud a = readPointCloud(dir.file("nan_ascii.ply"), &info);
    EXPECT_EQ(info.droppedPoints, 1u);
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(a.positions[0], glm::vec3(1, 2, 3));
}

TEST(PlyPoints, TruncatedBinaryFilesNameTheByteAndTheVertex) {
    TempDir dir;
    const PointCloud c = sampleCloud(1000, glm::dvec3(0.0));
    writePointCloud(dir.file("full.ply"), c);
    const std::string full = readBytes(dir.file("full.ply"));
    const std::size_t header = full.find("end_header\n") + 11;
    const std::size_t stride = (full.size() - header) / 1000;
    for (std::size_t cut : {header + 1, header + stride, header + 437 * stride + 5, full.size() - 1}) {
        const std::string path = dir.file("cut.ply");
        writeBytes(path, full.substr(0, cut));
        const std::string msg = messageOf<ParseError>([&] { readPointCloud(path); });
        EXPECT_NE(msg.find(path + ": byte " + std::to_string(cut) + ": file ends"), std::string::npos) << msg;
        const std::size_t k = (cut - header) / stride;
        EXPECT_NE(msg.find("vertex " + std::to_string(k) + " of 1000"), std::string::npos) << msg;
    }
    for (std::size_t cut : {std::size_t{2}, std::size_t{40}, header - 3}) {
        writeBytes(dir.file("head.ply"), full.substr(0, cut));
        const std::string msg = messageOf<ParseError>([&] { readPointCloud(dir.file("head.ply")); });
        EXPECT_NE(msg.find("head.ply: "), std::string::npos) << msg;
    }
}

TEST(PlyPoints, CorruptAsciiAndHeadersNameTheLine) {
    TempDir dir;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    writeBytes(dir.file("bad.ply"), head + "0 0 0\n1 x 1\n2 2 2\n");
    std::string msg = messageOf<ParseError>([&] { readPointCloud(dir.file("bad.ply")); });
    EXPECT_NE(msg.find("bad.ply: line 9: 'x' is not a number (in vertex 1 of 3)"), std::string::npos) << msg;
    writeBytes(dir.file("short.ply"), head + "0 0 0\n1 1 1\n2 2\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("short.ply")); });
    EXPECT_NE(msg.find("short.ply: line 10: file ends inside vertex 2 of 3"), std::string::npos) << msg;
    writeBytes(dir.file("type.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("type.ply")); });
    EXPECT_NE(msg.find("type.ply: line 4: unknown property type 'flot'"), std::string::npos) << msg;
    writeBytes(dir.file("noxyz.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nend_header\n1\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("noxyz.ply")); });
    EXPECT_NE(msg.find("no x, y and z"), std::string::npos) << msg;
    writeBytes(dir.file("notply.ply"), "hello\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("notply.ply")); });
    EXPECT_NE(msg.find("not a PLY file"), std::string::npos) << msg;
}

TEST(PlyPoints, MissingFileAndUnknownExtension) {
    TempDir dir;
    EXPECT_NE(messageOf<IoError>([&] { readPointCloud(dir.file("none.ply")); }).find("none.ply: cannot open"), std::string::npos);
    writeBytes(dir.file("x.e57"), "x");
    EXPECT_NE(messageOf<UnsupportedError>([&] { readPointCloud(dir.file("x.e57")); }).find("unknown point-cloud extension"),
              std::string::npos);
    EXPECT_NE(messageOf<UnsupportedError>([&] { writePointCloud(dir.file("x.las"), PointCloud{}); }).find("cannot write"),
              std::string::npos);
}

TEST(PlyPoints, FailedReadLeavesInfoUntouched) {
    TempDir dir;
    writeBytes(dir.file("bad.ply"), "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n");
    PointCloudFileInfo info;
    info.format = "before";
    EXPECT_THROW(readPointCloud(dir.file("bad.ply"), &info), ParseError);
    EXPECT_EQ(info.format, "before");
}

TEST(PlyPoints, ElementsBeforeVertexAndListsInsideVertexTakeTheGenericPath) {
    TempDir dir;
    std::string s = "ply\nformat binary_little_endian 1.0\nelement camera 2\nproperty list uchar float view\n"
                    "element vertex 3\nproperty float x\nproperty list uchar int neighbours\nproperty float y\nproperty float z\n"
                    "property ushort red\nproperty ushort green\nproperty ushort blue\nend_header\n";
    for (int cam = 0; cam < 2; ++cam) {
        s.push_back(2);
        appendLE<float>(s, 1.0f);
        appendLE<float>(s, 2.0f);
    }
    for (int i = 0; i < 3; ++i) {
        appendLE<float>(s, static_cast<float>(i));
        s.push_back(static_cast<char>(i));
        for (int k = 0; k < i; ++k) appendLE<std::int32_t>(s, k);
        appendLE<float>(s, 10.0f + static_cast<float>(i));
        appendLE<float>(s, -1.0f);
        appendLE<std::uint16_t>(s, 65535);
        appendLE<std::uint16_t>(s, static_cast<std::uint16_t>(257 * 100));
        appendLE<std::uint16_t>(s, 0);
    }
    writeBytes(dir.file("g.ply"), s);
    PointCloudFileInfo info;
    const PointCloud c = readPointCloud(dir.file("g.ply"), &info);
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c.positions[2], glm::vec3(2.0f, 12.0f, -1.0f));
    EXPECT_EQ(c.colors[1], glm::u8vec3(255, 100, 0));
    EXPECT_EQ(info.properties, (std::vector<std::string>{"x", "y", "z", "red", "green", "blue"}));
    writeBytes(dir.file("gcut.ply"), s.substr(0, s.size() - 3));
    const std::string msg = messageOf<ParseError>([&] { readPointCloud(dir.file("gcut.ply")); });
    EXPECT_NE(msg.find("file ends inside vertex 2 of 3"), std::string::npos) << msg;
}
