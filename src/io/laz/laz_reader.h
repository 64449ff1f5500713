#pragma once
// The LAZ file level: header, VLRs (LASzip VLR, extra bytes), the chunk table, EVLRs, and chunk
// decoding — whole-file (chunk-parallel) or streaming (one chunk in memory at a time).
//
// The file is read with positioned reads (pread), never mapped, so a streaming visit of a large file
// holds the chunk table, one chunk's compressed bytes and one chunk's records, nothing more.
//
// Damaged files: when the chunk table is missing (offset 0 / -1 without a trailing pointer), points
// outside the file, is garbage, or disagrees with the header's point count, the reader recovers what
// it can: with fixed-size chunks it walks the chunks from the start of the point data (each chunk
// ends where its decoder stopped reading), as far as they decode; with variable-size chunks it
// cannot locate chunks without the table. chunks() then lists the chunks found, readablePoints()
// counts their points and damage() says what is missing. Intact files have an empty damage().
//
// Errors (constructor): IoError (cannot open/read), ParseError (not LAS, truncated header/VLRs,
// malformed LASzip VLR, naming the file and byte), UnsupportedError (not compressed, unknown
// compressor/items). Decoding errors: ParseError naming the file, chunk index and absolute byte
// offset.

#include "io/laz/laz_format.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fenestra::laz {

struct ChunkInfo {
    uint64_t offset = 0;      // absolute file offset of the chunk's first byte
    uint64_t byteSize = 0;    // compressed bytes
    uint64_t pointCount = 0;  // points in the chunk
    uint64_t firstPoint = 0;  // index of its first point in the file
};

class LazReader {
public:
    /// Opens `path` and reads header, VLRs, EVLRs and the chunk table. Throws as described above.
    explicit LazReader(const std::string& path);
    ~LazReader();
    LazReader(const LazReader&) = delete;
    LazReader& operator=(const LazReader&) = delete;

    const std::string& path() const { return m_path; }
    const LasHeader& header() const { return m_header; }
    const LaszipVlr& laszip() const { return m_laszip; }
    const std::vector<VlrRef>& vlrs() const { return m_vlrs; }    // VLRs and EVLRs in file order
    const std::vector<ChunkInfo>& chunks() const { return m_chunks; }  // complete chunks only
    uint64_t fileSize() const { return m_fileSize; }

    /// Points in complete, addressable chunks (== header().pointCount for an intact file).
    uint64_t readablePoints() const;
    /// Empty for an intact file; otherwise what is missing (without the path), e.g. "chunk table
    /// offset 0 (stored at byte 227) lies outside the file ...; ... (100000 of 250000 points readable)".
    const std::string& damage() const { return m_damage; }

    /// Reads `size` bytes at `offset` (throws ParseError when the file is shorter).
    std::vector<uint8_t> readBytes(uint64_t offset, uint64_t size) const;

    /// Decodes the chunk at `offset` with `byteSize` compressed bytes and `pointCount` points into
    /// `out` (pointCount * recordLength bytes) with `decoder` (from makeChunkDecoder(laszip())).
    /// For COPC: the hierarchy gives offset, size and count of each node's chunk.
    void decodeChunkAt(ChunkDecoder& decoder, uint64_t offset, uint64_t byteSize, uint64_t pointCount,
                       uint8_t* out, std::size_t chunkIndex = 0) const;

    /// Visits every readable chunk in file order, one at a time: `visit(records, count, firstPoint)`.
    /// Memory: one chunk. Returns the points visited. Throws ParseError on a chunk that fails to
    /// decode (after visiting the chunks before it).
    /// With `damageOut`, a chunk that fails to decode ends the visit instead of throwing and its
    /// error message is stored there (what `info` reports for a damaged file).
    using ChunkVisitor = std::function<void(const uint8_t* records, uint64_t count, uint64_t firstPoint)>;
    uint64_t forEachChunk(const ChunkVisitor& visit, std::string* damageOut = nullptr) const;

    /// All readable points' records in file order, chunks decoded on `threads` threads (0: all cores).
    std::vector<uint8_t> decodeAll(unsigned threads = 0) const;

private:
    void readChunkTable();
    void walkChunks(uint64_t chunksStart, uint64_t dataEnd, const std::string& why);
    [[noreturn]] void chunkError(std::size_t index, uint64_t offset, const std::string& problem) const;

    std::string m_path;
    int m_fd = -1;
    uint64_t m_fileSize = 0;
    LasHeader m_header;
    LaszipVlr m_laszip;
    std::vector<VlrRef> m_vlrs;
    std::vector<ChunkInfo> m_chunks;
    std::string m_damage;
};

}  // namespace fenestra::laz
