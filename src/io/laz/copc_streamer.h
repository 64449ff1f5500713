#pragma once
// Level-of-detail streaming of a COPC file (issue 12): which octree nodes a viewer with a point
// budget should hold for a view, and a worker thread that decodes them coarse level first while
// the caller (the studio's main loop) polls for what is ready. No GL: the selection is a pure
// function of the hierarchy, the view and the budget, so it is tested without a display.
//
// Selection (selectStreamNodes): a node is only chosen together with its parent, so the chosen
// set is a tree from the root. First the *overview*: every level 0..overviewDepth in full, level by
// level (the deepest levels whose points together stay within a quarter of the budget), so the whole
// file stays visible coarsely. Then, with a view, nodes whose cube meets the view frustum by
// decreasing projected size (cube radius / distance from the eye), until the next one would pass the
// budget (that node's subtree is skipped, smaller ones further down the queue may still fit). Nodes
// outside the frustum are never refined beyond the overview. Without a view every node is "in view"
// and the order is level by level over the whole file. The root is always chosen, even when it
// alone passes the budget; otherwise the chosen points never exceed the budget.
//
// Streaming (CopcStreamer): setView() makes the selection the target: resident nodes outside it are
// evicted at once (so resident points ≤ budget at every moment), the rest are queued coarse level
// first and decoded by one worker thread (the reader is used by that thread only). poll() moves
// decoded nodes into the resident set one level per call — the shallowest level still missing —
// so a viewer calling it once per frame shows the root first, then depth 1, and so on.
//
// Coordinates: world coordinates of the file (X * scale + offset); node clouds come from
// CopcReader::toCloud, so they share one global shift (PointCloud::origin) and concatenate.
//
// Errors: the constructor throws what CopcReader throws (IoError, ParseError, UnsupportedError). A
// node that fails to decode on the worker stops the stream; error() then holds the message (naming
// the file and node) and the nodes resident so far stay.

#include "io/laz/copc.h"
#include "model/point_cloud.h"

#include <glm/glm.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace fenestra::laz {

/// A node of the streamed octree: its key, cube (world coordinates), points and parent (index into
/// the same list; -1 for the root).
struct StreamNode {
    CopcNode node;
    CopcBox cube;
    int parent = -1;
};

/// The view a selection is made for. viewProjection maps world coordinates (the file's) to clip
/// space (OpenGL convention, -w ≤ x, y, z ≤ w inside).
struct StreamView {
    bool hasView = false;
    glm::dmat4 viewProjection{1.0};
    glm::dvec3 eye{0.0};
};

/// True when the box may be inside the frustum (no clip plane has all 8 corners outside).
bool boxMeetsFrustum(const CopcBox& box, const glm::dmat4& viewProjection);

/// The overview depth for a budget: the deepest D with the points of levels 0..D ≤ budget / 4 (0 at least).
int overviewDepthFor(const std::vector<StreamNode>& nodes, uint64_t budget);

/// Indices of the chosen nodes in the order they were chosen (parents before children), as the
/// header describes. overviewDepth < 0: overviewDepthFor(nodes, budget).
std::vector<std::size_t> selectStreamNodes(const std::vector<StreamNode>& nodes, const StreamView& view, uint64_t budget,
                                           int overviewDepth = -1);

/// The nodes of a COPC file with their cubes and parents (loads every hierarchy page).
std::vector<StreamNode> streamNodes(CopcReader& reader);

struct StreamProgress {
    uint64_t residentPoints = 0, targetPoints = 0;
    std::size_t residentNodes = 0, targetNodes = 0;
    int residentDepth = -1;  // deepest level with a resident node
};

class CopcStreamer {
public:
    /// Opens `path`, reads the hierarchy and decodes the root synchronously (resident at once); then
    /// starts the worker with no target beyond the root (call setView or loadAll).
    CopcStreamer(const std::string& path, uint64_t budget);
    ~CopcStreamer();
    CopcStreamer(const CopcStreamer&) = delete;
    CopcStreamer& operator=(const CopcStreamer&) = delete;

    const std::string& path() const { return m_path; }
    const std::vector<StreamNode>& nodes() const { return m_nodes; }
    uint64_t budget() const { return m_budget; }
    uint64_t filePoints() const { return m_filePoints; }
    int overviewDepth() const { return m_overviewDepth; }

    /// Makes selectStreamNodes(nodes, view, budget) the target (see the header).
    void setView(const StreamView& view);
    /// Every node is the target, regardless of the budget (the full cloud, e.g. for the LiDAR pipeline).
    void loadAll();

    /// Releases the ready nodes of the shallowest level not yet resident; true when the resident
    /// set changed since the previous call (releases or evictions).
    bool poll();
    /// Indices (into nodes()) of the resident nodes, coarse level first, then in target order.
    std::vector<std::size_t> resident() const;
    /// The resident nodes' points in resident() order, one cloud (coarse points first, so any
    /// prefix is a coarser view). Built anew on each call.
    std::shared_ptr<const PointCloud> residentCloud() const;
    StreamProgress progress() const;
    /// True when every target node is resident (nothing queued, decoding or waiting for poll), or
    /// the stream stopped on an error.
    bool complete() const;
    /// Blocks until some node is ready for poll() or nothing is left to decode, at most `seconds`.
    void waitForReady(double seconds) const;
    /// Empty, or the decoding error that stopped the stream.
    std::string error() const;

private:
    void worker();
    void retarget(const std::vector<std::size_t>& order);

    std::string m_path;
    uint64_t m_budget = 0;
    uint64_t m_filePoints = 0;
    int m_overviewDepth = 0;
    std::unique_ptr<CopcReader> m_reader;  // used by the worker only after construction
    std::vector<StreamNode> m_nodes;

    mutable std::mutex m_mutex;
    mutable std::condition_variable m_workCv, m_readyCv;
    std::vector<char> m_target;                  // per node
    std::vector<std::size_t> m_targetOrder;      // selection order
    std::deque<std::size_t> m_queue;             // to decode, coarse first
    long m_decoding = -1;                        // node the worker is decoding
    std::map<std::size_t, std::shared_ptr<const PointCloud>> m_ready;     // decoded, not released
    std::map<std::size_t, std::shared_ptr<const PointCloud>> m_resident;  // released
    bool m_changed = false;
    bool m_stop = false;
    std::string m_error;
    std::thread m_thread;
};

}  // namespace fenestra::laz
