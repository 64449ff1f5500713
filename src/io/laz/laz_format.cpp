// The LASzip VLR, the LAS header fields the LAZ layer reads, and the codec factory. The factory is
// where unknown variants are refused: an item version this code does not implement (LASzip 3.5's
// version 4) would decode to plausible garbage, so it is never passed to a codec.

#include "io/laz/laz_format.h"

#include "io/laz/laz_pointwise.h"

#include <cstdlib>
#include <cstring>

namespace fenestra::laz {
namespace {

template <class T>
void put(std::vector<uint8_t>& out, T v) {
    const std::size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &v, sizeof(T));
}

std::string itemText(const LazItem& it) {
    return itemTypeName(it.type) + " version " + std::to_string(it.version);
}

}  // namespace

std::string itemTypeName(uint16_t type) {
    static const char* const names[] = {"BYTE",        "SHORT",   "INT",    "LONG",     "FLOAT",
                                        "DOUBLE",      "POINT10", "GPSTIME11", "RGB12", "WAVEPACKET13",
                                        "POINT14",     "RGB14",   "RGBNIR14", "WAVEPACKET14", "BYTE14"};
    if (type < sizeof(names) / sizeof(names[0])) return names[type];
    return "item type " + std::to_string(type);
}

uint32_t LaszipVlr::recordLength() const {
    uint32_t n = 0;
    for (const LazItem& it : items) n += it.size;
    return n;
}

LaszipVlr parseLaszipVlr(const uint8_t* d, std::size_t size, const std::string& path, uint64_t fileOffset) {
    auto where = [&](uint64_t rel) { return "byte " + std::to_string(fileOffset + rel); };
    if (size < 34) throw ParseError(path, where(0), "LASzip VLR has " + std::to_string(size) + " bytes, needs at least 34");
    LaszipVlr v;
    v.compressor = loadLE<uint16_t>(d);
    v.coder = loadLE<uint16_t>(d + 2);
    v.versionMajor = d[4];
    v.versionMinor = d[5];
    v.revision = loadLE<uint16_t>(d + 6);
    v.options = loadLE<uint32_t>(d + 8);
    v.chunkSize = loadLE<uint32_t>(d + 12);
    v.numSpecialEvlrs = loadLE<int64_t>(d + 16);
    v.offsetSpecialEvlrs = loadLE<int64_t>(d + 24);
    const uint16_t n = loadLE<uint16_t>(d + 32);
    if (size < 34u + 6u * n)
        throw ParseError(path, where(32), "LASzip VLR lists " + std::to_string(n) + " items but has room for " + std::to_string((size - 34) / 6));
    for (uint16_t i = 0; i < n; ++i) {
        const uint8_t* p = d + 34 + 6 * i;
        v.items.push_back({loadLE<uint16_t>(p), loadLE<uint16_t>(p + 2), loadLE<uint16_t>(p + 4)});
    }
    if (v.compressor < 1 || v.compressor > 3)
        throw UnsupportedError(path, "unknown LAZ compressor " + std::to_string(v.compressor) +
                                         " (known: 1 pointwise, 2 pointwise chunked, 3 layered chunked)");
    if (v.coder != 0) throw UnsupportedError(path, "unknown LAZ entropy coder " + std::to_string(v.coder) + " (only 0, arithmetic, exists)");
    if (v.items.empty()) throw ParseError(path, where(32), "LASzip VLR lists no items");
    return v;
}

std::vector<uint8_t> serializeLaszipVlr(const LaszipVlr& v) {
    std::vector<uint8_t> out;
    out.reserve(34 + 6 * v.items.size());
    put<uint16_t>(out, v.compressor);
    put<uint16_t>(out, v.coder);
    out.push_back(v.versionMajor);
    out.push_back(v.versionMinor);
    put<uint16_t>(out, v.revision);
    put<uint32_t>(out, v.options);
    put<uint32_t>(out, v.chunkSize);
    put<int64_t>(out, v.numSpecialEvlrs);
    put<int64_t>(out, v.offsetSpecialEvlrs);
    put<uint16_t>(out, uint16_t(v.items.size()));
    for (const LazItem& it : v.items) {
        put<uint16_t>(out, it.type);
        put<uint16_t>(out, it.size);
        put<uint16_t>(out, it.version);
    }
    return out;
}

