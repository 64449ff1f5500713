// COPC writer: a subsampling octree over the records, one compressor-3 chunk per node.

#include "io/laz/copc_writer.h"

#include "io/laz/arithmetic_coder.h"
#include "io/laz/integer_compressor.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <vector>

namespace fenestra::laz {
namespace {

template <class T>
void put(std::vector<uint8_t>& out, std::size_t at, T v) {
    std::memcpy(out.data() + at, &v, sizeof v);
}
void putText(std::vector<uint8_t>& out, std::size_t at, const char* text, std::size_t width) {
    std::memcpy(out.data() + at, text, std::min(std::strlen(text), width));  // zero-padded by the caller
}

/// The 54-byte VLR header.
std::vector<uint8_t> vlrHeader(const char* user, uint16_t id, uint16_t length, const char* description) {
    std::vector<uint8_t> h(54, 0);
    putText(h, 2, user, 16);
    put<uint16_t>(h, 18, id);
    put<uint16_t>(h, 20, length);
    putText(h, 22, description, 32);
    return h;
}

struct Node {
    int32_t d, x, y, z;
    uint64_t offset = 0;
    uint32_t bytes = 0, points = 0;
};

class File {
public:
    File(const std::string& path, const std::string& tmp) : m_path(path), m_tmp(tmp) {
        m_f = std::fopen(tmp.c_str(), "wb");
        if (!m_f) throw IoError(path, std::string("cannot create: ") + std::strerror(errno));
    }
    ~File() {
        if (m_f) {
            std::fclose(m_f);
            std::remove(m_tmp.c_str());
        }
    }
    void write(const void* data, std::size_t n) {
        if (n && std::fwrite(data, 1, n, m_f) != n) throw IoError(m_path, std::string("cannot write: ") + std::strerror(errno));
        m_pos += n;
    }
    void write(const std::vector<uint8_t>& v) { write(v.data(), v.size()); }
    void patch(uint64_t at, const void* data, std::size_t n) {
        if (std::fseek(m_f, long(at), SEEK_SET) != 0 || std::fwrite(data, 1, n, m_f) != n || std::fseek(m_f, 0, SEEK_END) != 0)
            throw IoError(m_path, "cannot write the header");
    }
    uint64_t pos() const { return m_pos; }
    void finish() {
        const int closed = std::fclose(m_f);
        m_f = nullptr;
        if (closed != 0 || std::rename(m_tmp.c_str(), m_path.c_str()) != 0) {
            std::remove(m_tmp.c_str());
            throw IoError(m_path, std::string("cannot write: ") + std::strerror(errno));
        }
    }

private:
    std::string m_path, m_tmp;
    std::FILE* m_f = nullptr;
    uint64_t m_pos = 0;
};

}  // namespace

CopcWriteResult writeCopc(const std::string& path, const LasHeader& in, const uint8_t* records, uint64_t count, const CopcWriteOptions& options) {
    if (in.pdrf < 6 || in.pdrf > 8) throw InvalidArgumentError(path + ": COPC stores point formats 6, 7 and 8, not " + std::to_string(in.pdrf));
    static constexpr uint16_t kBase[3] = {30, 36, 38};
    if (in.recordLength < kBase[in.pdrf - 6])
        throw InvalidArgumentError(path + ": record length " + std::to_string(in.recordLength) + " is too short for point format " + std::to_string(in.pdrf));
    if (count > std::numeric_limits<uint32_t>::max()) throw InvalidArgumentError(path + ": more than 2^32 points");
    const std::size_t rl = in.recordLength;
    LaszipVlr vlr = laszipVlrForFormat(in.pdrf, in.recordLength, LaszipVlr::kVariableChunkSize);
    auto encoder = makeChunkEncoder(vlr, path);

    auto world = [&](const uint8_t* r, int a) {
        int32_t v;
        std::memcpy(&v, r + 4 * a, 4);
        return v * in.scale[a] + in.offset[a];
    };
    // Bounds, GPS range and return counts.
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    double gpsMin = HUGE_VAL, gpsMax = -HUGE_VAL;
    uint64_t returns[15] = {};
    for (uint64_t i = 0; i < count; ++i) {
        const uint8_t* r = records + i * rl;
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], world(r, a));
            hi[a] = std::max(hi[a], world(r, a));
        }
        double g;
        std::memcpy(&g, r + 22, 8);
        gpsMin = std::min(gpsMin, g);
        gpsMax = std::max(gpsMax, g);
        const int ret = r[14] & 15;
        if (ret >= 1) ++returns[ret - 1];
    }
    if (count == 0) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = gpsMin = gpsMax = 0;
    double half = 0;
    double center[3];
    for (int a = 0; a < 3; ++a) {
        center[a] = 0.5 * (lo[a] + hi[a]);
        half = std::max(half, 0.5 * (hi[a] - lo[a]));
    }
    // A little room so points on the box's faces are inside the cube by more than rounding.
    half = half * (1 + 1e-9) + std::max({in.scale[0], in.scale[1], in.scale[2]});

    // Header (patched at the end) and VLRs.
    std::vector<uint8_t> h(375, 0);
    std::memcpy(h.data(), "LASF", 4);
    put<uint16_t>(h, 6, 0x10);  // WKT bit, as COPC asks
    h[24] = 1;
    h[25] = 4;
    putText(h, 26, "Fenestra", 32);
    putText(h, 58, "Fenestra COPC writer", 32);
    put<uint16_t>(h, 94, 375);
    h[104] = uint8_t(in.pdrf | 0x80);
    put<uint16_t>(h, 105, in.recordLength);
    for (int a = 0; a < 3; ++a) {
        put<double>(h, 131 + 8 * a, in.scale[a]);
        put<double>(h, 155 + 8 * a, in.offset[a]);
        put<double>(h, 179 + 16 * a, hi[a]);
        put<double>(h, 187 + 16 * a, lo[a]);
    }
    put<uint32_t>(h, 243, 1);
    put<uint64_t>(h, 247, count);
    for (int k = 0; k < 15; ++k) put<uint64_t>(h, 255 + 8 * k, returns[k]);
    const std::vector<uint8_t> laszipPayload = serializeLaszipVlr(vlr);
    const std::vector<uint8_t> copcHeader = vlrHeader("copc", 1, 160, "COPC info");
    const std::vector<uint8_t> laszipHeader = vlrHeader("laszip encoded", 22204, uint16_t(laszipPayload.size()), "LASzip compression");
    const uint64_t pointOffset = 375 + 54 + 160 + 54 + laszipPayload.size();
    put<uint32_t>(h, 96, uint32_t(pointOffset));
    put<uint32_t>(h, 100, 2);

    File f(path, path + ".tmp-copc");
    f.write(h);
    f.write(copcHeader);
    const uint64_t infoAt = f.pos();
    std::vector<uint8_t> info(160, 0);
    f.write(info);  // filled in at the end
    f.write(laszipHeader);
    f.write(laszipPayload);
    const uint64_t tableOffsetAt = f.pos();
    f.write(std::vector<uint8_t>(8, 0));

    // The octree, breadth first: coarse nodes first in the file as well.
    struct Pending {
        Node node;
        std::vector<uint32_t> points;
    };
    std::deque<Pending> queue;
    {
        Pending root{{0, 0, 0, 0}, {}};
        root.points.resize(std::size_t(count));
        for (uint32_t i = 0; i < count; ++i) root.points[i] = i;
        if (count) queue.push_back(std::move(root));
    }
    std::vector<Node> nodes;
    std::vector<uint8_t> chunkRecords, chunk;
    CopcWriteResult result;
    while (!queue.empty()) {
        Pending p = std::move(queue.front());
        queue.pop_front();
        std::vector<uint32_t> keep;
        if (p.points.size() <= options.leafCapacity || p.node.d >= options.maxDepth) {
            keep = std::move(p.points);
        } else {
            // Every k-th point stays (spread over the node, as the records come in scan order);
            // the others go to the child octant they lie in.
            const std::size_t k = (p.points.size() + options.samplePerNode - 1) / options.samplePerNode;
            const double side = 2 * half / double(int64_t(1) << p.node.d);
            double mid[3];
            mid[0] = center[0] - half + (p.node.x + 0.5) * side;
            mid[1] = center[1] - half + (p.node.y + 0.5) * side;
            mid[2] = center[2] - half + (p.node.z + 0.5) * side;
            std::vector<uint32_t> child[8];
            for (std::size_t i = 0; i < p.points.size(); ++i) {
                if (i % k == 0) {
                    keep.push_back(p.points[i]);
                    continue;
                }
                const uint8_t* r = records + std::size_t(p.points[i]) * rl;
                const int o = (world(r, 0) >= mid[0] ? 1 : 0) | (world(r, 1) >= mid[1] ? 2 : 0) | (world(r, 2) >= mid[2] ? 4 : 0);
                child[o].push_back(p.points[i]);
            }
            p.points.clear();
            p.points.shrink_to_fit();
            for (int o = 0; o < 8; ++o)
                if (!child[o].empty())
                    queue.push_back({{p.node.d + 1, 2 * p.node.x + (o & 1), 2 * p.node.y + ((o >> 1) & 1), 2 * p.node.z + ((o >> 2) & 1)},
                                     std::move(child[o])});
        }
        chunkRecords.resize(keep.size() * rl);
        for (std::size_t i = 0; i < keep.size(); ++i) std::memcpy(chunkRecords.data() + i * rl, records + std::size_t(keep[i]) * rl, rl);
        chunk.clear();
        encoder->encodeChunk(chunkRecords.data(), keep.size(), chunk);
        Node n = p.node;
        n.offset = f.pos();
        n.bytes = uint32_t(chunk.size());
        n.points = uint32_t(keep.size());
        f.write(chunk);
        nodes.push_back(n);
        result.depth = std::max(result.depth, int(n.d));
    }

    // Chunk table (LASzip's: version, count, then counts and sizes coded against the previous).
    const uint64_t tableAt = f.pos();
    std::vector<uint8_t> table(8, 0);
    put<uint32_t>(table, 4, uint32_t(nodes.size()));
    if (!nodes.empty()) {
        ArithmeticEncoder enc;
        IntegerCompressor ic(32, 2);
        for (std::size_t i = 0; i < nodes.size(); ++i) {
            ic.compress(enc, i ? int32_t(nodes[i - 1].points) : 0, int32_t(nodes[i].points), 0);
            ic.compress(enc, i ? int32_t(nodes[i - 1].bytes) : 0, int32_t(nodes[i].bytes), 1);
        }
        enc.done();
        table.insert(table.end(), enc.bytes().begin(), enc.bytes().end());
    }
    f.write(table);

    // The hierarchy: one page with every node.
    const uint64_t evlrAt = f.pos();
    std::vector<uint8_t> eh(60, 0);
    putText(eh, 2, "copc", 16);
    put<uint16_t>(eh, 18, 1000);
    put<uint64_t>(eh, 20, uint64_t(nodes.size()) * 32);
    putText(eh, 28, "EPT hierarchy", 32);
    f.write(eh);
    const uint64_t pageAt = f.pos();
    std::vector<uint8_t> page(nodes.size() * 32, 0);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const Node& n = nodes[i];
        put<int32_t>(page, 32 * i, n.d);
        put<int32_t>(page, 32 * i + 4, n.x);
        put<int32_t>(page, 32 * i + 8, n.y);
        put<int32_t>(page, 32 * i + 12, n.z);
        put<uint64_t>(page, 32 * i + 16, n.offset);
        put<int32_t>(page, 32 * i + 24, int32_t(n.bytes));
        put<int32_t>(page, 32 * i + 28, int32_t(n.points));
    }
    f.write(page);

    // Patch: chunk table offset, info VLR, EVLR start.
    f.patch(tableOffsetAt, &tableAt, 8);
    for (int a = 0; a < 3; ++a) put<double>(info, 8 * a, center[a]);
    put<double>(info, 24, half);
    put<double>(info, 32, 2 * half / 128);  // spacing of the root: a 128^3 grid
    put<uint64_t>(info, 40, pageAt);
    put<uint64_t>(info, 48, uint64_t(page.size()));
    put<double>(info, 56, gpsMin);
    put<double>(info, 64, gpsMax);
    f.patch(infoAt, info.data(), info.size());
    f.patch(235, &evlrAt, 8);
    result.nodes = nodes.size();
    result.bytes = f.pos();
    f.finish();
    return result;
}

}  // namespace fenestra::laz
