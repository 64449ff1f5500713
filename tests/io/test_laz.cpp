// LAZ codec: the arithmetic coder and integer compressor (round trips), decoding the shared LAZ
// files to LASzip's SHA-256 and against their uncompressed twins, refusal of item version 4, our
// writer's files checked by laz-perf (an independent decoder), damaged files, PointCloud round trip.

#include "common/oracles.h"
#include "common/sha256.h"
#include "common/temp_dir.h"
#include "io_test_util.h"
#include "io/laz/arithmetic_coder.h"
#include "io/laz/integer_compressor.h"
#include "io/laz/laz_point_cloud.h"
#include "io/laz/laz_reader.h"
#include "io/laz/laz_writer.h"
#include "io/point_cloud_io.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

using namespace fenestra;
using namespace fenestra::laz;
using fenestra::test::sha256Hex;
using fenestra::test::TempDir;
using fenestra::test::messageOf;
using fenestra::test::readBytes;
using fenestra::test::writeBytes;

namespace {

const std::string kLazData = std::string(FENESTRA_SHARED_DATA) + "/laz";

template <class T>
T peek(const std::string& s, std::size_t at) {
    T v;
    std::memcpy(&v, s.data() + at, sizeof(T));
    return v;
}
template <class T>
void patch(std::string& s, std::size_t at, T v) {
    std::memcpy(s.data() + at, &v, sizeof(T));
}

/// Plausible scan-like records of point format `pdrf` (0–3) with `extra` extra bytes: a random walk
/// along scan lines, multiple returns, two interleaved GPS time sequences, colour patches.
std::vector<uint8_t> makeRecords(int pdrf, int extra, std::size_t n, uint32_t seed) {
    static constexpr int kBase[4] = {20, 28, 26, 34};
    const std::size_t len = std::size_t(kBase[pdrf] + extra);
    std::vector<uint8_t> out(n * len, 0);
    std::mt19937 rng(seed);
    auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    int32_t x = 100000, y = -50000, z = 3000;
    double t[2] = {250000.125, 251000.5};
    uint16_t rgb[3] = {100, 200, 300};
    int ret = 1, num = 1;
    uint16_t psid = 7;
    for (std::size_t i = 0; i < n; ++i) {
        uint8_t* r = out.data() + i * len;
        if (ret >= num) {
            num = uni(1, 4);
            ret = 1;
        } else {
            ++ret;
        }
        x += uni(-40, 60);
        y += uni(-5, 5) + (i % 500 == 0 ? uni(-3000, 3000) : 0);
        z += uni(-20, 20) - (ret > 1 ? uni(0, 300) : 0);
        std::memcpy(r, &x, 4);
        std::memcpy(r + 4, &y, 4);
        std::memcpy(r + 8, &z, 4);
        const uint16_t inten = uint16_t(ret == 1 ? uni(200, 4000) : uni(0, 500));
        std::memcpy(r + 12, &inten, 2);
        r[14] = uint8_t(ret | (num << 3) | (i % 1000 < 500 ? 0x40 : 0) | (i % 777 == 0 ? 0x80 : 0));
        r[15] = uint8_t(std::array<int, 4>{1, 2, 5, 6}[uni(0, 3)]);
        r[16] = uint8_t(int8_t(uni(-30, 30)));
        r[17] = uint8_t(i % 300 == 0 ? uni(0, 255) : 0);
        if (i % 20000 == 0) psid = uint16_t(uni(0, 65535));
        std::memcpy(r + 18, &psid, 2);
        std::size_t off = 20;
        if (pdrf == 1 || pdrf == 3) {
            const int s = (i / 300) % 2;  // two sequences (two scanners) alternate every 300 points
            if (ret == 1) t[s] += 1.0e-5 * uni(1, 3);
            if (i % 40000 == 39999) t[s] += 1.0e6;  // a jump no 32-bit difference covers
            std::memcpy(r + off, &t[s], 8);
            off += 8;
        }
        if (pdrf == 2 || pdrf == 3) {
            if (i % 50 == 0)
                for (uint16_t& c : rgb) c = uint16_t(uni(0, 255) * 257);
            const bool grey = i % 7 == 0;
            for (int c = 0; c < 3; ++c) {
                const uint16_t v = grey ? rgb[0] : uint16_t(rgb[c] + uni(-600, 600));
                std::memcpy(r + off + 2 * c, &v, 2);
            }
            off += 6;
        }
        for (int e = 0; e < extra; ++e) r[off + e] = uint8_t(e == 0 ? i : uni(0, 3));
    }
    return out;
}

LasHeader headerFor(int pdrf, int extra) {
    static constexpr int kBase[4] = {20, 28, 26, 34};
    LasHeader h;
    h.versionMinor = 2;
    h.pdrf = pdrf;
    h.recordLength = uint16_t(kBase[pdrf] + extra);
    for (int a = 0; a < 3; ++a) {
        h.scale[a] = 0.01;
        h.offset[a] = 1000.0 * (a + 1);
    }
    return h;
}

std::string shaOf(const std::vector<uint8_t>& v) { return sha256Hex(v.data(), v.size()); }

}  // namespace

