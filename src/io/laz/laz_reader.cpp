// LAZ file reader: positioned reads only (no mapping), so what stays in memory is the chunk table
// plus whatever chunk the caller is decoding.

#include "io/laz/laz_reader.h"

#include "io/laz/arithmetic_coder.h"
#include "io/laz/integer_compressor.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <exception>
#include <fcntl.h>
#include <mutex>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace fenestra::laz {
namespace {

std::string byteAt(uint64_t offset) { return "byte " + std::to_string(offset); }

// The most points a chunk of `bytes` compressed bytes can hold. 50 000 identical points take ~300
// bytes (~170 points per byte), so 1000 per byte (plus slack for tiny chunks) never refuses a real
// chunk, while a corrupt count cannot make a reader allocate terabytes of records.
bool plausibleChunk(uint64_t points, uint64_t bytes) { return points <= (bytes + 1024) * 1000; }

}  // namespace

LazReader::LazReader(const std::string& path) : m_path(path) {
    m_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (m_fd < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(m_fd, &st) != 0) {
        ::close(m_fd);
        throw IoError(path, std::string("cannot stat: ") + std::strerror(errno));
    }
    m_fileSize = uint64_t(st.st_size);
    try {
        const std::vector<uint8_t> head = readBytes(0, std::min<uint64_t>(m_fileSize, 512));
        m_header = parseLasHeader(head.data(), head.size(), path);
        if (m_header.pointOffset > m_fileSize)
            throw ParseError(path, "byte 96", "offset to point data " + std::to_string(m_header.pointOffset) + " lies outside the file (" +
                                                  std::to_string(m_fileSize) + " bytes)");
        // VLRs lie between the header and the point data.
        const std::vector<uint8_t> vlrBytes = readBytes(m_header.headerSize, m_header.pointOffset - m_header.headerSize);
        m_vlrs = parseVlrs(vlrBytes.data(), vlrBytes.size(), m_header.headerSize, m_header.numVlrs, path);
        bool haveLaszip = false;
        for (const VlrRef& ref : m_vlrs)
            if (ref.userId == "laszip encoded" && ref.recordId == 22204) {
                m_laszip = parseLaszipVlr(vlrBytes.data() + (ref.payloadOffset - m_header.headerSize), ref.payloadSize, path, ref.payloadOffset);
                haveLaszip = true;
            }
        if (!haveLaszip)
            throw UnsupportedError(path, "no LASzip VLR (user id 'laszip encoded', record 22204): not a LAZ file");
        if (m_laszip.recordLength() != m_header.recordLength)
            throw ParseError(path, "byte 105", "LASzip items cover " + std::to_string(m_laszip.recordLength()) + " bytes per point, the header says " +
                                                   std::to_string(m_header.recordLength));
        // Refuse unknown codecs now, not at the first chunk.
        (void)makeChunkDecoder(m_laszip, path);
        // EVLRs (LAS 1.4): kept as references; a broken EVLR list ends the list, points stay readable.
        uint64_t epos = m_header.evlrOffset;
        for (uint32_t e = 0; e < m_header.numEvlrs && epos >= m_header.pointOffset && epos + 60 <= m_fileSize; ++e) {
            const std::vector<uint8_t> h = readBytes(epos, 60);
            VlrRef ref;
            ref.userId = fixedString(h.data() + 2, 16);
            ref.recordId = loadLE<uint16_t>(h.data() + 18);
            ref.payloadSize = loadLE<uint64_t>(h.data() + 20);
            ref.description = fixedString(h.data() + 28, 32);
            ref.payloadOffset = epos + 60;
            ref.extended = true;
            if (ref.payloadSize > m_fileSize - ref.payloadOffset) break;
            epos = ref.payloadOffset + ref.payloadSize;
            m_vlrs.push_back(std::move(ref));
        }
        readChunkTable();
    } catch (...) {
        ::close(m_fd);
        m_fd = -1;
        throw;
    }
}

LazReader::~LazReader() {
    if (m_fd >= 0) ::close(m_fd);
}

