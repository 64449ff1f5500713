#pragma once
// LAZ (LASzip-compressed LAS): the LASzip VLR, the LAS header fields the codec needs, and the
// chunk-level codec interface every compressor implements.
//
// ---- For LAZ-layered (compressor 3 / COPC) — where to plug in ---------------------------------
//  * Implement makeLayeredChunkDecoder / makeLayeredChunkEncoder (declared at the bottom of this
//    header) in src/io/laz/laz_items_v3.cpp. If that file does not exist yet when the factory
//    (laz_format.cpp) is committed, a stub throwing UnsupportedError is committed there; overwrite
//    it wholesale.
//  * makeChunkDecoder / makeChunkEncoder (the factory) already checks for compressor 3 that every
//    item is POINT14 / RGB14 / RGBNIR14 / WAVEPACKET14 / BYTE14 with version 3 and that the
//    items start with POINT14, and refuses everything else (item version 4 of LASzip 3.5 included)
//    with UnsupportedError, so your factory only sees item lists it must handle.
//  * ChunkDecoder::decodeChunk gets the whole chunk (for compressor 3: raw first point, u32 point
//    count, layer sizes, layers) and the point count from the chunk table (for fixed-size chunks the
//    file layer computes it: chunkSize, fewer in the last chunk). Write pointCount * recordLength
//    raw LAS point-record bytes to `out`. On inconsistent bytes throw ChunkDataError (below) with the
//    byte offset inside the chunk; the file layer turns it into a ParseError naming file, chunk and
//    absolute byte offset. Check ArithmeticDecoder::overran() after each layer.
//  * ChunkEncoder::encodeChunk gets pointCount raw records and appends the chunk's bytes to `out`;
//    the file layer writes them and records the chunk table entry.
//  * The arithmetic coder and IntegerCompressor (arithmetic_coder.h, integer_compressor.h) take a
//    memory span / own vector, and IntegerCompressor's models are independent of the coder, so one
//    ArithmeticDecoder per layer works.
//  * The file layer (laz_reader.h: LazReader, chunk table, streaming visitor) gives COPC what it
//    needs to decode one chunk at a given offset with a given byte size and point count:
//    LazReader::decodeChunkAt().
// ------------------------------------------------------------------------------------------------
//
// Errors: parseLaszipVlr throws ParseError (malformed VLR, naming file and byte) or
// UnsupportedError (unknown compressor, coder, item type or version); the factories throw
// UnsupportedError for item lists they do not implement.

#include "model/error.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace fenestra::laz {

/// Little-endian field access (LAS and LAZ are little-endian; so are the machines we build for).
template <class T>
inline T loadLE(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}
template <class T>
inline void storeLE(uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof(T));
}
/// A NUL-padded fixed-width text field (user ids, descriptions), without the padding.
inline std::string fixedString(const uint8_t* p, std::size_t n) {
    std::size_t len = 0;
    while (len < n && p[len] != 0) ++len;
    return std::string(reinterpret_cast<const char*>(p), len);
}

/// LASzip item types (the `type` of an item in the LASzip VLR).
enum class ItemType : uint16_t {
    Byte = 0,  // extra bytes, LAS 1.0–1.3 point formats
    Short = 1,
    Integer = 2,
    Long = 3,
    Float = 4,
    Double = 5,
    Point10 = 6,  // the 20 bytes every format 0–5 record starts with
    GpsTime11 = 7,
    Rgb12 = 8,
    Wavepacket13 = 9,
    Point14 = 10,  // the 30 bytes every format 6–10 record starts with
    Rgb14 = 11,
    RgbNir14 = 12,
    Wavepacket14 = 13,
    Byte14 = 14,
};

std::string itemTypeName(uint16_t type);

struct LazItem {
    uint16_t type = 0;     // ItemType
    uint16_t size = 0;     // bytes of the record this item covers
    uint16_t version = 0;  // 1 (compressor 1), 2 (compressor 2), 3 (compressor 3); 4 is refused
};

enum class Compressor : uint16_t { None = 0, Pointwise = 1, PointwiseChunked = 2, LayeredChunked = 3 };

/// The LASzip VLR (user id "laszip encoded", record id 22204).
struct LaszipVlr {
    static constexpr uint32_t kVariableChunkSize = 0xFFFFFFFFu;

    uint16_t compressor = 2;  // Compressor
    uint16_t coder = 0;       // 0 = arithmetic, the only one that exists
    uint8_t versionMajor = 2, versionMinor = 2;
    uint16_t revision = 0;
    uint32_t options = 0;
    uint32_t chunkSize = 50000;  // points per chunk, or kVariableChunkSize (chunk table holds counts)
    int64_t numSpecialEvlrs = -1, offsetSpecialEvlrs = -1;
    std::vector<LazItem> items;

    /// Variable chunks: the chunk table stores each chunk's point count. A chunk size of 0 is a known
    /// LAStools writer bug (LAStools issue #253) and is read as variable too.
    bool variableChunks() const { return chunkSize == kVariableChunkSize || chunkSize == 0; }
    /// Sum of the item sizes: must equal the header's point record length.
    uint32_t recordLength() const;
};

/// Parses the VLR payload `data[0, size)`; `fileOffset` is where it starts in the file (for
/// messages). Throws as described at the top.
LaszipVlr parseLaszipVlr(const uint8_t* data, std::size_t size, const std::string& path, uint64_t fileOffset);
/// The payload bytes (34 + 6 * items) of `vlr`.
std::vector<uint8_t> serializeLaszipVlr(const LaszipVlr& vlr);