// ---- coder -----------------------------------------------------------------------------------

TEST(LazCoder, SymbolsBitsAndRawBitsRoundTrip) {
    std::mt19937 rng(5);
    SymbolModel small(5), big(300);
    BitModel bit;
    ArithmeticEncoder enc;
    struct Op {
        int kind;
        uint32_t value, bits;
    };
    std::vector<Op> ops;
    for (int i = 0; i < 200000; ++i) {
        const int kind = int(rng() % 5);
        Op op{kind, 0, 0};
        switch (kind) {
            case 0: op.value = rng() % 7 < 5 ? 1 : rng() % 5; enc.encodeSymbol(small, op.value); break;
            case 1: op.value = uint32_t(std::min<double>(299, std::abs(std::normal_distribution<>(0, 20)(rng)))); enc.encodeSymbol(big, op.value); break;
            case 2: op.value = rng() % 10 < 8; enc.encodeBit(bit, op.value); break;
            case 3: op.bits = 1 + rng() % 32; op.value = op.bits == 32 ? uint32_t(rng()) : uint32_t(rng()) & ((1u << op.bits) - 1); enc.writeBits(op.bits, op.value); break;
            default: op.value = uint32_t(rng()); enc.writeInt(op.value); break;
        }
        ops.push_back(op);
    }
    enc.done();
    // Skewed symbols must compress: 200000 operations, a fifth of them 32 raw bits (~160 kB).
    EXPECT_LT(enc.bytes().size(), 420000u);
    SymbolModel small2(5), big2(300);
    BitModel bit2;
    ArithmeticDecoder dec(enc.bytes().data(), enc.bytes().size());
    for (std::size_t i = 0; i < ops.size(); ++i) {
        const Op& op = ops[i];
        uint32_t got = 0;
        switch (op.kind) {
            case 0: got = dec.decodeSymbol(small2); break;
            case 1: got = dec.decodeSymbol(big2); break;
            case 2: got = dec.decodeBit(bit2); break;
            case 3: got = dec.readBits(op.bits); break;
            default: got = dec.readInt(); break;
        }
        ASSERT_EQ(got, op.value) << "operation " << i << " kind " << op.kind;
    }
    EXPECT_FALSE(dec.overran());
    // The decoder reads exactly the bytes the encoder wrote: that is how chunks without a table are found.
    EXPECT_EQ(dec.consumed(), enc.bytes().size());
}

TEST(LazCoder, IntegerCompressorRoundTripAllWidths) {
    std::mt19937 rng(9);
    for (uint32_t bits : {8u, 16u, 32u}) {
        IntegerCompressor ic(bits, 3), ic2(bits, 3);
        ArithmeticEncoder enc;
        std::vector<std::tuple<int32_t, int32_t, uint32_t>> vals;
        for (int i = 0; i < 50000; ++i) {
            const uint32_t mask = bits == 32 ? 0xFFFFFFFFu : (1u << bits) - 1;
            const int32_t pred = int32_t(uint32_t(rng()) & mask);
            const int32_t real = i % 3 ? int32_t(uint32_t(pred + int32_t(rng() % 64) - 32) & mask) : int32_t(uint32_t(rng()) & mask);
            vals.emplace_back(pred, real, uint32_t(i % 3));
            ic.compress(enc, pred, real, uint32_t(i % 3));
        }
        enc.done();
        ArithmeticDecoder dec(enc.bytes().data(), enc.bytes().size());
        for (std::size_t i = 0; i < vals.size(); ++i) {
            const auto [pred, real, ctx] = vals[i];
            ASSERT_EQ(ic2.decompress(dec, pred, ctx), real) << bits << " bits, value " << i;
        }
    }
}

