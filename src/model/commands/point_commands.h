#pragma once
// Commands on scan layers: adding and removing a layer, and changing per-point states
// (select, hide, show, delete — see scan_layer.h).
//
// SetPointStates stores only the points whose state actually changes, as (index, old, new):
// 6 bytes per changed point, so hiding a million points of a 5-million-point cloud costs ~6 MB of
// undo data and never copies geometry.

#include "model/command.h"
#include "model/scan_layer.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra {

class AddScanLayer : public Command {
public:
    /// `layer.id` may be kNoScanLayer: execute() then allocates one (kept for redo).
    /// execute() throws what ScanLayers::add throws.
    explicit AddScanLayer(ScanLayer layer);
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Open " + m_layer.name; }
    std::size_t memoryBytes() const override;
    /// The layer's id once executed.
    ScanLayerId id() const { return m_layer.id; }

private:
    ScanLayer m_layer;  // holds the layer while it is not in the document
    bool m_inDocument = false;
};

class RemoveScanLayer : public Command {
public:
    /// execute() throws InvalidArgumentError for an unknown id.
    explicit RemoveScanLayer(ScanLayerId id) : m_id(id) {}
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Close " + m_layer.name; }
    std::size_t memoryBytes() const override;

private:
    ScanLayerId m_id;
    ScanLayer m_layer;
    std::size_t m_position = 0;
};

/// How a state change combines with a point's current state: new = (old & ~clear) | set.
struct PointStateChange {
    std::uint8_t set = 0;
    std::uint8_t clear = 0;
};

class SetPointStates : public Command {
public:
    /// Applies `change` to `indices` of point layer `layer` (duplicates are fine). execute()
    /// throws InvalidArgumentError for an unknown or mesh layer or an index out of range, and
    /// InvalidStateError when no point's state would change (an empty selection, hiding hidden
    /// points), so a gesture that does nothing leaves no undo step.
    SetPointStates(ScanLayerId layer, std::vector<std::uint32_t> indices, PointStateChange change, std::string label);
    /// Applies `change` to every point of the layer whose state has all bits of `where` set
    /// (where = 0: every point). E.g. delete the selection: where = kPointSelected,
    /// change = {kPointDeleted, kPointSelected}.
    static std::unique_ptr<SetPointStates> forAll(ScanLayerId layer, std::uint8_t where, PointStateChange change,
                                                  std::string label);

    void execute(Document& doc) override;
    void undo(Document& doc) override;
    void redo(Document& doc) override;
    std::string label() const override { return m_label; }
    std::size_t memoryBytes() const override;
    /// Points whose state changed (valid after execute).
    std::size_t changedCount() const { return m_changed.size(); }

private:
    SetPointStates(ScanLayerId layer, std::uint8_t where, PointStateChange change, std::string label);

    ScanLayerId m_layer;
    std::vector<std::uint32_t> m_indices;  // requested; cleared after execute
    bool m_all = false;
    std::uint8_t m_where = 0;
    PointStateChange m_change;
    std::string m_label;
    std::vector<std::uint32_t> m_changed;  // indices that changed
    std::vector<std::uint8_t> m_old, m_new;
};

}  // namespace fenestra
