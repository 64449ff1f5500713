// PointCloud <-> LAZ. Writing builds LAS point records chunk by chunk (never the whole file's
// records at once) and hands them to LazWriter.

#include "io/laz/laz_point_cloud.h"

#include "io/laz/copc_writer.h"
#include "io/laz/laz_reader.h"
#include "io/laz/laz_writer.h"
#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace fenestra::laz {
namespace {

std::vector<std::string> propertiesOf(int pdrf, const LazReader& r) {
    std::vector<std::string> props{"x", "y", "z", "intensity", "return_number", "number_of_returns", "classification"};
    if (pdrf == 1 || pdrf >= 3) props.push_back("gps_time");
    if (pdrf == 2 || pdrf == 3 || pdrf == 5 || pdrf == 7 || pdrf == 8 || pdrf == 10) props.insert(props.end(), {"red", "green", "blue"});
    if (pdrf == 8 || pdrf == 10) props.push_back("nir");
    if (pdrf == 4 || pdrf == 5 || pdrf == 9 || pdrf == 10) props.push_back("wave_packet");
    static constexpr int kBase[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
    if (r.header().recordLength > kBase[pdrf]) props.push_back("extra_bytes(" + std::to_string(r.header().recordLength - kBase[pdrf]) + ")");
    return props;
}

// Millimetres from an offset at the lower corner rounded to metres (keeps integers small).
LasHeader millimetreHeader(const std::string& path, const PointCloud& cloud) {
    glm::dvec3 lo(0.0), hi(0.0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const glm::dvec3 w = cloud.world(i);
        lo = i ? glm::min(lo, w) : w;
        hi = i ? glm::max(hi, w) : w;
    }
    LasHeader h;
    for (int a = 0; a < 3; ++a) {
        h.scale[a] = 0.001;
        h.offset[a] = std::floor(lo[a]);
        if ((hi[a] - h.offset[a]) / h.scale[a] > 2.1e9)
            throw InvalidArgumentError(path + ": the cloud spans more than 2000 km, beyond LAS's 32-bit millimetre coordinates");
    }
    return h;
}

// The scalars that have LAS fields of their own (null when the cloud has none of that name).
struct LasFields {
    explicit LasFields(const PointCloud& c)
        : gps(c.scalar("gps_time")), ret(c.scalar("return_number")), num(c.scalar("number_of_returns")), cls(c.scalar("classification")) {}
    const ScalarField *gps, *ret, *num, *cls;
};

long scalarOr(const ScalarField* s, std::size_t i, long fallback, long lo, long hi) {
    return s ? std::clamp(std::lround(s->values[i]), lo, hi) : fallback;
}

}  // namespace

void writeCopcPointCloud(const std::string& path, const PointCloud& cloud, const CopcWriteOptions& options) {
    const std::size_t n = cloud.size();
    const LasFields fields(cloud);
    const ScalarField *gps = fields.gps, *ret = fields.ret, *num = fields.num, *cls = fields.cls;
    const bool rgb = cloud.hasColors();
    LasHeader h = millimetreHeader(path, cloud);
    h.versionMinor = 4;
    h.pdrf = rgb ? 7 : 6;
    h.recordLength = rgb ? 36 : 30;
    std::vector<uint8_t> recs(n * h.recordLength, 0);
    for (std::size_t i = 0; i < n; ++i) {
        uint8_t* r = recs.data() + i * h.recordLength;
        const glm::dvec3 w = cloud.world(i);
        for (int a = 0; a < 3; ++a) storeLE<int32_t>(r + 4 * a, int32_t(std::llround((w[a] - h.offset[a]) / h.scale[a])));
        const float inten = cloud.hasIntensity() ? cloud.intensity[i] : 0.0f;
        storeLE<uint16_t>(r + 12, uint16_t(std::clamp(std::lround(inten), 0L, 65535L)));
        r[14] = uint8_t(scalarOr(ret, i, 1, 0, 15) | (scalarOr(num, i, 1, 0, 15) << 4));  // PDRF 6: 4-bit return number / count
        r[16] = uint8_t(scalarOr(cls, i, 0, 0, 255));
        storeLE<double>(r + 22, gps ? double(gps->values[i]) : 0.0);
        if (rgb)
            for (int c = 0; c < 3; ++c) storeLE<uint16_t>(r + 30 + 2 * c, uint16_t(cloud.colors[i][c] * 257));
    }
    writeCopc(path, h, recs.data(), n, options);
}

void writeLazPointCloud(const std::string& path, const PointCloud& cloud) {
    const std::size_t n = cloud.size();
    const LasFields fields(cloud);
    const ScalarField *gps = fields.gps, *ret = fields.ret, *num = fields.num, *cls = fields.cls;
    const bool rgb = cloud.hasColors();
    const int pdrf = gps ? (rgb ? 3 : 1) : (rgb ? 2 : 0);
    static constexpr uint16_t kBase[4] = {20, 28, 26, 34};
    // Extra float dimensions: normals (as nx/ny/nz, which readers map back to normals) and every
    // scalar that has no LAS field of its own.
    std::vector<std::pair<std::string, const float*>> extras;
    if (cloud.hasNormals()) {
        extras.push_back({"nx", nullptr});
        extras.push_back({"ny", nullptr});
        extras.push_back({"nz", nullptr});
    }
    for (const ScalarField& s : cloud.scalars)
        if (&s != gps && &s != ret && &s != num && &s != cls) extras.push_back({s.name, s.values.data()});
    const uint16_t recordLength = uint16_t(kBase[pdrf] + 4 * extras.size());

    LasHeader h = millimetreHeader(path, cloud);
    h.versionMinor = 2;
    h.pdrf = pdrf;
    h.recordLength = recordLength;
    std::vector<VlrData> vlrs;
    if (!extras.empty()) {
        VlrData eb{"LASF_Spec", 4, "Extra bytes", std::vector<uint8_t>(192 * extras.size(), 0)};
        for (std::size_t k = 0; k < extras.size(); ++k) {
            uint8_t* d = eb.payload.data() + 192 * k;
            d[2] = 9;  // float
            std::memcpy(d + 4, extras[k].first.data(), std::min<std::size_t>(32, extras[k].first.size()));
        }
        vlrs.push_back(std::move(eb));
    }
    LazWriter writer(path, h, std::move(vlrs));
    const std::size_t block = 50000;
    std::vector<uint8_t> recs;
    for (std::size_t start = 0; start < n; start += block) {
        const std::size_t m = std::min(block, n - start);
        recs.assign(m * recordLength, 0);
        for (std::size_t j = 0; j < m; ++j) {
            const std::size_t i = start + j;
            uint8_t* r = recs.data() + j * recordLength;
            const glm::dvec3 w = cloud.world(i);
            for (int a = 0; a < 3; ++a) storeLE<int32_t>(r + 4 * a, int32_t(std::llround((w[a] - h.offset[a]) / h.scale[a])));
            const float inten = cloud.hasIntensity() ? cloud.intensity[i] : 0.0f;
            storeLE<uint16_t>(r + 12, uint16_t(std::clamp(std::lround(inten), 0L, 65535L)));
            r[14] = uint8_t(scalarOr(ret, i, 1, 0, 7) | (scalarOr(num, i, 1, 0, 7) << 3));
            r[15] = uint8_t(scalarOr(cls, i, 0, 0, 31));
            std::size_t off = 20;
            if (gps) {
                storeLE<double>(r + off, double(gps->values[i]));
                off += 8;
            }
            if (rgb) {
                for (int c = 0; c < 3; ++c) storeLE<uint16_t>(r + off + 2 * c, uint16_t(cloud.colors[i][c] * 257));
                off += 6;
            }
            for (std::size_t k = 0; k < extras.size(); ++k) {
                const float v = extras[k].second ? extras[k].second[i] : cloud.normals[i][int(k)];
                storeLE<float>(r + off + 4 * k, v);
            }
        }
        writer.write(recs.data(), m);
    }
    writer.finish();
}

bool isLazFile(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    uint8_t h[105];
    const bool ok = std::fread(h, 1, sizeof h, f) == sizeof h;
    std::fclose(f);
    return ok && std::memcmp(h, "LASF", 4) == 0 && (h[104] & 0xC0) != 0;
}

LazSummary summarizeLaz(const std::string& path) {
    const LazReader r(path);
    const LasHeader& h = r.header();
    LazSummary s;
    s.format = "LAZ " + std::to_string(h.versionMajor) + "." + std::to_string(h.versionMinor) + " format " + std::to_string(h.pdrf) +
               " (compressor " + std::to_string(r.laszip().compressor) + ", " +
               (r.laszip().compressor == 1 ? std::string("no chunks")
                                           : r.laszip().variableChunks() ? std::string("variable chunks") : std::to_string(r.laszip().chunkSize) + "-point chunks") +
               ")";
    s.headerPoints = h.pointCount;
    s.properties = propertiesOf(h.pdrf, r);
    int32_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    const std::size_t len = h.recordLength;
    std::string decodeDamage;
    s.readPoints = r.forEachChunk(
        [&](const uint8_t* recs, uint64_t count, uint64_t) {
            for (uint64_t i = 0; i < count; ++i) {
                for (int a = 0; a < 3; ++a) {
                    int32_t v;
                    std::memcpy(&v, recs + i * len + 4 * a, 4);
                    if (!s.any) lo[a] = hi[a] = v;
                    lo[a] = std::min(lo[a], v);
                    hi[a] = std::max(hi[a], v);
                }
                s.any = true;
            }
        },
        &decodeDamage);
    for (int a = 0; a < 3; ++a) {
        s.min[a] = lo[a] * h.scale[a] + h.offset[a];
        s.max[a] = hi[a] * h.scale[a] + h.offset[a];
    }
    s.damage = r.damage();
    if (!decodeDamage.empty()) s.damage += (s.damage.empty() ? "" : "; ") + decodeDamage;
    if (s.damage.empty() && s.readPoints != s.headerPoints)
        s.damage = "header says " + std::to_string(s.headerPoints) + " points, " + std::to_string(s.readPoints) + " decoded";
    return s;
}

}  // namespace fenestra::laz