TEST(LazCoder, GarbageNeverReadsOutsideTheSpan) {
    std::mt19937 rng(3);
    std::vector<uint8_t> junk(64);
    for (auto& b : junk) b = uint8_t(rng());
    ArithmeticDecoder dec(junk.data(), junk.size());
    SymbolModel m(256);
    IntegerCompressor ic(32, 1);
    for (int i = 0; i < 10000; ++i) {
        dec.decodeSymbol(m);
        ic.decompress(dec, 0);
    }
    EXPECT_TRUE(dec.overran());
    EXPECT_EQ(dec.consumed(), junk.size());
}

// ---- shared files ----------------------------------------------------------------------------

namespace {
struct HashCase {
    const char* file;
    const char* sha;
};
// LASzip 3.5's decoded point records (../shared/data/laz/README.md), compressors 1 and 2.
const HashCase kHashes[] = {
    {"laz-perf/1815.laz", "de5118b24b130f38fd98905d66be2e26798c2eb40b749471af636e14f23b0204"},
    {"laz-perf/autzen_trim.laz", "f4eb6d80bf1fa507ffdcdaa73606d09041982659a50ee3895957e0b2b347f54b"},
    {"laz-perf/extrabytes.laz", "c98294910637458e4b55447460f2dece893aca5990f4fd5624fec7d570783c31"},
    {"laz-perf/no-points-1.3.laz", "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"},
    {"laz-perf/point-color-time.las.laz", "df9ea7bd185ff9d99700cbfced75989bb91415a12c893381273cca1dbd7182c1"},
    {"laz-perf/point-color.las.laz", "b31e5bc003bae4f6dab5ab7f81488bfc6854a758dd71f1b38a6753425af7c76d"},
    {"laz-perf/point-time-1.4.las.laz", "0e80c2de788f2a50a3a2797cd807af2434ecd3fd3b8330a2087f699725c94874"},
    {"laz-perf/point-time.las.laz", "0e80c2de788f2a50a3a2797cd807af2434ecd3fd3b8330a2087f699725c94874"},
    {"laz-perf/point10-1.0.laz", "7810e82de62426854d981d9435d2ad1c58cd8317c62699e329c644e36c03da37"},
    {"laz-perf/point10.las.laz", "d2033d0504e6b849a1301368703f90c77eda09c93e5d623e89cab06cb98ad63f"},
    {"laz-rs/point-version-1-point-wise.laz", "bc1d14fa2fe3c6e0e8c9e922812176f70fdd772123cc77d05a032ac7fed97a15"},
    {"pdal/liblas-generated.laz", "0717948a72e6bf719db8d96ded1e76b760d73fb683347ebe3dd603832e3d5015"},
    {"pdal/simple-laszip-compressor-version-1.2r0.laz", "0717948a72e6bf719db8d96ded1e76b760d73fb683347ebe3dd603832e3d5015"},
    {"laspy/simple.laz", "0717948a72e6bf719db8d96ded1e76b760d73fb683347ebe3dd603832e3d5015"},
    {"lasR/Example.laz", "a5ef6d3419a78e9f5c37f7e1bd374f6934beb883b699422b6551a254c67b0e49"},
    {"loaders.gl/pdrf4-1.3.laz", "e3cb7565f3591cb516335ce29b4d531ba26f9cfe475623fce63f4fd6af421661"},
    {"loaders.gl/pdrf5-1.3.laz", "cf9987eacf0c33c8c32b68dc7538d21845bf236c8c1c269e6cd88c3a59f4b516"},
};
}  // namespace

TEST(LazSharedData, Compressors1And2DecodeToLaszipHashes) {
    if (!std::filesystem::exists(kLazData)) GTEST_SKIP() << kLazData << " absent";
    for (const HashCase& c : kHashes) {
        const std::string path = kLazData + "/" + c.file;
        const LazReader r(path);
        EXPECT_TRUE(r.damage().empty()) << c.file << ": " << r.damage();
        EXPECT_EQ(r.readablePoints(), r.header().pointCount) << c.file;
        EXPECT_EQ(shaOf(r.decodeAll(2)), c.sha) << c.file << " (parallel)";
        // Streaming gives the same bytes, chunk by chunk in file order.
        test::Sha256 s;
        uint64_t expectFirst = 0;
        r.forEachChunk([&](const uint8_t* recs, uint64_t count, uint64_t first) {
            EXPECT_EQ(first, expectFirst);
            expectFirst += count;
            s.update(recs, count * r.header().recordLength);
        });
        EXPECT_EQ(s.hex(), c.sha) << c.file << " (streaming)";
    }
}

