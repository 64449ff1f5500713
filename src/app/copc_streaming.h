#pragma once
// The scan view's COPC streaming (issue 12): a scan layer read from a COPC file starts with the
// octree's root node only (openScanFile reads just that) and is then filled in coarse level first,
// within the view's point budget, by an io/laz/copc_streamer.h worker. Each frame the view calls
// update(): it attaches a streamer to every new COPC cloud layer, moves what the worker decoded
// into the layer (one level per frame: the layer's cloud is replaced by the resident nodes' points,
// coarse first, so the renderer's budget prefix and picking see a normal cloud) and, when the
// camera has come to rest somewhere new, re-selects the nodes for the view frustum (finer near and
// inside the view, the overview elsewhere; nodes no longer wanted are evicted first, so the layer
// never holds more than the budget).
//
// Replacing a layer's geometry is not an edit (nothing goes on the undo stack): it is the file
// arriving. Point states index the geometry, so a layer stops streaming for good as soon as its
// points have states (the first selection, hide or delete) or when loadAll() has brought in every
// point; from then on it is an ordinary scan layer. A layer removed from the document (undo of
// its opening, scan-close) drops its stream.

#include "model/document.h"
#include "render/scan_camera.h"

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

namespace fenestra {

namespace laz {
class CopcStreamer;
}

/// The points a new COPC layer starts with: the root node (or an empty cloud when the file has no
/// points). Throws what laz::CopcReader throws.
PointCloud copcRootCloud(const std::string& path);
/// True when `path` is a COPC file (laz::CopcReader::isCopc). Throws nothing.
bool isCopcFile(const std::string& path);

/// scan-load-full: replaces the points of a cloud layer read from a COPC file by every point of the
/// file (read whole, blocking), so the LiDAR pipeline (facade-split, scan-icp, export) sees the full
/// scan; the scan view then stops streaming the layer. Not an undo step (the file arriving, like the
/// streaming itself); returns the number of points. Throws InvalidStateError when the layer is not
/// from a COPC file, already has every point, or has point states (selection, hidden, deleted:
/// their indices refer to the streamed points); what the file readers throw.
std::size_t loadFullCopc(Document& doc, ScanLayerId layer);

class CopcStreaming {
public:
    /// `log` receives one line per stream event worth telling the user (an error, a layer complete).
    explicit CopcStreaming(std::function<void(const std::string&)> log = {});
    ~CopcStreaming();

    /// Once per frame before drawing; `budget` = points a streamed layer may hold. Returns true when
    /// a layer's cloud was replaced (the document's revision is then bumped).
    bool update(Document& doc, const render::ScanCamera& camera, double aspect, bool moving, std::size_t budget);
    /// True while a stream is still loading (the view keeps animating to show progress).
    bool busy() const;
    /// Makes every point of the layer's file the target (regardless of the budget); the layer stops
    /// streaming once all have arrived. False when the layer is not streaming.
    bool loadAll(ScanLayerId layer);
    /// The stream of a layer, or null.
    const laz::CopcStreamer* stream(ScanLayerId layer) const;
    /// One line per streaming layer: depth reached, points resident / wanted, plus a "Load all" button.
    void panel();
    /// A toolbar progress bar while loading.
    void toolbar();

private:
    struct Stream;
    std::map<ScanLayerId, std::unique_ptr<Stream>> m_streams;
    std::set<ScanLayerId> m_seen;  // layers already checked (streamed, frozen or not COPC)
    std::function<void(const std::string&)> m_log;
};

}  // namespace fenestra