/// The VLR our writer uses for point format `pdrf` with `recordLength`-byte records: compressor 2
/// (item version 2) for formats 0–5, compressor 3 (item version 3) for 6–10; bytes beyond the
/// format's base size become a BYTE (v2) / BYTE14 (v3) item. Throws UnsupportedError for other pdrf.
LaszipVlr laszipVlrForFormat(int pdrf, uint16_t recordLength, uint32_t chunkSize = 50000);

/// The LAS public header fields the LAZ layer needs (offsets per the LAS 1.0–1.4 specification).
struct LasHeader {
    uint8_t versionMajor = 1, versionMinor = 2;
    uint16_t headerSize = 227;
    uint32_t pointOffset = 0;  // offset to point data: always used (may exceed header + VLRs)
    uint32_t numVlrs = 0;
    uint8_t formatByte = 0;  // raw byte 104: bits 6/7 set mark LAZ
    int pdrf = 0;            // formatByte & 0x3F
    uint16_t recordLength = 0;
    uint64_t pointCount = 0;  // 64-bit count for LAS 1.4 when set, else the legacy count
    uint32_t legacyPointCount = 0;
    uint64_t evlrOffset = 0;  // LAS 1.4: start of the first EVLR (0 = none)
    uint32_t numEvlrs = 0;
    double scale[3] = {1, 1, 1}, offset[3] = {0, 0, 0};
    double minXYZ[3] = {0, 0, 0}, maxXYZ[3] = {0, 0, 0};
};

/// Parses the header at `data[0, size)`. Throws ParseError (not LAS, truncated) naming `path`.
LasHeader parseLasHeader(const uint8_t* data, std::size_t size, const std::string& path);

/// A variable length record as found in the file (payload not copied).
struct VlrRef {
    std::string userId;
    uint16_t recordId = 0;
    std::string description;
    uint64_t payloadOffset = 0;  // absolute file offset of the payload
    uint64_t payloadSize = 0;
    bool extended = false;  // an EVLR (after the point data, 60-byte header)
};

/// The `count` VLRs in `area`, the `size` bytes between the LAS header and the point data, which
/// start at file offset `areaOffset` (the header size). Throws ParseError naming `path` and the
/// byte where a record runs into the point data.
std::vector<VlrRef> parseVlrs(const uint8_t* area, std::size_t size, uint64_t areaOffset, uint32_t count, const std::string& path);

/// The EPSG code the projection VLRs among `vlrs` (from parseVlrs over `area`) declare, 0 when
/// none: user id "LASF_Projection", GeoKeyDirectory (record 34735) ProjectedCSTypeGeoKey 3072, else
/// GeographicTypeGeoKey 2048; OGC WKT (record 2112) its last EPSG AUTHORITY. EVLRs are not read.
int declaredEpsg(const std::vector<VlrRef>& vlrs, const uint8_t* area, uint64_t areaOffset);

/// Thrown by chunk codecs on bytes that cannot be a valid chunk. `offsetInChunk` is the byte inside
/// the chunk where the problem was noticed (for arithmetic-coded data: how far the decoder had read).
class ChunkDataError : public std::runtime_error {
public:
    ChunkDataError(uint64_t offsetInChunk, const std::string& problem)
        : std::runtime_error(problem), m_offset(offsetInChunk) {}
    uint64_t offsetInChunk() const { return m_offset; }

private:
    uint64_t m_offset;
};

/// Decodes whole chunks of one file's point layout. One instance per thread: it holds the models.
class ChunkDecoder {
public:
    virtual ~ChunkDecoder() = default;
    /// Decodes `pointCount` records from the chunk bytes `data[0, size)` into `out`
    /// (pointCount * recordLength bytes). Throws ChunkDataError. Models are reset per chunk, so
    /// chunks can be decoded in any order by any instance.
    virtual void decodeChunk(const uint8_t* data, std::size_t size, uint64_t pointCount, uint8_t* out) = 0;
    /// Bytes the last decodeChunk consumed (0: unknown). Lets the file layer walk a file whose
    /// chunk table is missing: the next chunk starts where this one ended. Optional.
    virtual uint64_t lastChunkBytes() const { return 0; }
};

/// Encodes whole chunks. One instance per thread.
class ChunkEncoder {
public:
    virtual ~ChunkEncoder() = default;
    /// Appends the compressed chunk for `pointCount` records at `records` to `out`.
    virtual void encodeChunk(const uint8_t* records, uint64_t pointCount, std::vector<uint8_t>& out) = 0;
};

/// Picks the codecs for `vlr`'s compressor and items. Throws UnsupportedError naming `path` for
/// compressors / item types / item versions not implemented (item version 4 among them).
std::unique_ptr<ChunkDecoder> makeChunkDecoder(const LaszipVlr& vlr, const std::string& path);
std::unique_ptr<ChunkEncoder> makeChunkEncoder(const LaszipVlr& vlr, const std::string& path);

/// Compressor 3 (layered chunked, item version 3), implemented in laz_items_v3.cpp. Called by the
/// factories above only after they validated the item list (see the top of this file).
std::unique_ptr<ChunkDecoder> makeLayeredChunkDecoder(const LaszipVlr& vlr, const std::string& path);
std::unique_ptr<ChunkEncoder> makeLayeredChunkEncoder(const LaszipVlr& vlr, const std::string& path);

}  // namespace fenestra::laz