TEST(LazSharedData, TwinsComparePointByPoint) {
    if (!std::filesystem::exists(kLazData)) GTEST_SKIP() << kLazData << " absent";
    const std::pair<const char*, const char*> twins[] = {
        {"laz-perf/autzen_trim.laz", "laz-perf/autzen_trim.las"},     {"laz-perf/extrabytes.laz", "laz-perf/extrabytes.las"},
        {"laz-perf/1815.laz", "laz-perf/1815.las"},                   {"laz-perf/point-time-1.4.las.laz", "laz-perf/point-time.las"},
        {"laz-perf/point10-1.0.laz", "laz-perf/point10-1.0.las"},     {"laz-rs/point-version-1-point-wise.laz", "laz-rs/point-version-1-point-wise.las"},
        {"pdal/simple-laszip-compressor-version-1.2r0.laz", "laspy/simple.las"}, {"lasR/Example.laz", "lasR/Example.las"},
        {"loaders.gl/pdrf4-1.3.laz", "loaders.gl/pdrf4-1.3.las"},   {"loaders.gl/pdrf5-1.3.laz", "loaders.gl/pdrf5-1.3.las"},
    };
    for (const auto& [laz, las] : twins) {
        const LazReader r(kLazData + "/" + laz);
        const std::vector<uint8_t> got = r.decodeAll(1);
        const std::string twin = readBytes(kLazData + "/" + las);
        const uint32_t off = peek<uint32_t>(twin, 96);
        const uint16_t len = peek<uint16_t>(twin, 105);
        ASSERT_EQ(len, r.header().recordLength) << laz;
        ASSERT_EQ(got.size(), r.header().pointCount * len) << laz;
        ASSERT_GE(twin.size(), off + got.size()) << las;
        std::size_t differing = 0, firstDiff = SIZE_MAX;
        for (std::size_t i = 0; i < r.header().pointCount; ++i)
            if (std::memcmp(got.data() + i * len, twin.data() + off + i * len, len) != 0) {
                ++differing;
                firstDiff = std::min(firstDiff, i);
            }
        EXPECT_EQ(differing, 0u) << laz << ": first differing point " << firstDiff;
    }
}

TEST(LazSharedData, ItemVersion4IsRefused) {
    if (!std::filesystem::exists(kLazData)) GTEST_SKIP() << kLazData << " absent";
    for (const char* f : {"loaders.gl/pdrf7-v4-1.4.laz", "loaders.gl/pdrf9-1.5.laz", "loaders.gl/pdrf10-1.5.laz"}) {
        const std::string path = kLazData + "/" + f;
        const std::string msg = messageOf<UnsupportedError>([&] { LazReader r(path); });
        EXPECT_NE(msg.find(path + ": LAZ item 0 is POINT14 version 4: item version 4 (LASzip 3.5) is not supported"), std::string::npos) << msg;
    }
    const std::string v4 = kLazData + "/loaders.gl/pdrf7-v4-1.4.laz";
    EXPECT_NE(messageOf<UnsupportedError>([&] { readPointCloud(v4); }).find("item version 4"), std::string::npos);
}

// ---- our writer ------------------------------------------------------------------------------

TEST(LazWriter, Formats0To3RoundTripThroughOurReader) {
    TempDir dir;
    for (int pdrf = 0; pdrf <= 3; ++pdrf)
        for (bool variable : {false, true}) {
            const int extra = pdrf == 3 ? 5 : 0;
            const std::size_t n = 23456;
            const std::vector<uint8_t> recs = makeRecords(pdrf, extra, n, uint32_t(pdrf + 10));
            const std::string path = dir.file(std::to_string(pdrf) + (variable ? "v.laz" : ".laz"));
            LazWriteOptions opt;
            opt.chunkSize = 5000;
            opt.variableChunks = variable;
            {
                LazWriter w(path, headerFor(pdrf, extra), {}, opt);
                // Variable chunks: sizes 3000, 20456 as a writer of octree nodes would produce.
                w.write(recs.data(), 3000);
                w.endChunk();
                w.write(recs.data() + 3000 * (recs.size() / n), n - 3000);
                w.finish();
            }
            const LazReader r(path);
            EXPECT_TRUE(r.damage().empty()) << r.damage();
            EXPECT_EQ(r.header().pointCount, n);
            EXPECT_EQ(r.chunks().size(), variable ? 2u : 5u) << path;
            EXPECT_EQ(r.laszip().compressor, 2);
            EXPECT_EQ(shaOf(r.decodeAll(2)), shaOf(recs)) << path;
            // Compression actually happened (a scan-like walk compresses to well under half).
            EXPECT_LT(std::filesystem::file_size(path), recs.size() / 2) << path;
        }
}