std::vector<uint8_t> LazReader::readBytes(uint64_t offset, uint64_t size) const {
    if (offset > m_fileSize || size > m_fileSize - offset)
        throw ParseError(m_path, byteAt(std::min(offset, m_fileSize)),
                         "file ends before byte " + std::to_string(offset + size) + " (" + std::to_string(m_fileSize) + " bytes)");
    std::vector<uint8_t> out(size);
    uint64_t done = 0;
    while (done < size) {
        const ssize_t r = ::pread(m_fd, out.data() + done, size - done, off_t(offset + done));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) throw IoError(m_path, "read failed at byte " + std::to_string(offset + done) + (r < 0 ? std::string(": ") + std::strerror(errno) : ""));
        done += uint64_t(r);
    }
    return out;
}

uint64_t LazReader::readablePoints() const {
    uint64_t n = 0;
    for (const ChunkInfo& c : m_chunks) n += c.pointCount;
    return n;
}

void LazReader::chunkError(std::size_t index, uint64_t offset, const std::string& problem) const {
    throw ParseError(m_path, "chunk " + std::to_string(index) + " at byte " + std::to_string(offset), problem);
}

void LazReader::readChunkTable() {
    const uint64_t total = m_header.pointCount;
    const uint64_t dataStart = m_header.pointOffset;
    // Point data ends at the first EVLR when there is one after it, else at the end of the file.
    uint64_t dataEnd = m_fileSize;
    if (m_header.numEvlrs && m_header.evlrOffset > dataStart && m_header.evlrOffset <= m_fileSize) dataEnd = m_header.evlrOffset;
    if (total == 0) return;

    if (m_laszip.compressor == uint16_t(Compressor::Pointwise)) {
        // Compressor 1: one stream for all points, no chunk table and no table pointer.
        if (!plausibleChunk(total, dataEnd - dataStart)) {
            m_damage = "the header's " + std::to_string(total) + " points cannot fit in " + std::to_string(dataEnd - dataStart) +
                       " bytes of point data (0 of " + std::to_string(total) + " points readable)";
            return;
        }
        m_chunks.push_back({dataStart, dataEnd - dataStart, total, 0});
        return;
    }
    if (dataStart + 8 > m_fileSize) {
        m_damage = "file ends at byte " + std::to_string(m_fileSize) + ", before the chunk table pointer at byte " +
                   std::to_string(dataStart) + " (0 of " + std::to_string(total) + " points readable)";
        return;
    }
    const uint64_t chunksStart = dataStart + 8;
    int64_t tableOffset = loadLE<int64_t>(readBytes(dataStart, 8).data());
    if (tableOffset == -1 && m_fileSize >= 8) {
        // A writer that could not seek back stores the table's offset in the file's last 8 bytes.
        tableOffset = loadLE<int64_t>(readBytes(m_fileSize - 8, 8).data());
    }
    std::string problem;
    std::vector<ChunkInfo> chunks;
    if (tableOffset <= 0 || uint64_t(tableOffset) < chunksStart || uint64_t(tableOffset) > m_fileSize - 8) {
        problem = "chunk table offset " + std::to_string(tableOffset) + " (stored at byte " + std::to_string(dataStart) + ") lies outside the file (" +
                  std::to_string(m_fileSize) + " bytes)";
    } else {
        const uint64_t tpos = uint64_t(tableOffset);
        const std::vector<uint8_t> th = readBytes(tpos, 8);
        const uint32_t version = loadLE<uint32_t>(th.data()), count = loadLE<uint32_t>(th.data() + 4);
        if (version != 0) {
            problem = "chunk table at byte " + std::to_string(tpos) + " has version " + std::to_string(version) + " (expected 0)";
        } else if (count == 0 || count > total || count > (tpos - chunksStart)) {
            problem = "chunk table at byte " + std::to_string(tpos) + " lists " + std::to_string(count) + " chunks for " + std::to_string(total) +
                      " points and " + std::to_string(tpos - chunksStart) + " bytes";
        } else {
            // Entries are arithmetic coded: per chunk its point count (variable chunks only) and its
            // byte size, each predicted from the previous chunk's.
            const uint64_t avail = std::min<uint64_t>(m_fileSize - tpos - 8, uint64_t(count) * 20 + 64);
            const std::vector<uint8_t> tb = readBytes(tpos + 8, avail);
            ArithmeticDecoder dec(tb.data(), tb.size());
            IntegerCompressor ic(32, 2);
            const bool variable = m_laszip.variableChunks();
            uint32_t prevCount = 0, prevSize = 0;
            uint64_t offset = chunksStart, first = 0;
            for (uint32_t i = 0; i < count; ++i) {
                uint32_t n = m_laszip.chunkSize;
                if (variable) n = prevCount = uint32_t(ic.decompress(dec, int32_t(prevCount), 0));
                const uint32_t bytes = prevSize = uint32_t(ic.decompress(dec, int32_t(prevSize), 1));
                if (!variable && first + n > total) n = uint32_t(total - first);
                chunks.push_back({offset, bytes, n, first});
                offset += bytes;
                first += n;
            }
            if (dec.overran()) {
                problem = "chunk table at byte " + std::to_string(tpos) + " is cut off";
            } else if (offset > tpos) {
                problem = "chunk table at byte " + std::to_string(tpos) + " gives chunks that run past it (to byte " + std::to_string(offset) + ")";
            } else if (first != total && std::all_of(chunks.begin(), chunks.end(), [](const ChunkInfo& c) {
                           return c.byteSize > 0 && c.pointCount > 0 && plausibleChunk(c.pointCount, c.byteSize);
                       })) {
                problem = "chunk table lists " + std::to_string(first) + " points, the header says " + std::to_string(total);
                if (first > total) {
                    // Keep the chunks the header's count covers.
                    while (!chunks.empty() && chunks.back().firstPoint >= total) chunks.pop_back();
                    if (!chunks.empty()) chunks.back().pointCount = total - chunks.back().firstPoint;
                }
                m_chunks = std::move(chunks);
                m_damage = problem + " (" + std::to_string(readablePoints()) + " of " + std::to_string(total) + " points readable)";
                return;
            } else {
                for (std::size_t i = 0; i < chunks.size(); ++i) {
                    const ChunkInfo& c = chunks[i];
                    if (c.byteSize == 0 || c.pointCount == 0 || !plausibleChunk(c.pointCount, c.byteSize)) {
                        problem = "chunk table entry " + std::to_string(i) + " (" + std::to_string(c.pointCount) + " points in " +
                                  std::to_string(c.byteSize) + " bytes) is impossible";
                        break;
                    }
                }
            }
            if (problem.empty()) {
                m_chunks = std::move(chunks);
                return;
            }
        }
    }
    walkChunks(chunksStart, dataEnd, problem);
}