LaszipVlr laszipVlrForFormat(int pdrf, uint16_t recordLength, uint32_t chunkSize) {
    static constexpr uint16_t kBase[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
    if (pdrf < 0 || pdrf > 10) throw UnsupportedError("", "LAZ cannot store point format " + std::to_string(pdrf));
    if (recordLength < kBase[pdrf])
        throw UnsupportedError("", "record length " + std::to_string(recordLength) + " is shorter than point format " + std::to_string(pdrf) + " needs");
    LaszipVlr v;
    v.chunkSize = chunkSize;
    v.versionMajor = 3;
    v.versionMinor = 4;
    v.revision = 3;
    const uint16_t extra = uint16_t(recordLength - kBase[pdrf]);
    auto add = [&](ItemType t, uint16_t size, uint16_t version) { v.items.push_back({uint16_t(t), size, version}); };
    if (pdrf <= 5) {
        v.compressor = uint16_t(Compressor::PointwiseChunked);
        add(ItemType::Point10, 20, 2);
        if (pdrf == 1 || pdrf >= 3) add(ItemType::GpsTime11, 8, 2);
        if (pdrf == 2 || pdrf == 3 || pdrf == 5) add(ItemType::Rgb12, 6, 2);
        if (pdrf >= 4) add(ItemType::Wavepacket13, 29, 1);
        if (extra) add(ItemType::Byte, extra, 2);
    } else {
        v.compressor = uint16_t(Compressor::LayeredChunked);
        add(ItemType::Point14, 30, 3);
        if (pdrf == 7) add(ItemType::Rgb14, 6, 3);
        if (pdrf == 8 || pdrf == 10) add(ItemType::RgbNir14, 8, 3);
        if (pdrf == 9 || pdrf == 10) add(ItemType::Wavepacket14, 29, 3);
        if (extra) add(ItemType::Byte14, extra, 3);
    }
    return v;
}

std::vector<VlrRef> parseVlrs(const uint8_t* area, std::size_t size, uint64_t areaOffset, uint32_t count, const std::string& path) {
    std::vector<VlrRef> out;
    std::size_t pos = 0;
    auto runsIntoPoints = [&](uint32_t v) {
        return ParseError(path, "byte " + std::to_string(areaOffset + pos),
                          "VLR " + std::to_string(v) + " of " + std::to_string(count) + " runs into the point data");
    };
    for (uint32_t v = 0; v < count; ++v) {
        if (pos + 54 > size) throw runsIntoPoints(v);
        const uint8_t* p = area + pos;
        VlrRef ref;
        ref.userId = fixedString(p + 2, 16);
        ref.recordId = loadLE<uint16_t>(p + 18);
        ref.payloadSize = loadLE<uint16_t>(p + 20);
        ref.description = fixedString(p + 22, 32);
        ref.payloadOffset = areaOffset + pos + 54;
        if (pos + 54 + ref.payloadSize > size) throw runsIntoPoints(v);
        pos += 54 + static_cast<std::size_t>(ref.payloadSize);
        out.push_back(std::move(ref));
    }
    return out;
}

int declaredEpsg(const std::vector<VlrRef>& vlrs, const uint8_t* area, uint64_t areaOffset) {
    int code = 0;
    for (const VlrRef& v : vlrs) {
        if (v.extended || v.userId != "LASF_Projection") continue;
        const uint8_t* p = area + (v.payloadOffset - areaOffset);
        const std::size_t n = static_cast<std::size_t>(v.payloadSize);
        if (v.recordId == 34735 && n >= 8) {
            // Header (version, revision, minor, key count), then 4 × u16 per key: id, location
            // (0: the value is inline), count, value.
            const unsigned keys = loadLE<uint16_t>(p + 6);
            for (unsigned k = 0; k < keys && 8 + 8 * (k + 1) <= n; ++k) {
                const uint8_t* e = p + 8 + 8 * k;
                const uint16_t id = loadLE<uint16_t>(e), location = loadLE<uint16_t>(e + 2);
                if (location == 0 && (id == 3072 || (id == 2048 && code == 0))) code = loadLE<uint16_t>(e + 6);
            }
        } else if (v.recordId == 2112) {
            const std::string wkt(reinterpret_cast<const char*>(p), n);
            const std::size_t at = wkt.rfind("AUTHORITY[\"EPSG\",\"");
            if (at != std::string::npos) code = std::atoi(wkt.c_str() + at + 18);
        }
    }
    return code;
}

LasHeader parseLasHeader(const uint8_t* d, std::size_t size, const std::string& path) {
    if (size < 4 || std::memcmp(d, "LASF", 4) != 0) throw ParseError(path, "byte 0", "not a LAS/LAZ file (no LASF signature)");
    if (size < 227) throw ParseError(path, "byte " + std::to_string(size), "file ends inside the LAS header (" + std::to_string(size) + " of 227 bytes)");
    LasHeader h;
    h.versionMajor = d[24];
    h.versionMinor = d[25];
    h.headerSize = loadLE<uint16_t>(d + 94);
    h.pointOffset = loadLE<uint32_t>(d + 96);
    h.numVlrs = loadLE<uint32_t>(d + 100);
    h.formatByte = d[104];
    h.pdrf = h.formatByte & 0x3F;
    h.recordLength = loadLE<uint16_t>(d + 105);
    h.legacyPointCount = loadLE<uint32_t>(d + 107);
    h.pointCount = h.legacyPointCount;
    for (int i = 0; i < 3; ++i) {
        h.scale[i] = loadLE<double>(d + 131 + 8 * i);
        h.offset[i] = loadLE<double>(d + 155 + 8 * i);
        h.maxXYZ[i] = loadLE<double>(d + 179 + 16 * i);
        h.minXYZ[i] = loadLE<double>(d + 187 + 16 * i);
    }
    if (h.versionMajor != 1 || h.versionMinor > 5)
        throw UnsupportedError(path, "LAS version " + std::to_string(h.versionMajor) + "." + std::to_string(h.versionMinor) + " is not supported");
    if (h.headerSize < 227 || h.headerSize > size) throw ParseError(path, "byte 94", "bad LAS header size " + std::to_string(h.headerSize));
    if (h.versionMinor >= 4 && h.headerSize >= 375) {
        const uint64_t count64 = loadLE<uint64_t>(d + 247);
        if (count64 != 0 || h.pointCount == 0) h.pointCount = count64;
        h.evlrOffset = loadLE<uint64_t>(d + 235);
        h.numEvlrs = loadLE<uint32_t>(d + 243);
    }
    if (h.pointOffset < h.headerSize) throw ParseError(path, "byte 96", "offset to point data " + std::to_string(h.pointOffset) + " lies inside the header");
    return h;
}

namespace {

/// Checks the item list against the compressor; throws UnsupportedError naming what is refused.
void validateItems(const LaszipVlr& vlr, const std::string& path) {
    if (vlr.items.empty()) throw UnsupportedError(path, "LAZ item list is empty");
    for (size_t i = 0; i < vlr.items.size(); ++i) {
        const LazItem& it = vlr.items[i];
        const std::string what = "LAZ item " + std::to_string(i) + " is " + itemText(it) + ": ";
        if (it.type <= uint16_t(ItemType::Wavepacket13)) {
            if (vlr.compressor == uint16_t(Compressor::LayeredChunked))
                throw UnsupportedError(path, what + "compressor 3 (layered) holds only the LAS 1.4 items POINT14..BYTE14");
            if (it.type >= uint16_t(ItemType::Short) && it.type <= uint16_t(ItemType::Double))
                throw UnsupportedError(path, what + "this item type is not implemented (no LASzip writer produces it)");
            if (it.version < 1 || it.version > 2)
                throw UnsupportedError(path, what + "only item versions 1 and 2 are defined for it");
        } else if (it.type <= uint16_t(ItemType::Byte14)) {
            if (vlr.compressor != uint16_t(Compressor::LayeredChunked))
                throw UnsupportedError(path, what + "LAS 1.4 items need compressor 3 (layered chunked), the file says " + std::to_string(vlr.compressor));
            if (it.version != 3)
                throw UnsupportedError(path, what + (it.version == 4 ? "item version 4 (LASzip 3.5) is not supported; only version 3 is decoded"
                                                                     : "only item version 3 is supported"));
        } else {
            throw UnsupportedError(path, what + "unknown item type");
        }
    }
    const uint16_t first = vlr.items[0].type;
    if (vlr.compressor == uint16_t(Compressor::LayeredChunked) ? first != uint16_t(ItemType::Point14) : first != uint16_t(ItemType::Point10))
        throw UnsupportedError(path, "LAZ item list must start with " + std::string(vlr.compressor == 3 ? "POINT14" : "POINT10") + ", it starts with " +
                                         itemTypeName(first));
}

}  // namespace

std::unique_ptr<ChunkDecoder> makeChunkDecoder(const LaszipVlr& vlr, const std::string& path) {
    validateItems(vlr, path);
    switch (Compressor(vlr.compressor)) {
        case Compressor::Pointwise:
        case Compressor::PointwiseChunked: return makePointwiseChunkDecoder(vlr, path);
        case Compressor::LayeredChunked: return makeLayeredChunkDecoder(vlr, path);
        default: break;
    }
    throw UnsupportedError(path, "unknown LAZ compressor " + std::to_string(vlr.compressor));
}

std::unique_ptr<ChunkEncoder> makeChunkEncoder(const LaszipVlr& vlr, const std::string& path) {
    validateItems(vlr, path);
    switch (Compressor(vlr.compressor)) {
        case Compressor::PointwiseChunked: return makePointwiseChunkEncoder(vlr, path);
        case Compressor::LayeredChunked: return makeLayeredChunkEncoder(vlr, path);
        default: break;
    }
    throw UnsupportedError(path, "the LAZ writer encodes compressors 2 and 3 only, not " + std::to_string(vlr.compressor));
}

}  // namespace fenestra::laz