TEST(LazWriter, Formats0To3DecodeIdenticallyInLazPerf) {
    FENESTRA_ORACLE_OR_SKIP(lazperf, "laz-perf");
    (void)lazperf;
    TempDir dir;
    const std::string script = std::string(FENESTRA_SOURCE_DIR) + "/tests/oracles/laz_decode.js";
    for (int pdrf = 0; pdrf <= 3; ++pdrf) {
        const int extra = pdrf == 1 ? 3 : 0;
        const std::size_t n = 12345;
        const std::vector<uint8_t> recs = makeRecords(pdrf, extra, n, uint32_t(pdrf + 40));
        const std::string path = dir.file(std::to_string(pdrf) + "o.laz");
        LazWriteOptions opt;
        opt.chunkSize = 4000;
        writeLaz(path, headerFor(pdrf, extra), recs.data(), n, {}, opt);
        const auto res = test::runOracle("node " + script + " " + path);
        ASSERT_EQ(res.exitCode, 0) << res.output;
        EXPECT_NE(res.output.find("\"points\":" + std::to_string(n)), std::string::npos) << res.output;
        EXPECT_NE(res.output.find("\"sha256\":\"" + shaOf(recs) + "\""), std::string::npos) << "format " << pdrf << ": " << res.output;
    }
}

TEST(LazWriter, PointCloudRoundTrip) {
    TempDir dir;
    PointCloud c;
    c.origin = glm::dvec3(500000.0, 5400000.0, 100.0);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 50.0f);
    const std::size_t n = 3000;
    ScalarField cls{"classification", {}}, temp{"temperature", {}};
    for (std::size_t i = 0; i < n; ++i) {
        c.positions.emplace_back(u(rng), u(rng), u(rng) * 0.2f);
        c.colors.emplace_back(uint8_t(i), uint8_t(255 - i % 256), uint8_t(i * 7));
        c.intensity.push_back(float(i % 1000));
        c.normals.emplace_back(0.0f, 0.6f, 0.8f);
        cls.values.push_back(float(i % 7));
        temp.values.push_back(20.0f + float(i) * 0.001f);
    }
    c.scalars = {cls, temp};
    writePointCloud(dir.file("c.laz"), c);
    PointCloudFileInfo info;
    const PointCloud b = readPointCloud(dir.file("c.laz"), &info);
    ASSERT_EQ(b.size(), n);
    EXPECT_EQ(info.format, "LAZ 1.2 format 2");
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, glm::length(b.world(i) - c.world(i)));
    EXPECT_LT(worst, 0.0011);  // millimetre coordinates
    for (std::size_t i = 0; i < n; i += 97) {
        EXPECT_EQ(b.colors[i], c.colors[i]) << i;
        EXPECT_EQ(b.intensity[i], c.intensity[i]) << i;
        EXPECT_NEAR(b.normals[i].y, 0.6f, 1e-6f) << i;
        ASSERT_NE(b.scalar("temperature"), nullptr);
        EXPECT_EQ(b.scalar("temperature")->values[i], temp.values[i]) << i;
        EXPECT_EQ(b.scalar("classification")->values[i], cls.values[i]) << i;
    }
}

// ---- damaged files ---------------------------------------------------------------------------

namespace {
/// A 3-chunk file (chunk size 4000, 10000 points) and its records.
struct Sample {
    std::string bytes;
    std::vector<uint8_t> records;
};
Sample makeSample(const TempDir& dir, bool variable = false) {
    Sample s;
    s.records = makeRecords(3, 0, 10000, 77);
    LazWriteOptions opt;
    opt.chunkSize = 4000;
    opt.variableChunks = variable;
    writeLaz(dir.file("sample.laz"), headerFor(3, 0), s.records.data(), 10000, {}, opt);
    s.bytes = readBytes(dir.file("sample.laz"));
    return s;
}
}  // namespace