void LazReader::walkChunks(uint64_t chunksStart, uint64_t dataEnd, const std::string& why) {
    // Without a usable table, chunks of a fixed size can still be found one after the other: each
    // one ends where its decoder stopped reading. Walk as far as chunks decode.
    const uint64_t total = m_header.pointCount;
    m_chunks.clear();
    std::string stop;
    if (m_laszip.variableChunks()) {
        stop = "variable-size chunks cannot be located without it";
    } else {
        auto decoder = makeChunkDecoder(m_laszip, m_path);
        uint64_t offset = chunksStart, first = 0;
        std::vector<uint8_t> records;
        while (first < total) {
            const uint64_t n = std::min<uint64_t>(m_laszip.chunkSize, total - first);
            // A chunk is at most a raw record per point plus coder overhead; read what is there.
            const uint64_t maxBytes = std::min<uint64_t>(dataEnd - std::min(offset, dataEnd), n * (m_header.recordLength + 8) + 64);
            if (maxBytes == 0) {
                stop = "file ends at byte " + std::to_string(offset) + " before chunk " + std::to_string(m_chunks.size());
                break;
            }
            if (!plausibleChunk(n, maxBytes)) {
                stop = "chunk " + std::to_string(m_chunks.size()) + " at byte " + std::to_string(offset) + " cannot hold " + std::to_string(n) +
                       " points in the " + std::to_string(maxBytes) + " bytes left";
                break;
            }
            const std::vector<uint8_t> bytes = readBytes(offset, maxBytes);
            records.resize(n * m_header.recordLength);
            try {
                decoder->decodeChunk(bytes.data(), bytes.size(), n, records.data());
            } catch (const ChunkDataError& e) {
                stop = "chunk " + std::to_string(m_chunks.size()) + " at byte " + std::to_string(offset) + " does not decode (" + e.what() + ")";
                break;
            }
            const uint64_t used = decoder->lastChunkBytes();
            if (used == 0 || used > bytes.size()) {
                stop = "chunk " + std::to_string(m_chunks.size()) + " at byte " + std::to_string(offset) + ": its end cannot be located";
                break;
            }
            m_chunks.push_back({offset, used, n, first});
            offset += used;
            first += n;
        }
    }
    m_damage = why + "; " + (stop.empty() ? "all chunks were found by walking them" : stop) + " (" + std::to_string(readablePoints()) +
               " of " + std::to_string(total) + " points readable)";
    if (stop.empty() && readablePoints() == total) m_damage.clear();  // only the table was bad, every point is there
}

