// LAZ writer. Layout: header | VLRs (caller's, then LASzip's) | i64 chunk-table offset | chunks |
// chunk table. The table offset is patched in at finish(), once the table's position is known.

#include "io/laz/laz_writer.h"

#include "io/laz/arithmetic_coder.h"
#include "io/laz/integer_compressor.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

namespace fenestra::laz {
namespace {

void putFixed(uint8_t* p, const std::string& s, std::size_t n) {
    std::memset(p, 0, n);
    std::memcpy(p, s.data(), std::min(n, s.size()));
}

}  // namespace

LazWriter::LazWriter(const std::string& path, const LasHeader& header, std::vector<VlrData> vlrs, LazWriteOptions options)
    : m_path(path), m_tmpPath(path + ".tmp-laz"), m_header(header), m_vlrs(std::move(vlrs)), m_options(options) {
    if (m_options.chunkSize == 0 || m_options.chunkSize == LaszipVlr::kVariableChunkSize) m_options.chunkSize = 50000;
    try {
        m_laszip = laszipVlrForFormat(header.pdrf, header.recordLength, m_options.variableChunks ? LaszipVlr::kVariableChunkSize : m_options.chunkSize);
    } catch (const UnsupportedError& e) {
        throw UnsupportedError(path, e.what() + 2);  // drop the empty path's ": "
    }
    m_encoder = makeChunkEncoder(m_laszip, path);
    if (header.pdrf >= 6) m_header.versionMinor = 4;
    if (m_header.versionMinor < 2) m_header.versionMinor = 2;
    if (m_header.versionMinor > 4) m_header.versionMinor = 4;
    m_header.versionMajor = 1;
    for (const VlrData& v : m_vlrs)
        if (v.payload.size() > 65535) throw InvalidArgumentError(path + ": VLR '" + v.userId + "' has more than 65535 bytes");
    m_file = std::fopen(m_tmpPath.c_str(), "wb");
    if (!m_file) throw IoError(path, std::string("cannot create: ") + std::strerror(errno));
    writeHeaderAndVlrs();
}

LazWriter::~LazWriter() {
    if (m_file) std::fclose(m_file);
    if (!m_finished) std::remove(m_tmpPath.c_str());
}

void LazWriter::put(const void* data, std::size_t size) {
    if (size && std::fwrite(data, 1, size, m_file) != size) throw IoError(m_path, std::string("write failed: ") + std::strerror(errno));
    m_pos += size;
}

void LazWriter::writeHeaderAndVlrs() {
    const uint16_t headerSize = m_header.versionMinor >= 4 ? 375 : (m_header.versionMinor == 3 ? 235 : 227);
    const std::vector<uint8_t> laszip = serializeLaszipVlr(m_laszip);
    uint64_t vlrBytes = 54 + laszip.size();
    for (const VlrData& v : m_vlrs) vlrBytes += 54 + v.payload.size();
    m_header.headerSize = headerSize;
    m_header.numVlrs = uint32_t(m_vlrs.size() + 1);
    m_header.pointOffset = uint32_t(headerSize + vlrBytes);
    std::vector<uint8_t> h(headerSize, 0);  // filled completely at finish(); zeros for now
    put(h.data(), h.size());
    auto putVlr = [&](const std::string& user, uint16_t id, const std::string& desc, const std::vector<uint8_t>& payload) {
        uint8_t vh[54];
        storeLE<uint16_t>(vh, 0);
        putFixed(vh + 2, user, 16);
        storeLE<uint16_t>(vh + 18, id);
        storeLE<uint16_t>(vh + 20, uint16_t(payload.size()));
        putFixed(vh + 22, desc, 32);
        put(vh, 54);
        put(payload.data(), payload.size());
    };
    for (const VlrData& v : m_vlrs) putVlr(v.userId, v.recordId, v.description, v.payload);
    putVlr("laszip encoded", 22204, "Fenestra LAZ writer", laszip);
    const int64_t placeholder = -1;
    put(&placeholder, 8);
}

void LazWriter::write(const uint8_t* records, uint64_t count) {
    if (m_finished) throw InvalidArgumentError(m_path + ": LAZ writer already finished");
    const std::size_t len = m_header.recordLength;
    const bool legacy = m_header.pdrf <= 5;
    for (uint64_t i = 0; i < count; ++i) {
        const uint8_t* r = records + i * len;
        // Header statistics: integer bounding box and points per return number.
        for (int a = 0; a < 3; ++a) {
            int32_t v;
            std::memcpy(&v, r + 4 * a, 4);
            if (m_points == 0 && m_chunkPoints == 0 && i == 0) m_min[a] = m_max[a] = v;
            m_min[a] = std::min(m_min[a], v);
            m_max[a] = std::max(m_max[a], v);
        }
        const unsigned ret = legacy ? (r[14] & 7) : (r[14] & 15);
        if (ret >= 1 && ret <= 15) ++m_returns[ret - 1];
    }
    uint64_t done = 0;
    while (done < count) {
        const uint64_t room = m_options.variableChunks ? count - done : std::min<uint64_t>(count - done, m_options.chunkSize - m_chunkPoints);
        m_chunkRecords.insert(m_chunkRecords.end(), records + done * len, records + (done + room) * len);
        m_chunkPoints += room;
        done += room;
        if (!m_options.variableChunks && m_chunkPoints == m_options.chunkSize) flushChunk();
    }
}

void LazWriter::endChunk() {
    if (m_options.variableChunks) flushChunk();
}

void LazWriter::flushChunk() {
    if (m_chunkPoints == 0) return;
    if (m_chunkPoints > std::numeric_limits<uint32_t>::max()) throw InvalidArgumentError(m_path + ": LAZ chunk of more than 2^32 points");
    m_chunkBytes.clear();
    m_encoder->encodeChunk(m_chunkRecords.data(), m_chunkPoints, m_chunkBytes);
    if (m_chunkBytes.size() > std::numeric_limits<uint32_t>::max()) throw InvalidArgumentError(m_path + ": LAZ chunk larger than 4 GB");
    put(m_chunkBytes.data(), m_chunkBytes.size());
    m_tableCounts.push_back(uint32_t(m_chunkPoints));
    m_tableSizes.push_back(uint32_t(m_chunkBytes.size()));
    m_points += m_chunkPoints;
    m_chunkPoints = 0;
    m_chunkRecords.clear();
}

void LazWriter::finish() {
    if (m_finished) return;
    flushChunk();
    // Chunk table: version 0, count, then per chunk (count,) byte size coded against the previous.
    const uint64_t tableOffset = m_pos;
    const uint32_t head[2] = {0, uint32_t(m_tableSizes.size())};
    put(head, 8);
    if (!m_tableSizes.empty()) {
        ArithmeticEncoder enc;
        IntegerCompressor ic(32, 2);
        uint32_t prevCount = 0, prevSize = 0;
        for (std::size_t i = 0; i < m_tableSizes.size(); ++i) {
            if (m_options.variableChunks) {
                ic.compress(enc, int32_t(prevCount), int32_t(m_tableCounts[i]), 0);
                prevCount = m_tableCounts[i];
            }
            ic.compress(enc, int32_t(prevSize), int32_t(m_tableSizes[i]), 1);
            prevSize = m_tableSizes[i];
        }
        enc.done();
        put(enc.bytes().data(), enc.bytes().size());
    }
    // Header, now that counts and bounds are known.
    std::vector<uint8_t> h(m_header.headerSize, 0);
    std::memcpy(h.data(), "LASF", 4);
    h[24] = 1;
    h[25] = m_header.versionMinor;
    putFixed(h.data() + 26, "Fenestra", 32);
    putFixed(h.data() + 58, "Fenestra LAZ writer", 32);
    storeLE<uint16_t>(h.data() + 94, m_header.headerSize);
    storeLE<uint32_t>(h.data() + 96, m_header.pointOffset);
    storeLE<uint32_t>(h.data() + 100, m_header.numVlrs);
    h[104] = uint8_t(m_header.pdrf | 0x80);  // bit 7: compressed (LASzip's convention)
    storeLE<uint16_t>(h.data() + 105, m_header.recordLength);
    const bool legacyFits = m_header.pdrf <= 5 && m_points <= std::numeric_limits<uint32_t>::max();
    storeLE<uint32_t>(h.data() + 107, legacyFits ? uint32_t(m_points) : 0u);
    for (int r = 0; r < 5; ++r) storeLE<uint32_t>(h.data() + 111 + 4 * r, legacyFits ? uint32_t(std::min<uint64_t>(m_returns[r], UINT32_MAX)) : 0u);
    for (int a = 0; a < 3; ++a) {
        storeLE<double>(h.data() + 131 + 8 * a, m_header.scale[a]);
        storeLE<double>(h.data() + 155 + 8 * a, m_header.offset[a]);
        const double lo = m_points ? m_min[a] * m_header.scale[a] + m_header.offset[a] : 0.0;
        const double hi = m_points ? m_max[a] * m_header.scale[a] + m_header.offset[a] : 0.0;
        storeLE<double>(h.data() + 179 + 16 * a, hi);
        storeLE<double>(h.data() + 187 + 16 * a, lo);
    }
    if (m_header.headerSize >= 375) {
        storeLE<uint64_t>(h.data() + 247, m_points);
        for (int r = 0; r < 15; ++r) storeLE<uint64_t>(h.data() + 255 + 8 * r, m_returns[r]);
    }
    if (std::fseek(m_file, 0, SEEK_SET) != 0) throw IoError(m_path, "seek failed");
    if (std::fwrite(h.data(), 1, h.size(), m_file) != h.size()) throw IoError(m_path, "write failed");
    if (std::fseek(m_file, long(m_header.pointOffset), SEEK_SET) != 0) throw IoError(m_path, "seek failed");
    const int64_t off = int64_t(tableOffset);
    if (std::fwrite(&off, 1, 8, m_file) != 8) throw IoError(m_path, "write failed");
    const bool ok = std::fflush(m_file) == 0;
    std::fclose(m_file);
    m_file = nullptr;
    if (!ok) throw IoError(m_path, std::string("write failed: ") + std::strerror(errno));
    if (std::rename(m_tmpPath.c_str(), m_path.c_str()) != 0) throw IoError(m_path, std::string("cannot rename into place: ") + std::strerror(errno));
    m_finished = true;
}

void writeLaz(const std::string& path, const LasHeader& header, const uint8_t* records, uint64_t count, std::vector<VlrData> vlrs,
              LazWriteOptions options) {
    LazWriter w(path, header, std::move(vlrs), options);
    w.write(records, count);
    w.finish();
}

}  // namespace fenestra::laz