TEST(LazDamage, TruncationAtManyOffsetsGivesErrorsOrTheCompletePrefix) {
    TempDir dir;
    const Sample s = makeSample(dir);
    const std::string path = dir.file("cut.laz");
    const std::size_t len = 34;
    int refused = 0, partial = 0;
    for (std::size_t cut = 0; cut < s.bytes.size(); cut += 1 + cut / 40) {
        writeBytes(path, s.bytes.substr(0, cut));
        try {
            const LazReader r(path);
            // Opened: what is listed must decode to exactly the original records.
            const std::vector<uint8_t> got = r.decodeAll(2);
            ASSERT_EQ(got.size(), r.readablePoints() * len);
            // memcmp is undefined for the null data() of an empty vector (UBSan), even with size 0.
            ASSERT_TRUE(got.empty() || std::memcmp(got.data(), s.records.data(), got.size()) == 0) << "cut at " << cut;
            if (r.readablePoints() < 10000) {
                ++partial;
                EXPECT_NE(r.damage().find(" of 10000 points readable"), std::string::npos) << r.damage();
                EXPECT_NE(messageOf<ParseError>([&] { readPointCloud(path); }).find(path + ": damaged LAZ: "), std::string::npos);
            }
        } catch (const FileError& e) {
            ++refused;
            EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
        }
    }
    EXPECT_GT(refused, 5);   // cuts inside header and VLRs
    EXPECT_GT(partial, 20);  // cuts inside the chunks: earlier chunks are recovered
}

TEST(LazDamage, TableOffsetOutsideTheFileIsRecoveredByWalkingFixedChunks) {
    TempDir dir;
    Sample s = makeSample(dir);
    const uint32_t pointOffset = peek<uint32_t>(s.bytes, 96);
    patch<int64_t>(s.bytes, pointOffset, int64_t(s.bytes.size()) + 1000);
    writeBytes(dir.file("t.laz"), s.bytes);
    const LazReader r(dir.file("t.laz"));
    // Every chunk is found again by walking; the table problem alone is not damage.
    EXPECT_EQ(r.readablePoints(), 10000u);
    EXPECT_EQ(r.chunks().size(), 3u);
    EXPECT_EQ(shaOf(r.decodeAll(1)), shaOf(s.records));
}

TEST(LazDamage, VariableChunksWithoutTableAreReportedNotGuessed) {
    TempDir dir;
    Sample s = makeSample(dir, true);
    const uint32_t pointOffset = peek<uint32_t>(s.bytes, 96);
    patch<int64_t>(s.bytes, pointOffset, 0);
    writeBytes(dir.file("v.laz"), s.bytes);
    const LazReader r(dir.file("v.laz"));
    EXPECT_EQ(r.readablePoints(), 0u);
    EXPECT_NE(r.damage().find("chunk table offset 0 (stored at byte " + std::to_string(pointOffset) + ") lies outside the file"), std::string::npos)
        << r.damage();
    EXPECT_NE(r.damage().find("variable-size chunks cannot be located without it"), std::string::npos) << r.damage();
    const laz::LazSummary sum = summarizeLaz(dir.file("v.laz"));
    EXPECT_EQ(sum.readPoints, 0u);
    EXPECT_EQ(sum.headerPoints, 10000u);
}

TEST(LazDamage, WrongPointCountInTheHeader) {
    TempDir dir;
    {
        // Fixed chunks: a header count of 12000 makes the last of 3 chunks of 4000 look full; it
        // holds 2000, which its decoder notices. info still reads the first two chunks.
        Sample s = makeSample(dir);
        patch<uint32_t>(s.bytes, 107, 12000);
        writeBytes(dir.file("more.laz"), s.bytes);
        const std::string msg = messageOf<ParseError>([&] { readPointCloud(dir.file("more.laz")); });
        EXPECT_NE(msg.find("more.laz: chunk 2 at byte "), std::string::npos) << msg;
        EXPECT_NE(msg.find("chunk data ends inside point 2000 of 4000"), std::string::npos) << msg;
        const LazSummary sum = summarizeLaz(dir.file("more.laz"));
        EXPECT_EQ(sum.readPoints, 8000u);
        EXPECT_NE(sum.damage.find("chunk 2"), std::string::npos) << sum.damage;
    }
    // Variable chunks: the table's counts disagree with the header.
    Sample s = makeSample(dir, true);
    patch<uint32_t>(s.bytes, 107, 12000);
    writeBytes(dir.file("morev.laz"), s.bytes);
    {
        const LazReader r(dir.file("morev.laz"));
        EXPECT_EQ(r.readablePoints(), 10000u);
        EXPECT_NE(r.damage().find("chunk table lists 10000 points, the header says 12000 (10000 of 12000 points readable)"), std::string::npos)
            << r.damage();
        EXPECT_EQ(shaOf(r.decodeAll()), shaOf(s.records));
    }
    patch<uint32_t>(s.bytes, 107, 9000);  // fewer: the first 9000 are what the header covers
    writeBytes(dir.file("lessv.laz"), s.bytes);
    const LazReader r(dir.file("lessv.laz"));
    EXPECT_EQ(r.readablePoints(), 9000u);
    const std::vector<uint8_t> got = r.decodeAll();
    ASSERT_EQ(got.size(), 9000u * 34);
    EXPECT_EQ(std::memcmp(got.data(), s.records.data(), got.size()), 0);
}

