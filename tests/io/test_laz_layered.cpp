// Compressor 3 (layered chunked, item version 3; LAS 1.4 point formats 6–10): decoding against
// LASzip's SHA-256 of every such file in ../shared/data/laz, the uncompressed twins point by point,
// re-encoding that must reproduce the original writers' chunk bytes exactly, selective layer
// decoding, round trips of synthetic multi-channel scans, and damaged chunks.

#include "io/laz/laz_items_v3.h"
#include "io/laz/laz_reader.h"
#include "io/laz/laz_writer.h"

#include "common/oracles.h"
#include "common/sha256.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fenestra::laz {
namespace {

const std::string kLaz = std::string(FENESTRA_SHARED_DATA) + "/laz/";

#define SKIP_WITHOUT_LAZ_DATA()                                                          \
    if (!std::filesystem::exists(kLaz + "README.md")) GTEST_SKIP() << "no " << kLaz;

struct HashCase {
    const char* file;
    const char* sha256;  // of LASzip's decoded point records (../shared/data/laz/README.md)
};

// Every compressor-3 file of the shared data with item version 3.
const HashCase kCompressor3Files[] = {
    {"laspy/1_4_w_evlr.laz", "923571fd0bdbfdc886522adcb5fccaa6462642142937b1a3c490519155d447ba"},
    {"lasR/las14_pdrf6.laz", "481f8ba7bc89d9d87f9fe2624c2a10085132a73a14f46aae53f7ddd152ab064a"},
    {"loaders.gl/pdrf6-1.4.laz", "1fd982cc6bd6cdabacd9f21856d9667167daa8c7b2ccc832b78c82b857e5edcc"},
    {"laspy/append-bug.laz", "da661009d733479c3c414a9f9584df5f4066260ae9b091e9e16b542ba7fab34c"},
    {"loaders.gl/pdrf8-1.4.laz", "c9e8e34a1379b702fd494b87df25eeb036fac918a42ad4a097eeaa97b0e9a889"},
    {"laspy/fullwave.laz", "b49cab16bf6befbbc8f00653bda3b288883b82c5c6ef91018252210338ab9f02"},
    {"loaders.gl/pdrf9-1.4.laz", "8f3e379bd36234995952a9588a1a265a3adaf048ee3486fd62855963afeff0fe"},
    {"loaders.gl/pdrf10-1.4.laz", "ff4875516779f59bc151dd96db1412bd7da45afd002562cab7a3e0e9a696ea82"},
    {"pdal/autzen_clip_native.copc.laz", "7ac65a4ee0e592bd4f74b72e46f94c501764716a8b5908b26e6088f669ff8193"},
    {"laspy/simple.copc.laz", "361eda6829430490b1bba3a2665408642d16211f6c349b2f11edf451c8164422"},
    {"laspy/simple_with_page.copc.laz", "361eda6829430490b1bba3a2665408642d16211f6c349b2f11edf451c8164422"},
    {"lasR/example.copc.laz", "e7a2feb85b0ff0d6498b922e9d5f12d1e6eec8a6e38e352d253e1af340d51bd2"},
};

class LayeredHash : public ::testing::TestWithParam<HashCase> {};

TEST_P(LayeredHash, DecodesToLaszipSha256) {
    SKIP_WITHOUT_LAZ_DATA();
    const LazReader r(kLaz + GetParam().file);
    ASSERT_EQ(r.laszip().compressor, uint16_t(Compressor::LayeredChunked));
    ASSERT_TRUE(r.damage().empty()) << r.damage();
    const std::vector<uint8_t> records = r.decodeAll(1);
    ASSERT_EQ(records.size(), r.header().pointCount * r.header().recordLength);
    EXPECT_EQ(test::sha256Hex(records.data(), records.size()), GetParam().sha256);
}

INSTANTIATE_TEST_SUITE_P(Compressor3, LayeredHash, ::testing::ValuesIn(kCompressor3Files), [](const auto& param) {
    std::string n = param.param.file;
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
});

/// Point records of an uncompressed LAS file (the twins).
std::vector<uint8_t> lasRecords(const std::string& path, uint16_t& recordLength) {
    std::ifstream f(path, std::ios::binary);
    std::vector<uint8_t> d((std::istreambuf_iterator<char>(f)), {});
    uint32_t pointOffset;
    std::memcpy(&pointOffset, d.data() + 96, 4);
    std::memcpy(&recordLength, d.data() + 105, 2);
    uint64_t count = 0;
    std::memcpy(&count, d.data() + 107, 4);
    if (d[25] >= 4) {
        uint64_t c64;
        std::memcpy(&c64, d.data() + 247, 8);
        if (c64) count = c64;
    }
    return std::vector<uint8_t>(d.begin() + pointOffset, d.begin() + pointOffset + count * recordLength);
}

/// Which field of a format 6–10 record differs first (for a readable failure message).
std::string fieldAt(std::size_t byte) {
    static const std::pair<std::size_t, const char*> fields[] = {{0, "X"}, {4, "Y"}, {8, "Z"}, {12, "intensity"}, {14, "returns"},
                                                              {15, "flags/channel"}, {16, "classification"}, {17, "user data"},
                                                              {18, "scan angle"}, {20, "point source"}, {22, "GPS time"}, {30, "RGB/NIR/wave/extra"}};
    const char* name = "?";
    for (const auto& [at, n] : fields)
        if (byte >= at) name = n;
    return name;
}

TEST(LazLayered, TwinsMatchPointByPoint) {
    SKIP_WITHOUT_LAZ_DATA();
    for (const char* base : {"laspy/1_4_w_evlr", "loaders.gl/pdrf6-1.4", "loaders.gl/pdrf8-1.4", "loaders.gl/pdrf9-1.4", "loaders.gl/pdrf10-1.4"}) {
        SCOPED_TRACE(base);
        const LazReader r(kLaz + base + ".laz");
        const std::vector<uint8_t> ours = r.decodeAll(1);
        uint16_t rl = 0;
        const std::vector<uint8_t> twin = lasRecords(kLaz + base + ".las", rl);
        ASSERT_EQ(rl, r.header().recordLength);
        ASSERT_EQ(ours.size(), twin.size());
        std::size_t differing = 0, first = SIZE_MAX, firstByte = 0;
        for (std::size_t i = 0; i < ours.size() / rl; ++i)
            if (std::memcmp(ours.data() + i * rl, twin.data() + i * rl, rl) != 0) {
                if (first == SIZE_MAX) {
                    first = i;
                    while (ours[i * rl + firstByte] == twin[i * rl + firstByte]) ++firstByte;
                }
                ++differing;
            }
        EXPECT_EQ(differing, 0u) << "first differing point " << first << ", field " << fieldAt(firstByte);
    }
}

TEST(LazLayered, ItemVersion4IsRefusedNotDecoded) {
    SKIP_WITHOUT_LAZ_DATA();
    // laz-perf 0.0.7 decodes this file wrongly because it treats version 4 as 3 (README).
    try {
        const LazReader r(kLaz + "loaders.gl/pdrf7-v4-1.4.laz");
        (void)r.decodeAll(1);
        ADD_FAILURE() << "item version 4 was decoded";
    } catch (const UnsupportedError& e) {
        EXPECT_NE(std::string(e.what()).find("version 4"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("pdrf7-v4-1.4.laz"), std::string::npos) << e.what();
    }
    // LAS 1.5 files with v4 items: refused (by the header or by the items), never decoded.
    for (const char* f : {"loaders.gl/pdrf9-1.5.laz", "loaders.gl/pdrf10-1.5.laz"}) {
        try {
            const LazReader r(kLaz + f);
            (void)r.decodeAll(1);
            ADD_FAILURE() << f << " was decoded";
        } catch (const Error& e) {
            EXPECT_TRUE(e.kind() == ErrorKind::Unsupported || e.kind() == ErrorKind::Parse) << e.what();
            EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
        }
    }
    // Our own factory says the same when handed a version-4 item list directly.
    LaszipVlr vlr = laszipVlrForFormat(7, 36);
    for (auto& it : vlr.items) it.version = 4;
    EXPECT_THROW((void)makeSelectiveLayeredDecoder(vlr, "x.laz"), UnsupportedError);
    EXPECT_THROW((void)makeLayeredChunkEncoder(vlr, "x.laz"), UnsupportedError);
}

/// Re-encodes every chunk of `file` and compares with the bytes its writer produced.
void expectIdenticalReencoding(const std::string& file, std::size_t& chunks) {
    const LazReader r(file);
    auto dec = makeChunkDecoder(r.laszip(), r.path());
    auto enc = makeChunkEncoder(r.laszip(), r.path());
    const std::size_t rl = r.header().recordLength;
    for (std::size_t i = 0; i < r.chunks().size(); ++i) {
        const ChunkInfo& c = r.chunks()[i];
        const std::vector<uint8_t> original = r.readBytes(c.offset, c.byteSize);
        std::vector<uint8_t> records(c.pointCount * rl);
        dec->decodeChunk(original.data(), original.size(), c.pointCount, records.data());
        std::vector<uint8_t> again;
        enc->encodeChunk(records.data(), c.pointCount, again);
        ASSERT_EQ(again.size(), original.size()) << "chunk " << i;
        EXPECT_TRUE(again == original) << "chunk " << i << " differs";
        ++chunks;
    }
}

TEST(LazLayered, EncoderReproducesTheOriginalWritersChunksByteForByte) {
    SKIP_WITHOUT_LAZ_DATA();
    // Writers: LASzip 2.2/3.4 (LAStools, laspy's), laz-perf 3.4 (random multi-channel fixtures,
    // PDAL's COPC), laz-rs 0.12 (PDRF 9/10). The same models, the same layer-changed decisions and
    // the same LASzip quirks give the same bytes.
    std::size_t chunks = 0;
    for (const HashCase& h : kCompressor3Files) {
        SCOPED_TRACE(h.file);
        expectIdenticalReencoding(kLaz + h.file, chunks);
    }
    EXPECT_EQ(chunks, 1u + 1 + 4 + 1 + 4 + 1 + 4 + 4 + 1 + 65 + 65 + 1);
}

TEST(LazLayered, SelectiveDecodingSkipsLayersButKeepsTheRequestedFields) {
    SKIP_WITHOUT_LAZ_DATA();
    const LazReader r(kLaz + "laspy/append-bug.laz");  // PDRF 8 + 3 extra bytes, a real scan
    const std::size_t rl = r.header().recordLength;
    const ChunkInfo& c = r.chunks().at(0);
    const std::vector<uint8_t> bytes = r.readBytes(c.offset, c.byteSize);
    std::vector<uint8_t> full(c.pointCount * rl), part(c.pointCount * rl);
    auto all = makeSelectiveLayeredDecoder(r.laszip(), r.path());
    all->decodeChunk(bytes.data(), bytes.size(), c.pointCount, full.data());
    auto some = makeSelectiveLayeredDecoder(r.laszip(), r.path(), kLayerZ | kLayerRgb);
    some->decodeChunk(bytes.data(), bytes.size(), c.pointCount, part.data());

    std::size_t gpsDiffer = 0;
    for (std::size_t i = 0; i < c.pointCount; ++i) {
        const uint8_t* a = full.data() + i * rl;
        const uint8_t* b = part.data() + i * rl;
        ASSERT_EQ(std::memcmp(a, b, 12), 0) << "XYZ of point " << i;
        ASSERT_EQ(std::memcmp(a + 14, b + 14, 1), 0) << "returns of point " << i;
        ASSERT_EQ(std::memcmp(a + 30, b + 30, 6), 0) << "RGB of point " << i;
        // Skipped layers repeat the chunk's first point.
        ASSERT_EQ(std::memcmp(b + 22, part.data() + 22, 8), 0) << "GPS of point " << i;
        ASSERT_EQ(std::memcmp(b + 36, part.data() + 36, 2), 0) << "NIR of point " << i;
        gpsDiffer += std::memcmp(a + 22, b + 22, 8) != 0;
    }
    EXPECT_GT(gpsDiffer, c.pointCount * 9 / 10);  // the real GPS times do change
    // Every layer byte is either decoded or skipped, and more than a third was skipped here.
    const uint64_t layerBytes = all->stats().decoded;
    EXPECT_EQ(some->stats().decoded + some->stats().skipped, layerBytes);
    EXPECT_GT(some->stats().skipped, layerBytes / 3);
    EXPECT_EQ(all->stats().skipped, 0u);
}

// ---- synthetic scans -------------------------------------------------------------------------

/// A scan that exercises every branch of the POINT14 coder: four scanner channels interleaved,
/// multi-return pulses, GPS times with regular steps, jumps that start new sequences, returns to
/// earlier sequences and differences of exactly 2^31, changing classes, flags, angles, sources,
/// colours, NIR and extra bytes.
std::vector<uint8_t> syntheticScan(int pdrf, std::size_t extraBytes, std::size_t n, uint32_t seed) {
    const std::size_t base = pdrf == 6 ? 30 : (pdrf == 7 ? 36 : 38);
    const std::size_t rl = base + extraBytes;
    std::vector<uint8_t> out(n * rl);
    std::mt19937 rng(seed);
    auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    int32_t x = 100000, y = -50000, z = 2000;
    uint32_t channel = 0;
    double gps[4] = {1.0e5, 2.5e5, 3.7e8, 12.0};
    int ret = 1, nret = 1;
    uint16_t rgb[4] = {1000, 2000, 3000, 4000};
    uint16_t source = 7;
    int16_t angle = 0;
    uint8_t cls = 2;
    for (std::size_t i = 0; i < n; ++i) {
        uint8_t* p = out.data() + i * rl;
        if (ret >= nret) {  // next pulse
            if (uni(0, 9) == 0) channel = uint32_t(uni(0, 3));
            nret = uni(0, 5) == 0 ? uni(2, 15) : 1;
            ret = 1;
            const int kind = uni(0, 99);
            double& g = gps[channel];
            if (kind < 85)
                g += 1.0e-5;
            else if (kind < 92)
                g += uni(1, 1000) * 1.0e-5;
            else if (kind < 96)
                g = -g;  // a huge jump: a new sequence
            else if (kind < 98)
                g = gps[uni(0, 3)];
            else {
                uint64_t b;
                std::memcpy(&b, &g, 8);
                b += uint64_t(1) << 63;  // high word differs by exactly 2^31
                std::memcpy(&g, &b, 8);
            }
            x += uni(-300, 300);
            y += uni(-300, 300);
            if (uni(0, 30) == 0) angle = int16_t(uni(-30000, 30000));
            if (uni(0, 200) == 0) source = uint16_t(uni(0, 65535));
        } else {
            ++ret;
            x += uni(-3, 3);
            y += uni(-3, 3);
        }
        z += uni(-100, 100);
        if (uni(0, 20) == 0) cls = uint8_t(uni(0, 255));
        std::memcpy(p, &x, 4);
        std::memcpy(p + 4, &y, 4);
        std::memcpy(p + 8, &z, 4);
        const uint16_t intensity = uint16_t(uni(0, 65535) >> uni(0, 16));
        std::memcpy(p + 12, &intensity, 2);
        p[14] = uint8_t(ret | (nret << 4));
        p[15] = uint8_t(uni(0, 15) * (uni(0, 10) == 0) | (channel << 4) | (uni(0, 1) << 6) | ((uni(0, 50) == 0) << 7));
        p[16] = cls;
        p[17] = uint8_t(uni(0, 3) == 0 ? uni(0, 255) : 0);
        std::memcpy(p + 18, &angle, 2);
        std::memcpy(p + 20, &source, 2);
        std::memcpy(p + 22, &gps[channel], 8);
        if (pdrf >= 7) {
            if (uni(0, 3) == 0)
                for (int k = 0; k < 4; ++k) rgb[k] = uint16_t(rgb[k] + uni(-600, 600));
            if (uni(0, 7) == 0) rgb[1] = rgb[2] = rgb[0];  // grey
            std::memcpy(p + 30, rgb, pdrf == 8 ? 8 : 6);
        }
        for (std::size_t e = 0; e < extraBytes; ++e) p[base + e] = uint8_t(e == 0 ? i : (e == 1 ? uni(0, 255) : 42));
    }
    return out;
}

TEST(LazLayered, SyntheticMultiChannelScansRoundTripThroughOurCodec) {
    for (const int pdrf : {6, 7, 8}) {
        for (const std::size_t extra : {std::size_t(0), std::size_t(3)}) {
            SCOPED_TRACE("PDRF " + std::to_string(pdrf) + " + " + std::to_string(extra) + " extra bytes");
            const std::size_t rl = (pdrf == 6 ? 30 : (pdrf == 7 ? 36 : 38)) + extra;
            const LaszipVlr vlr = laszipVlrForFormat(pdrf, uint16_t(rl));
            ASSERT_EQ(vlr.compressor, uint16_t(Compressor::LayeredChunked));
            const std::size_t n = 20000;
            const std::vector<uint8_t> records = syntheticScan(pdrf, extra, n, uint32_t(pdrf * 10 + extra));
            auto enc = makeChunkEncoder(vlr, "synthetic.laz");
            auto dec = makeChunkDecoder(vlr, "synthetic.laz");
            // Chunks of several sizes, including single points (just the raw point) and two.
            std::size_t at = 0, bytes = 0;
            for (const std::size_t chunk : {std::size_t(1), std::size_t(2), std::size_t(5000), std::size_t(14997)}) {
                std::vector<uint8_t> c;
                enc->encodeChunk(records.data() + at * rl, chunk, c);
                std::vector<uint8_t> back(chunk * rl);
                dec->decodeChunk(c.data(), c.size(), chunk, back.data());
                ASSERT_TRUE(std::memcmp(back.data(), records.data() + at * rl, back.size()) == 0) << "chunk of " << chunk;
                at += chunk;
                bytes += c.size();
            }
            EXPECT_LT(bytes, n * rl * 7 / 10);  // it does compress
        }
    }
}

TEST(LazLayered, OurPdrf6To8FilesDecodeIdenticallyInLazPerf) {
    // An independent decoder (laz-perf, npm, WebAssembly) must read what our compressor-3 encoder
    // wrote: multi-channel synthetic scans, 4000-point chunks plus a short last one.
    FENESTRA_ORACLE_OR_SKIP(lazperf, "laz-perf");
    (void)lazperf;
    test::TempDir dir;
    const std::string script = std::string(FENESTRA_SOURCE_DIR) + "/tests/oracles/laz_decode.js";
    for (const int pdrf : {6, 7, 8}) {
        const std::size_t extra = pdrf == 7 ? 2 : 0;
        const std::size_t rl = (pdrf == 6 ? 30 : (pdrf == 7 ? 36 : 38)) + extra;
        const std::size_t n = 10123;
        const std::vector<uint8_t> records = syntheticScan(pdrf, extra, n, uint32_t(pdrf + 70));
        LasHeader h;
        h.versionMinor = 4;
        h.pdrf = pdrf;
        h.recordLength = uint16_t(rl);
        h.scale[0] = h.scale[1] = h.scale[2] = 0.001;
        const std::string path = dir.file("pdrf" + std::to_string(pdrf) + ".laz");
        LazWriteOptions opt;
        opt.chunkSize = 4000;
        writeLaz(path, h, records.data(), n, {}, opt);
        EXPECT_EQ(LazReader(path).laszip().compressor, uint16_t(Compressor::LayeredChunked));
        const auto res = test::runOracle("node " + script + " " + path);
        ASSERT_EQ(res.exitCode, 0) << res.output;
        EXPECT_NE(res.output.find("\"points\":" + std::to_string(n)), std::string::npos) << res.output;
        EXPECT_NE(res.output.find("\"sha256\":\"" + test::sha256Hex(records.data(), records.size()) + "\""), std::string::npos)
            << "format " << pdrf << ": " << res.output;
    }
}

// ---- damaged chunks --------------------------------------------------------------------------

TEST(LazLayered, CorruptLayeredChunksGiveClearErrorsNeverACrash) {
    const LaszipVlr vlr = laszipVlrForFormat(8, 41);
    const std::vector<uint8_t> records = syntheticScan(8, 3, 3000, 99);
    auto enc = makeChunkEncoder(vlr, "x.laz");
    std::vector<uint8_t> chunk;
    enc->encodeChunk(records.data(), 3000, chunk);
    auto dec = makeChunkDecoder(vlr, "x.laz");
    std::vector<uint8_t> out(3000 * 41);

    auto expectError = [&](std::vector<uint8_t> bytes, uint64_t count, const char* needle) {
        try {
            dec->decodeChunk(bytes.data(), bytes.size(), count, out.data());
            ADD_FAILURE() << "no error (expected '" << needle << "')";
        } catch (const ChunkDataError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            EXPECT_LE(e.offsetInChunk(), bytes.size());
        }
    };
    // Cut inside the raw point, the count, the layer sizes, and the layers.
    expectError(std::vector<uint8_t>(chunk.begin(), chunk.begin() + 20), 3000, "shorter than its first point");
    expectError(std::vector<uint8_t>(chunk.begin(), chunk.begin() + 43), 3000, "point count");
    expectError(std::vector<uint8_t>(chunk.begin(), chunk.begin() + 60), 3000, "layer sizes");
    expectError(std::vector<uint8_t>(chunk.begin(), chunk.end() - 100), 3000, "runs past the chunk's end");
    // The chunk table and the chunk disagree on the count.
    expectError(chunk, 2999, "holds 3000 points");
    // A layer size that claims the whole address space.
    {
        std::vector<uint8_t> bad = chunk;
        const uint32_t huge = 0xFFFFFFF0u;
        std::memcpy(bad.data() + 41 + 4 + 4, &huge, 4);  // size of the Z layer
        expectError(bad, 3000, "runs past");
    }
    // Layers shortened consistently (sizes rewritten): the decoder runs dry and says so.
    {
        std::vector<uint8_t> bad(chunk.begin(), chunk.begin() + 45);
        uint32_t sizes[14];
        std::memcpy(sizes, chunk.data() + 45, sizeof sizes);
        std::vector<uint8_t> layers(chunk.begin() + 45 + sizeof sizes, chunk.end());
        std::vector<uint8_t> cutLayers;
        std::size_t at = 0;
        for (uint32_t& s : sizes) {
            const uint32_t keep = s / 4;
            cutLayers.insert(cutLayers.end(), layers.begin() + at, layers.begin() + at + keep);
            at += s;
            s = keep;
        }
        bad.insert(bad.end(), reinterpret_cast<uint8_t*>(sizes), reinterpret_cast<uint8_t*>(sizes) + sizeof sizes);
        bad.insert(bad.end(), cutLayers.begin(), cutLayers.end());
        expectError(bad, 3000, "truncated or corrupt");
    }
    // Random garbage in the layers: bounded work, then either an error or (undetectable) garbage
    // points, never a crash or a hang.
    std::mt19937 rng(5);
    int errors = 0;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<uint8_t> bad = chunk;
        const std::size_t from = 45 + 14 * 4;
        for (int k = 0; k < 1 + trial % 20; ++k) bad[from + rng() % (bad.size() - from)] ^= uint8_t(1 + rng() % 255);
        if (trial % 3 == 0) bad.resize(from + rng() % (bad.size() - from));
        try {
            dec->decodeChunk(bad.data(), bad.size(), 3000, out.data());
        } catch (const ChunkDataError&) {
            ++errors;
        }
    }
    EXPECT_GT(errors, 60);  // at least every truncated variant is caught
}

TEST(LazLayered, DamagedFileNamesFileChunkAndByte) {
    SKIP_WITHOUT_LAZ_DATA();
    // pdrf8-1.4.laz has 4 chunks of 256 points; overwrite the middle of chunk 2's layers.
    const std::string src = kLaz + "loaders.gl/pdrf8-1.4.laz";
    std::ifstream f(src, std::ios::binary);
    std::vector<char> d((std::istreambuf_iterator<char>(f)), {});
    const LazReader intact(src);
    const ChunkInfo c = intact.chunks().at(2);
    // Claim a layer size beyond the chunk (the XY layer's size field).
    const uint32_t huge = 0x7FFFFFFF;
    std::memcpy(d.data() + c.offset + 42 + 4, &huge, 4);
    test::TempDir dir;
    const std::string bad = (dir.path() / "damaged.laz").string();
    std::ofstream(bad, std::ios::binary).write(d.data(), std::streamsize(d.size()));
    const LazReader r(bad);
    try {
        (void)r.decodeAll(1);
        FAIL() << "damaged chunk decoded";
    } catch (const ParseError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(bad), std::string::npos) << m;
        EXPECT_NE(m.find("chunk 2"), std::string::npos) << m;
        EXPECT_NE(m.find("byte"), std::string::npos) << m;
    }
    // The streaming visit reads the chunks before it and reports the damage.
    std::string damage;
    const uint64_t visited = r.forEachChunk([](const uint8_t*, uint64_t, uint64_t) {}, &damage);
    EXPECT_EQ(visited, 512u);
    EXPECT_NE(damage.find("chunk 2"), std::string::npos) << damage;
}

}  // namespace
}  // namespace fenestra::laz
