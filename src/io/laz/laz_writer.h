#pragma once
// LAZ writer: LAS header, VLRs (the caller's plus the LASzip VLR), compressed chunks, chunk table.
// Point formats 0–5 are written with compressor 2 (item version 2), 6–10 with compressor 3 (item
// version 3, implemented in laz_items_v3.cpp). Points are buffered one chunk at a time, so memory
// stays at one chunk whatever the file size. The file is written beside the target and renamed
// into place by finish(), so a failed write never leaves a half file under the target name.
//
// The header's point count, bounding box and return counts are computed from the records written;
// the caller gives version, point format, record length, scale and offset.
//
// Errors: IoError (cannot create/write/rename), UnsupportedError (a point format the codecs do not
// encode), InvalidArgumentError (records of the wrong size / writing after finish()).

#include "io/laz/laz_format.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace fenestra::laz {

/// A VLR to store (payload ≤ 65535 bytes).
struct VlrData {
    std::string userId;
    uint16_t recordId = 0;
    std::string description;
    std::vector<uint8_t> payload;
};

struct LazWriteOptions {
    uint32_t chunkSize = 50000;  // points per chunk (LASzip's default)
    bool variableChunks = false;  // write the point count of every chunk in the table (chunk size 0xFFFFFFFF)
};

class LazWriter {
public:
    /// `header`: versionMinor (2, 3 or 4; 4 forced for formats 6–10), pdrf, recordLength, scale, offset.
    LazWriter(const std::string& path, const LasHeader& header, std::vector<VlrData> vlrs = {}, LazWriteOptions options = {});
    ~LazWriter();  // without finish(): removes the temporary file
    LazWriter(const LazWriter&) = delete;
    LazWriter& operator=(const LazWriter&) = delete;

    /// Appends `count` raw point records (header.recordLength bytes each).
    void write(const uint8_t* records, uint64_t count);
    /// Ends the current chunk early (variable chunks: e.g. one chunk per octree node). Fixed chunks ignore it.
    void endChunk();
    /// Flushes the last chunk, writes the chunk table, patches the header and renames into place.
    void finish();

    uint64_t pointsWritten() const { return m_points; }

private:
    void flushChunk();
    void put(const void* data, std::size_t size);
    void writeHeaderAndVlrs();

    std::string m_path, m_tmpPath;
    LasHeader m_header;
    std::vector<VlrData> m_vlrs;
    LazWriteOptions m_options;
    LaszipVlr m_laszip;
    std::unique_ptr<ChunkEncoder> m_encoder;
    std::FILE* m_file = nullptr;
    uint64_t m_pos = 0;
    std::vector<uint8_t> m_chunkRecords, m_chunkBytes;
    uint64_t m_chunkPoints = 0;
    std::vector<uint32_t> m_tableCounts, m_tableSizes;
    uint64_t m_points = 0;
    uint64_t m_returns[15] = {};
    int32_t m_min[3] = {0, 0, 0}, m_max[3] = {0, 0, 0};
    bool m_finished = false;
};

/// Writes `count` records in one call (convenience over LazWriter).
void writeLaz(const std::string& path, const LasHeader& header, const uint8_t* records, uint64_t count, std::vector<VlrData> vlrs = {},
              LazWriteOptions options = {});

}  // namespace fenestra::laz