TEST(LazDamage, FlippedBytesInAChunkNeverCrashAndStayInTheirChunk) {
    TempDir dir;
    const Sample s = makeSample(dir);
    const LazReader clean(dir.file("sample.laz"));
    const ChunkInfo c1 = clean.chunks()[1];
    std::mt19937 rng(4);
    const std::string path = dir.file("flip.laz");
    int errors = 0;
    for (int trial = 0; trial < 40; ++trial) {
        std::string b = s.bytes;
        for (int k = 0; k < 1 + trial % 4; ++k) b[c1.offset + 10 + rng() % (c1.byteSize - 20)] ^= char(1 + rng() % 255);
        writeBytes(path, b);
        const LazReader r(path);
        try {
            const std::vector<uint8_t> got = r.decodeAll(2);
            // Corruption an arithmetic coder cannot detect changes chunk 1 only.
            EXPECT_EQ(std::memcmp(got.data(), s.records.data(), 4000 * 34), 0);
            EXPECT_EQ(std::memcmp(got.data() + 8000 * 34, s.records.data() + 8000 * 34, 2000 * 34), 0);
        } catch (const ParseError& e) {
            ++errors;
            EXPECT_NE(std::string(e.what()).find(path + ": chunk 1 at byte " + std::to_string(c1.offset) + ": "), std::string::npos) << e.what();
        }
    }
    (void)errors;  // either outcome is legitimate per trial; what matters is the bounds above
}

TEST(LazDamage, UnknownCompressorAndBadItemsAreUnsupported) {
    TempDir dir;
    Sample s = makeSample(dir);
    const uint32_t pointOffset = peek<uint32_t>(s.bytes, 96);
    const std::size_t vlrPayload = pointOffset - (34 + 6 * 3);  // LASzip VLR is last, 3 items
    ASSERT_EQ(peek<uint16_t>(s.bytes, vlrPayload), 2);
    std::string b = s.bytes;
    patch<uint16_t>(b, vlrPayload, 7);
    writeBytes(dir.file("c7.laz"), b);
    EXPECT_NE(messageOf<UnsupportedError>([&] { LazReader r(dir.file("c7.laz")); }).find("c7.laz: unknown LAZ compressor 7"), std::string::npos);
    b = s.bytes;
    patch<uint16_t>(b, vlrPayload + 34 + 6 * 1 + 4, 9);  // GPSTIME11 version 9
    writeBytes(dir.file("v9.laz"), b);
    EXPECT_NE(messageOf<UnsupportedError>([&] { readPointCloud(dir.file("v9.laz")); }).find("LAZ item 1 is GPSTIME11 version 9"), std::string::npos);
    b = s.bytes;
    patch<uint16_t>(b, vlrPayload + 34 + 6 * 2 + 2, 8);  // RGB12 claims 8 bytes: items no longer cover the record
    writeBytes(dir.file("sz.laz"), b);
    EXPECT_NE(messageOf<ParseError>([&] { LazReader r(dir.file("sz.laz")); }).find("LASzip items cover 36 bytes per point, the header says 34"),
              std::string::npos);
}

