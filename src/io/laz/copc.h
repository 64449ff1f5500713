#pragma once
// COPC 1.0 (cloud-optimized point cloud, https://copc.io): a LAZ 1.4 file (point format 6, 7 or 8,
// compressor 3, one chunk per node) whose chunks are the nodes of an octree. The `copc` info VLR
// (record 1, the first VLR) gives the root cube (centre ± half size) and where the hierarchy's root
// page lies; the hierarchy (EVLR `copc` / 1000) lists per node its key (depth d, x, y, z), the
// offset and size of its chunk and its point count — or, with point count -1, the offset and size
// of a child page that holds the entries of that subtree ("paged" hierarchies).
//
// A query reads only what it needs: the header and VLRs once, the hierarchy pages whose subtree
// cube meets the query box, and the chunks of the nodes whose cube meets it (stats() counts those
// bytes). Points are decoded with the layer-selective compressor-3 decoder, so a query that needs
// only some fields leaves the other layers undecoded.
//
// Coordinates are the file's world coordinates (X * scale + offset), in the file's units. Boxes are
// closed: a point on a face is inside. Node cubes: the root is [centre - half, centre + half]^3 and
// a node at depth d with key (x, y, z) spans [min + key * side, min + (key + 1) * side] with
// side = 2 * half / 2^d. Node selection widens cubes by one coordinate step (the largest scale
// factor), since writers may place a point on a face a rounding error outside its node.
//
// Errors: IoError (cannot open/read), ParseError naming the file and byte (truncated header, bad
// info VLR, hierarchy entries outside the file or not on the tree, a node chunk that does not
// decode: "node 2-1-0-3 at byte 1234: ..."), UnsupportedError (not COPC: no `copc` info VLR, wrong
// point format / compressor).

#include "io/laz/laz_format.h"
#include "io/laz/laz_items_v3.h"
#include "io/point_cloud_io.h"
#include "model/point_cloud.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fenestra::laz {

/// The `copc` info VLR.
struct CopcInfo {
    glm::dvec3 center{0.0};
    double halfSize = 0.0;  // half the root cube's edge
    double spacing = 0.0;   // the root's point spacing (halves at every level)
    uint64_t rootHierOffset = 0, rootHierSize = 0;
    double gpsMin = 0.0, gpsMax = 0.0;
};

struct VoxelKey {
    int32_t d = 0, x = 0, y = 0, z = 0;
    bool operator==(const VoxelKey& o) const { return d == o.d && x == o.x && y == o.y && z == o.z; }
    std::string text() const;  // "d-x-y-z", as COPC tools print keys
};

/// A node with points (hierarchy entries with point count 0 or -1 are not nodes of this list).
struct CopcNode {
    VoxelKey key;
    uint64_t offset = 0;      // its chunk in the file
    uint32_t byteSize = 0;
    uint32_t pointCount = 0;
};

/// A closed axis-aligned box in world coordinates.
struct CopcBox {
    glm::dvec3 lo{0.0}, hi{0.0};
    bool intersects(const CopcBox& o) const {
        return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y && lo.z <= o.hi.z && o.lo.z <= hi.z;
    }
    bool contains(const glm::dvec3& p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
    }
    bool contains(const CopcBox& o) const { return contains(o.lo) && contains(o.hi); }
};

/// Bytes read from the file and work done, since the reader opened (header) or resetStats().
struct CopcReadStats {
    uint64_t headerBytes = 0;     // header and VLRs (read once, at opening)
    uint64_t hierarchyBytes = 0;  // hierarchy pages
    uint64_t chunkBytes = 0;      // node chunks
    uint64_t pagesRead = 0, nodesDecoded = 0, pointsDecoded = 0, pointsSelected = 0;
    uint64_t totalBytes() const { return headerBytes + hierarchyBytes + chunkBytes; }
};

class CopcReader {
public:
    /// Opens `path` and reads header, VLRs and the root hierarchy page. Throws as described above.
    explicit CopcReader(const std::string& path);
    ~CopcReader();
    CopcReader(const CopcReader&) = delete;
    CopcReader& operator=(const CopcReader&) = delete;

