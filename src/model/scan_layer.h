#pragma once
// Scan layers: point clouds and meshes loaded into a document for inspection (issue 4).
//
// A layer's geometry (PointCloud / Mesh) is immutable once loaded and shared by pointer, so undo
// never copies millions of points. What a user edits is the per-point state (selected, hidden,
// deleted): one byte per point, changed only through commands (commands/point_commands.h).
// Deleting marks points Deleted; they are skipped by views, picking results and measurements and
// dropped when the layer is exported. Coordinates: world = cloud->origin + position (metres, z up),
// see point_cloud.h and mesh.h.

#include "model/mesh.h"
#include "model/point_cloud.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fenestra {

using ScanLayerId = std::uint32_t;
inline constexpr ScanLayerId kNoScanLayer = 0;

/// Bit flags of ScanLayer::pointStates.
enum PointStateBits : std::uint8_t {
    kPointSelected = 1u << 0,
    kPointHidden = 1u << 1,
    kPointDeleted = 1u << 2,
};

struct ScanLayer {
    ScanLayerId id = kNoScanLayer;
    std::string name;        // shown in the layer list ("scan.ply")
    std::string sourcePath;  // file it was read from; empty for generated data
    /// Exactly one of cloud / mesh is set.
    std::shared_ptr<const PointCloud> cloud;
    std::shared_ptr<const Mesh> mesh;
    /// Empty (all points in the default state) or cloud->size() bytes of PointStateBits.
    std::vector<std::uint8_t> pointStates;
    bool visible = true;
    /// Incremented whenever pointStates change; the renderer re-uploads the state buffer when it
    /// differs from what it drew last (geometry is uploaded once per layer id).
    std::uint64_t stateVersion = 0;
    /// Rigid registration of the layer onto the model (scan-icp, scan-nudge; issue 5): maps the
    /// file's world coordinates to the document's, world' = transform · (origin + position), metres.
    /// Identity = as read. Changed only through SetScanTransform (commands/scan_transform.h), which
    /// increments transformVersion; the geometry itself never moves, so undo copies 128 bytes.
    glm::dmat4 transform{1.0};
    std::uint64_t transformVersion = 0;

    bool isCloud() const { return cloud != nullptr; }
    bool isMesh() const { return mesh != nullptr; }
    std::size_t pointCount() const { return cloud ? cloud->size() : 0; }
    std::uint8_t state(std::size_t i) const { return pointStates.empty() ? 0 : pointStates[i]; }
    /// True unless the point is hidden or deleted.
    bool pointVisible(std::size_t i) const { return (state(i) & (kPointHidden | kPointDeleted)) == 0; }
    /// Allocates pointStates (all zero) if it is still empty.
    void ensureStates();
    /// The layer's global shift (cloud or mesh origin).
    glm::dvec3 origin() const;
    std::size_t countWith(std::uint8_t bits) const;
    bool hasTransform() const { return transform != glm::dmat4(1.0); }
    /// Point i of the cloud in document world coordinates (transform applied).
    glm::dvec3 transformedWorld(std::size_t i) const;
};

/// `transform` (world → world) expressed for coordinates relative to `origin`:
/// translate(−origin) · transform · translate(origin). What a renderer or a scan-frame algorithm
/// applies to positions stored relative to `origin`.
glm::dmat4 transformAbout(const glm::dmat4& transform, const glm::dvec3& origin);

/// The layer's cloud with the transform applied and hidden/deleted points dropped when
/// `visibleOnly` (positions only, same origin as the layer's cloud). Throws InvalidStateError for
/// a mesh layer.
PointCloud transformedPoints(const ScanLayer& layer, bool visibleOnly);
/// The layer's mesh with the transform applied (same origin). Throws InvalidStateError for a cloud.
Mesh transformedMesh(const ScanLayer& layer);

/// A scan layer named by a project file whose geometry is not loaded: the model cannot read
/// point-cloud files, so loadProject keeps these and io/scan_layer_io.h turns them into layers.
/// While unresolved they are saved back unchanged, so a tool that never loads geometry (the CLI's
/// run and export) loses nothing.
struct ScanLayerRef {
    std::string name;
    std::string sourcePath;  // absolute in memory, relative to the project in the file
    bool mesh = false;
    bool visible = true;
    /// Point index ranges [begin, end) with the state bit set, flattened: b0, e0, b1, e1, …
    std::vector<std::uint32_t> hiddenRanges;
    std::vector<std::uint32_t> deletedRanges;
    glm::dmat4 transform{1.0};  // ScanLayer::transform; identity when the file has none
};

/// The layer's cloud without its deleted points (hidden ones are kept: hiding is a view choice),
/// every attribute carried along. Throws InvalidStateError for a mesh layer.
PointCloud pointsWithoutDeleted(const ScanLayer& layer);

/// The reference a project file keeps for a loaded layer: its file, visibility, its transform and
/// the index ranges of hidden and deleted points (the selection is view state and is not kept).
ScanLayerRef scanLayerRef(const ScanLayer& layer);
/// Sets `layer`'s point states (and visibility and transform) from a reference. Throws InvalidArgumentError if a
/// range reaches beyond the layer's points (the file changed since the project was saved).
void applyScanLayerRef(ScanLayer& layer, const ScanLayerRef& ref);

/// The document's scan layers in display order.
class ScanLayers {
public:
    /// Throws InvalidArgumentError if the id is kNoScanLayer or already used, or if the layer has
    /// neither or both of cloud and mesh, or pointStates has the wrong size.
    void add(ScanLayer layer, std::size_t position);
    void add(ScanLayer layer) { add(std::move(layer), m_layers.size()); }
    /// Removes and returns the layer; `position` receives its index. Throws InvalidArgumentError.
    ScanLayer remove(ScanLayerId id, std::size_t* position = nullptr);

    const ScanLayer* find(ScanLayerId id) const;
    /// Throw InvalidArgumentError ("no scan layer with id N").
    const ScanLayer& get(ScanLayerId id) const;
    ScanLayer& edit(ScanLayerId id);

    const std::vector<ScanLayer>& all() const { return m_layers; }
    std::size_t size() const { return m_layers.size(); }
    bool empty() const { return m_layers.empty(); }

    ScanLayerId allocateId() { return m_nextId++; }
    ScanLayerId nextId() const { return m_nextId; }

    /// Layers of the project file not loaded yet (see ScanLayerRef).
    std::vector<ScanLayerRef>& pending() { return m_pending; }
    const std::vector<ScanLayerRef>& pending() const { return m_pending; }

private:
    std::vector<ScanLayer> m_layers;
    std::vector<ScanLayerRef> m_pending;
    ScanLayerId m_nextId = 1;
};

}  // namespace fenestra