void LazReader::decodeChunkAt(ChunkDecoder& decoder, uint64_t offset, uint64_t byteSize, uint64_t pointCount, uint8_t* out,
                              std::size_t chunkIndex) const {
    if (offset > m_fileSize || byteSize > m_fileSize - offset)
        chunkError(chunkIndex, offset, "chunk of " + std::to_string(byteSize) + " bytes runs past the end of the file (" + std::to_string(m_fileSize) + " bytes)");
    const std::vector<uint8_t> bytes = readBytes(offset, byteSize);
    try {
        decoder.decodeChunk(bytes.data(), bytes.size(), pointCount, out);
    } catch (const ChunkDataError& e) {
        chunkError(chunkIndex, offset, std::string(e.what()) + " (noticed at byte " + std::to_string(offset + e.offsetInChunk()) + ")");
    }
}

uint64_t LazReader::forEachChunk(const ChunkVisitor& visit, std::string* damageOut) const {
    auto decoder = makeChunkDecoder(m_laszip, m_path);
    std::vector<uint8_t> records;
    uint64_t visited = 0;
    for (std::size_t i = 0; i < m_chunks.size(); ++i) {
        const ChunkInfo& c = m_chunks[i];
        records.resize(c.pointCount * m_header.recordLength);
        try {
            decodeChunkAt(*decoder, c.offset, c.byteSize, c.pointCount, records.data(), i);
        } catch (const ParseError& e) {
            if (!damageOut) throw;
            *damageOut = e.what();
            return visited;
        }
        visit(records.data(), c.pointCount, c.firstPoint);
        visited += c.pointCount;
    }
    return visited;
}

std::vector<uint8_t> LazReader::decodeAll(unsigned threads) const {
    const uint64_t n = readablePoints();
    std::vector<uint8_t> out(n * m_header.recordLength);
    if (m_chunks.empty()) return out;
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    threads = unsigned(std::min<std::size_t>(threads, m_chunks.size()));
    if (threads <= 1) {
        auto decoder = makeChunkDecoder(m_laszip, m_path);
        for (std::size_t i = 0; i < m_chunks.size(); ++i) {
            const ChunkInfo& c = m_chunks[i];
            decodeChunkAt(*decoder, c.offset, c.byteSize, c.pointCount, out.data() + c.firstPoint * m_header.recordLength, i);
        }
        return out;
    }
    // Chunks are independent (models reset per chunk): threads take the next chunk index. The error
    // reported is the one of the earliest failing chunk, as a sequential decode would report it.
    std::atomic<std::size_t> next{0};
    std::mutex errorMutex;
    std::size_t errorChunk = SIZE_MAX;
    std::exception_ptr error;
    auto work = [&] {
        try {
            auto decoder = makeChunkDecoder(m_laszip, m_path);
            for (std::size_t i = next++; i < m_chunks.size(); i = next++) {
                const ChunkInfo& c = m_chunks[i];
                try {
                    decodeChunkAt(*decoder, c.offset, c.byteSize, c.pointCount, out.data() + c.firstPoint * m_header.recordLength, i);
                } catch (...) {
                    std::lock_guard<std::mutex> lock(errorMutex);
                    if (i < errorChunk) {
                        errorChunk = i;
                        error = std::current_exception();
                    }
                }
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(errorMutex);
            if (!error) error = std::current_exception();
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    return out;
}

}  // namespace fenestra::laz