    /// True when `path` is a LAS 1.4 file with a `copc` info VLR. Throws nothing.
    static bool isCopc(const std::string& path);

    const std::string& path() const { return m_path; }
    const LasHeader& header() const { return m_header; }
    const LaszipVlr& laszip() const { return m_laszip; }
    const CopcInfo& info() const { return m_info; }
    uint64_t fileSize() const { return m_fileSize; }
    CopcBox rootCube() const;
    CopcBox nodeCube(const VoxelKey& key) const;

    /// Every node with points; loads all hierarchy pages. File (page) order.
    const std::vector<CopcNode>& allNodes();
    /// Deepest level with a node (loads all pages). -1 for a file without points.
    int maxDepth();
    /// The deepest level D such that levels 0..D of the nodes meeting `box` hold at most `budget`
    /// points in total (-1 when even the root exceeds it): what a viewer loads first, coarse to
    /// fine, within its point budget. Loads the hierarchy pages the box reaches; decodes nothing.
    int depthWithinBudget(const CopcBox& box, uint64_t budget);
    /// Hierarchy pages loaded so far.
    std::size_t pagesLoaded() const { return m_pagesLoaded; }

    /// Nodes with points of depth <= maxDepth (negative: any) whose cube meets `box`, ordered by
    /// depth (coarse first). Loads only the hierarchy pages whose subtree cube meets `box`.
    std::vector<CopcNode> nodesIn(const CopcBox& box, int maxDepth);

    /// The node's point records (pointCount * recordLength bytes), decoding only `layers`
    /// (LayerBits; fields of skipped layers repeat the node's first point).
    std::vector<uint8_t> decodeNode(const CopcNode& node, uint32_t layers = kAllLayers);

    /// Records of the points inside `box` from the nodes to `maxDepth` (negative: all), coarse
    /// levels first. Only nodes whose cube meets the box are read.
    std::vector<uint8_t> query(const CopcBox& box, int maxDepth, uint32_t layers = kAllLayers);

    /// Calls `visit(node, records)` for each node of `nodesIn(box, maxDepth)` in that order, with
    /// the records of its points inside `box` (possibly none). Stops when visit returns false.
    using NodeVisitor = std::function<bool(const CopcNode& node, const std::vector<uint8_t>& records)>;
    void forEachNode(const CopcBox& box, int maxDepth, const NodeVisitor& visit, uint32_t layers = kAllLayers);

    /// Converts records of this file into a PointCloud the way readPointCloud converts a LAS/LAZ
    /// file (global shift, colours, intensity, scalars).
    PointCloud toCloud(const std::vector<uint8_t>& records, PointCloudFileInfo* info = nullptr) const;

    /// World position of record `i` of `records`.
    glm::dvec3 position(const uint8_t* record) const;

    const CopcReadStats& stats() const { return m_stats; }
    /// Zeroes the counters except headerBytes.
    void resetStats();

private:
    struct PendingPage {
        VoxelKey key;  // the subtree the page describes
        uint64_t offset = 0, size = 0;
    };
    std::vector<uint8_t> read(uint64_t offset, uint64_t size, uint64_t& counter) const;
    void loadPage(const PendingPage& page);
    bool onTree(const VoxelKey& k) const;
    CopcBox looseCube(const VoxelKey& key) const;

    std::string m_path;
    int m_fd = -1;
    uint64_t m_fileSize = 0;
    LasHeader m_header;
    LaszipVlr m_laszip;
    CopcInfo m_info;
    std::vector<uint8_t> m_prefix;  // header + VLRs, for the record conversion
    std::vector<CopcNode> m_nodes;
    std::vector<PendingPage> m_pending;
    std::vector<uint64_t> m_loadedPageOffsets;
    std::size_t m_pagesLoaded = 0;
    std::unique_ptr<LayeredChunkDecoder> m_decoder;
    mutable CopcReadStats m_stats;
};

}  // namespace fenestra::laz
