// COPC 1.0 reader: info VLR, (paged) hierarchy, box queries that read only the nodes they touch.

#include "io/laz/copc.h"

#include "io/formats.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fenestra::laz {
namespace {

template <class T>
T ld(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

constexpr std::size_t kEntrySize = 32;  // VoxelKey (4 x int32), offset u64, byteSize i32, pointCount i32
constexpr uint64_t kMaxPages = 1u << 20;  // a guard against hierarchies that reference themselves

}  // namespace

std::string VoxelKey::text() const {
    return std::to_string(d) + "-" + std::to_string(x) + "-" + std::to_string(y) + "-" + std::to_string(z);
}

CopcReader::CopcReader(const std::string& path) : m_path(path) {
    m_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (m_fd < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
    try {
        struct stat st {};
        if (::fstat(m_fd, &st) != 0) throw IoError(path, std::string("cannot stat: ") + std::strerror(errno));
        m_fileSize = uint64_t(st.st_size);

        const std::vector<uint8_t> head = read(0, std::min<uint64_t>(m_fileSize, 375), m_stats.headerBytes);
        m_header = parseLasHeader(head.data(), head.size(), path);
        if (m_header.versionMajor != 1 || m_header.versionMinor != 4 || m_header.headerSize < 375)
            throw UnsupportedError(path, "not COPC: COPC files are LAS 1.4 (this is LAS " + std::to_string(m_header.versionMajor) + "." +
                                             std::to_string(m_header.versionMinor) + ")");
        if (m_header.pointOffset > m_fileSize || m_header.pointOffset < m_header.headerSize)
            throw ParseError(path, "byte 96", "offset to point data " + std::to_string(m_header.pointOffset) + " lies outside the file");
        // Header and VLRs in one read (they are needed for the record conversion anyway).
        m_prefix = head;
        const std::vector<uint8_t> rest = read(head.size(), m_header.pointOffset - head.size(), m_stats.headerBytes);
        m_prefix.insert(m_prefix.end(), rest.begin(), rest.end());

        bool haveInfo = false, haveLaszip = false;
        uint64_t pos = m_header.headerSize;
        for (uint32_t v = 0; v < m_header.numVlrs; ++v) {
            if (pos + 54 > m_prefix.size())
                throw ParseError(path, "byte " + std::to_string(pos), "VLR " + std::to_string(v) + " runs into the point data");
            const uint8_t* h = m_prefix.data() + pos;
            const std::string user = fixedString(h + 2, 16);
            const uint16_t id = ld<uint16_t>(h + 18);
            const uint64_t len = ld<uint16_t>(h + 20);
            if (pos + 54 + len > m_prefix.size())
                throw ParseError(path, "byte " + std::to_string(pos), "VLR " + std::to_string(v) + " runs into the point data");
            const uint8_t* payload = h + 54;
            if (user == "copc" && id == 1) {
                if (len < 160) throw ParseError(path, "byte " + std::to_string(pos + 54), "copc info VLR has " + std::to_string(len) + " of 160 bytes");
                m_info.center = {ld<double>(payload), ld<double>(payload + 8), ld<double>(payload + 16)};
                m_info.halfSize = ld<double>(payload + 24);
                m_info.spacing = ld<double>(payload + 32);
                m_info.rootHierOffset = ld<uint64_t>(payload + 40);
                m_info.rootHierSize = ld<uint64_t>(payload + 48);
                m_info.gpsMin = ld<double>(payload + 56);
                m_info.gpsMax = ld<double>(payload + 64);
                haveInfo = true;
            } else if (user == "laszip encoded" && id == 22204) {
                m_laszip = parseLaszipVlr(payload, std::size_t(len), path, pos + 54);
                haveLaszip = true;
            }
            pos += 54 + len;
        }
        if (!haveInfo) throw UnsupportedError(path, "not COPC: no 'copc' info VLR");
        if (!haveLaszip) throw UnsupportedError(path, "not COPC: no LASzip VLR (the points are not compressed)");
        if (m_laszip.compressor != uint16_t(Compressor::LayeredChunked) || m_header.pdrf < 6 || m_header.pdrf > 8)
            throw UnsupportedError(path, "not COPC: point format " + std::to_string(m_header.pdrf) + " with compressor " +
                                             std::to_string(m_laszip.compressor) + " (COPC is format 6, 7 or 8, compressor 3)");
        if (m_laszip.recordLength() != m_header.recordLength)
            throw ParseError(path, "byte 105", "LASzip items make " + std::to_string(m_laszip.recordLength()) + "-byte records, the header says " +
                                                   std::to_string(m_header.recordLength));
        if (!std::isfinite(m_info.halfSize) || !(m_info.halfSize > 0) || !std::isfinite(m_info.center.x) || !std::isfinite(m_info.center.y) ||
            !std::isfinite(m_info.center.z))
            throw ParseError(path, "copc info VLR", "root cube has no finite positive size");
        m_decoder = makeSelectiveLayeredDecoder(m_laszip, path);
        m_pending.push_back({VoxelKey{}, m_info.rootHierOffset, m_info.rootHierSize});
        // The root page: what every query needs first.
        const PendingPage root = m_pending.back();
        m_pending.pop_back();
        loadPage(root);
    } catch (...) {
        ::close(m_fd);
        throw;
    }
}

CopcReader::~CopcReader() {
    if (m_fd >= 0) ::close(m_fd);
}

bool CopcReader::isCopc(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    // The spec puts the info VLR first, right after the 375-byte LAS 1.4 header.
    uint8_t b[375 + 54];
    const bool ok = ::pread(fd, b, sizeof b, 0) == ssize_t(sizeof b) && std::memcmp(b, "LASF", 4) == 0 && b[24] == 1 && b[25] == 4;
    ::close(fd);
    if (!ok) return false;
    const uint16_t headerSize = ld<uint16_t>(b + 94);
    if (headerSize != 375) return false;
    return fixedString(b + 375 + 2, 16) == "copc" && ld<uint16_t>(b + 375 + 18) == 1;
}

std::vector<uint8_t> CopcReader::read(uint64_t offset, uint64_t size, uint64_t& counter) const {
    if (offset > m_fileSize || size > m_fileSize - offset)
        throw ParseError(m_path, "byte " + std::to_string(offset),
                         std::to_string(size) + " bytes at this offset run past the end of the file (" + std::to_string(m_fileSize) + " bytes)");
    std::vector<uint8_t> out(size);
    uint64_t done = 0;
    while (done < size) {
        const ssize_t r = ::pread(m_fd, out.data() + done, size - done, off_t(offset + done));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) throw IoError(m_path, "cannot read " + std::to_string(size) + " bytes at byte " + std::to_string(offset));
        done += uint64_t(r);
    }
    counter += size;
    return out;
}

bool CopcReader::onTree(const VoxelKey& k) const {
    if (k.d < 0 || k.d > 30) return false;
    const int64_t n = int64_t(1) << k.d;
    return k.x >= 0 && k.y >= 0 && k.z >= 0 && k.x < n && k.y < n && k.z < n;
}

void CopcReader::loadPage(const PendingPage& page) {
    const std::string where = "hierarchy page at byte " + std::to_string(page.offset);
    if (page.size % kEntrySize != 0)
        throw ParseError(m_path, where, "page of " + std::to_string(page.size) + " bytes is not a whole number of 32-byte entries");
    if (std::find(m_loadedPageOffsets.begin(), m_loadedPageOffsets.end(), page.offset) != m_loadedPageOffsets.end())
        throw ParseError(m_path, where, "the hierarchy references this page twice");
    if (m_loadedPageOffsets.size() >= kMaxPages) throw ParseError(m_path, where, "more than 2^20 hierarchy pages");
    const std::vector<uint8_t> bytes = read(page.offset, page.size, m_stats.hierarchyBytes);
    m_loadedPageOffsets.push_back(page.offset);
    ++m_pagesLoaded;
    ++m_stats.pagesRead;
    for (std::size_t at = 0; at < bytes.size(); at += kEntrySize) {
        const uint8_t* e = bytes.data() + at;
        const VoxelKey key{ld<int32_t>(e), ld<int32_t>(e + 4), ld<int32_t>(e + 8), ld<int32_t>(e + 12)};
        const uint64_t offset = ld<uint64_t>(e + 16);
        const int32_t byteSize = ld<int32_t>(e + 24);
        const int32_t pointCount = ld<int32_t>(e + 28);
        const std::string entryWhere = "hierarchy entry at byte " + std::to_string(page.offset + at);
        if (!onTree(key)) throw ParseError(m_path, entryWhere, "key " + key.text() + " is not a node of the octree");
        if (pointCount == 0) continue;  // a node without points (kept by writers so children can be found)
        if (pointCount < -1 || byteSize < 0) throw ParseError(m_path, entryWhere, "negative size or point count for node " + key.text());
        if (offset > m_fileSize || uint64_t(byteSize) > m_fileSize - offset)
            throw ParseError(m_path, entryWhere, "node " + key.text() + " points outside the file");
        if (pointCount == -1)
            m_pending.push_back({key, offset, uint64_t(byteSize)});
        else
            m_nodes.push_back({key, offset, uint32_t(byteSize), uint32_t(pointCount)});
    }
}

CopcBox CopcReader::rootCube() const {
    return {m_info.center - glm::dvec3(m_info.halfSize), m_info.center + glm::dvec3(m_info.halfSize)};
}

CopcBox CopcReader::nodeCube(const VoxelKey& key) const {
    const double side = 2.0 * m_info.halfSize / double(int64_t(1) << key.d);
    const glm::dvec3 lo = rootCube().lo + glm::dvec3(key.x, key.y, key.z) * side;
    return {lo, lo + glm::dvec3(side)};
}

const std::vector<CopcNode>& CopcReader::allNodes() {
    while (!m_pending.empty()) {
        const PendingPage p = m_pending.back();
        m_pending.pop_back();
        loadPage(p);
    }
    return m_nodes;
}

int CopcReader::maxDepth() {
    int d = -1;
    for (const CopcNode& n : allNodes()) d = std::max(d, int(n.key.d));
    return d;
}

CopcBox CopcReader::looseCube(const VoxelKey& key) const {
    // Writers assign a point to a node with their own floating-point arithmetic, so a point on a
    // cube face can land a rounding error outside it: the cube is widened by one coordinate step.
    const double eps = std::max({m_header.scale[0], m_header.scale[1], m_header.scale[2]});
    CopcBox c = nodeCube(key);
    c.lo -= glm::dvec3(eps);
    c.hi += glm::dvec3(eps);
    return c;
}

std::vector<CopcNode> CopcReader::nodesIn(const CopcBox& box, int maxDepth) {
    const int limit = maxDepth < 0 ? 1 << 30 : maxDepth;
    // Load the pages this query can reach: a page's subtree lies inside its key's cube, so pages
    // whose cube misses the box (or that start below the depth limit) stay unread.
    for (bool loaded = true; loaded;) {
        loaded = false;
        for (std::size_t i = 0; i < m_pending.size(); ++i) {
            const PendingPage p = m_pending[i];
            if (p.key.d <= limit && looseCube(p.key).intersects(box)) {
                m_pending.erase(m_pending.begin() + std::ptrdiff_t(i));
                loadPage(p);
                loaded = true;
                break;
            }
        }
    }
    std::vector<CopcNode> out;
    for (const CopcNode& n : m_nodes)
        if (n.key.d <= limit && looseCube(n.key).intersects(box)) out.push_back(n);
    std::stable_sort(out.begin(), out.end(), [](const CopcNode& a, const CopcNode& b) { return a.key.d < b.key.d; });
    return out;
}

int CopcReader::depthWithinBudget(const CopcBox& box, uint64_t budget) {
    std::vector<uint64_t> perLevel;
    for (const CopcNode& n : nodesIn(box, -1)) {
        if (perLevel.size() <= std::size_t(n.key.d)) perLevel.resize(std::size_t(n.key.d) + 1, 0);
        perLevel[std::size_t(n.key.d)] += n.pointCount;
    }
    int depth = -1;
    uint64_t total = 0;
    for (std::size_t d = 0; d < perLevel.size(); ++d) {
        total += perLevel[d];
        if (total > budget) break;
        depth = int(d);
    }
    return depth;
}

std::vector<uint8_t> CopcReader::decodeNode(const CopcNode& node, uint32_t layers) {
    const std::vector<uint8_t> bytes = read(node.offset, node.byteSize, m_stats.chunkBytes);
    std::vector<uint8_t> records(std::size_t(node.pointCount) * m_header.recordLength);
    m_decoder->setLayers(layers);
    try {
        m_decoder->decodeChunk(bytes.data(), bytes.size(), node.pointCount, records.data());
    } catch (const ChunkDataError& e) {
        throw ParseError(m_path, "node " + node.key.text() + " at byte " + std::to_string(node.offset),
                         std::string(e.what()) + " (noticed at byte " + std::to_string(node.offset + e.offsetInChunk()) + ")");
    }
    ++m_stats.nodesDecoded;
    m_stats.pointsDecoded += node.pointCount;
    return records;
}

glm::dvec3 CopcReader::position(const uint8_t* r) const {
    return {ld<int32_t>(r) * m_header.scale[0] + m_header.offset[0], ld<int32_t>(r + 4) * m_header.scale[1] + m_header.offset[1],
            ld<int32_t>(r + 8) * m_header.scale[2] + m_header.offset[2]};
}

void CopcReader::forEachNode(const CopcBox& box, int maxDepth, const NodeVisitor& visit, uint32_t layers) {
    const std::size_t rl = m_header.recordLength;
    // The box test needs X, Y (always decoded) and Z.
    layers |= kLayerZ;
    std::vector<uint8_t> selected;
    for (const CopcNode& n : nodesIn(box, maxDepth)) {
        // Every point is tested, also in nodes whose cube lies inside the box: a writer's points
        // may stray from their cube, and the box, not the octree, defines the answer.
        const std::vector<uint8_t> records = decodeNode(n, layers);
        selected.clear();
        for (std::size_t i = 0; i < n.pointCount; ++i) {
            const uint8_t* r = records.data() + i * rl;
            if (box.contains(position(r))) selected.insert(selected.end(), r, r + rl);
        }
        m_stats.pointsSelected += selected.size() / rl;
        if (!visit(n, selected)) return;
    }
}

std::vector<uint8_t> CopcReader::query(const CopcBox& box, int maxDepth, uint32_t layers) {
    std::vector<uint8_t> out;
    forEachNode(
        box, maxDepth,
        [&](const CopcNode&, const std::vector<uint8_t>& records) {
            out.insert(out.end(), records.begin(), records.end());
            return true;
        },
        layers);
    return out;
}

PointCloud CopcReader::toCloud(const std::vector<uint8_t>& records, PointCloudFileInfo* info) const {
    PointCloudFileInfo local;
    static const uint8_t kNone = 0;  // a non-null pointer for zero records (null means "from the file")
    const uint8_t* data = records.empty() ? &kNone : records.data();
    PointCloud c = io_detail::lasRecordsToCloud(m_path, reinterpret_cast<const char*>(m_prefix.data()), m_prefix.size(), data,
                                                records.size() / m_header.recordLength, info ? *info : local);
    if (info) info->format = "COPC 1.0 (LAZ 1.4 format " + std::to_string(m_header.pdrf) + ")";
    return c;
}

void CopcReader::resetStats() {
    const uint64_t header = m_stats.headerBytes;
    m_stats = {};
    m_stats.headerBytes = header;
}

}  // namespace fenestra::laz