namespace {

// One VLR: the 54-byte header (reserved, user id, record id, payload length, description), then the payload.
void appendVlr(std::vector<uint8_t>& area, const std::string& user, uint16_t record, const std::vector<uint8_t>& payload) {
    std::vector<uint8_t> h(54, 0);
    std::memcpy(h.data() + 2, user.data(), std::min<std::size_t>(user.size(), 16));
    laz::storeLE<uint16_t>(h.data() + 18, record);
    laz::storeLE<uint16_t>(h.data() + 20, static_cast<uint16_t>(payload.size()));
    area.insert(area.end(), h.begin(), h.end());
    area.insert(area.end(), payload.begin(), payload.end());
}

std::vector<uint8_t> geoKeys(const std::vector<std::array<uint16_t, 4>>& keys) {
    std::vector<uint8_t> p(8 + 8 * keys.size(), 0);
    laz::storeLE<uint16_t>(p.data(), 1);
    laz::storeLE<uint16_t>(p.data() + 6, static_cast<uint16_t>(keys.size()));
    for (std::size_t k = 0; k < keys.size(); ++k)
        for (int f = 0; f < 4; ++f) laz::storeLE<uint16_t>(p.data() + 8 + 8 * k + 2 * f, keys[k][static_cast<std::size_t>(f)]);
    return p;
}

}  // namespace

TEST(LasVlrs, DeclaredEpsgReadsGeoKeysAndWkt) {
    const uint64_t at = 375;  // the VLR area starts after a LAS 1.4 header
    std::vector<uint8_t> area;
    appendVlr(area, "LASF_Projection", 34735, geoKeys({{1024, 0, 1, 1}, {2048, 0, 1, 4258}, {3072, 0, 1, 28992}}));
    std::vector<laz::VlrRef> vlrs = laz::parseVlrs(area.data(), area.size(), at, 1, "a.las");
    ASSERT_EQ(vlrs.size(), 1u);
    EXPECT_EQ(vlrs[0].userId, "LASF_Projection");
    EXPECT_EQ(vlrs[0].payloadOffset, at + 54);
    EXPECT_EQ(laz::declaredEpsg(vlrs, area.data(), at), 28992);  // the projected CRS over the geographic one

    area.clear();
    appendVlr(area, "LASF_Projection", 34735, geoKeys({{2048, 0, 1, 4258}, {3072, 34736, 1, 0}}));  // 3072 not inline
    EXPECT_EQ(laz::declaredEpsg(laz::parseVlrs(area.data(), area.size(), at, 1, "b.las"), area.data(), at), 4258);

    const std::string wkt = "COMPD_CS[\"Amersfoort / RD New + NAP height\",PROJCS[\"Amersfoort / RD New\",AUTHORITY[\"EPSG\",\"28992\"]],"
                            "VERT_CS[\"NAP height\",AUTHORITY[\"EPSG\",\"5709\"]],AUTHORITY[\"EPSG\",\"7415\"]]";
    appendVlr(area, "LASF_Projection", 2112, std::vector<uint8_t>(wkt.begin(), wkt.end()));
    appendVlr(area, "other", 7, {1, 2, 3});
    vlrs = laz::parseVlrs(area.data(), area.size(), at, 3, "c.las");
    ASSERT_EQ(vlrs.size(), 3u);
    EXPECT_EQ(laz::declaredEpsg(vlrs, area.data(), at), 7415);  // the WKT's outermost authority, after the GeoKeys

    area.clear();
    appendVlr(area, "LASF_Spec", 4, {});
    EXPECT_EQ(laz::declaredEpsg(laz::parseVlrs(area.data(), area.size(), at, 1, "d.las"), area.data(), at), 0);
}

TEST(LasVlrs, AVlrRunningIntoThePointDataNamesFileAndByte) {
    std::vector<uint8_t> area;
    appendVlr(area, "LASF_Projection", 34735, geoKeys({{3072, 0, 1, 28992}}));
    appendVlr(area, "LASF_Spec", 4, std::vector<uint8_t>(192, 0));
    area.resize(area.size() - 10);  // the second record's payload is cut
    try {
        (void)laz::parseVlrs(area.data(), area.size(), 227, 2, "cut.las");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("cut.las"), std::string::npos) << what;
        EXPECT_NE(what.find("byte " + std::to_string(227 + 54 + 16)), std::string::npos) << what;  // where VLR 1 begins
        EXPECT_NE(what.find("VLR 1 of 2"), std::string::npos) << what;
    }
    EXPECT_THROW((void)laz::parseVlrs(area.data(), area.size(), 227, 3, "cut.las"), ParseError);
}
