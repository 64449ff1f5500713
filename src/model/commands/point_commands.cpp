#include "model/commands/point_commands.h"

#include "model/error.h"

#include <algorithm>
#include <string>

namespace fenestra {

namespace {

std::size_t layerBytes(const ScanLayer& l) {
    // The geometry is shared with the file cache and views; only the states are owned here.
    return sizeof(ScanLayer) + l.pointStates.capacity() + l.name.size() + l.sourcePath.size();
}

ScanLayer& pointLayer(Document& doc, ScanLayerId id) {
    ScanLayer& l = doc.scans().edit(id);
    if (!l.isCloud()) throw InvalidArgumentError("scan layer '" + l.name + "' is a mesh, not a point cloud");
    return l;
}

}  // namespace

AddScanLayer::AddScanLayer(ScanLayer layer) : m_layer(std::move(layer)) {}

void AddScanLayer::execute(Document& doc) {
    if (m_layer.id == kNoScanLayer) m_layer.id = doc.scans().allocateId();
    doc.scans().add(m_layer);
    m_inDocument = true;
}

void AddScanLayer::undo(Document& doc) {
    m_layer = doc.scans().remove(m_layer.id);
    m_inDocument = false;
}

std::size_t AddScanLayer::memoryBytes() const { return sizeof(*this) + (m_inDocument ? 0 : layerBytes(m_layer)); }

void RemoveScanLayer::execute(Document& doc) { m_layer = doc.scans().remove(m_id, &m_position); }

void RemoveScanLayer::undo(Document& doc) {
    doc.scans().add(std::move(m_layer), m_position);
    m_layer = ScanLayer{};
    m_layer.name = doc.scans().get(m_id).name;
}

std::size_t RemoveScanLayer::memoryBytes() const { return sizeof(*this) + layerBytes(m_layer); }

SetPointStates::SetPointStates(ScanLayerId layer, std::vector<std::uint32_t> indices, PointStateChange change,
                               std::string label)
    : m_layer(layer), m_indices(std::move(indices)), m_change(change), m_label(std::move(label)) {}

SetPointStates::SetPointStates(ScanLayerId layer, std::uint8_t where, PointStateChange change, std::string label)
    : m_layer(layer), m_all(true), m_where(where), m_change(change), m_label(std::move(label)) {}

std::unique_ptr<SetPointStates> SetPointStates::forAll(ScanLayerId layer, std::uint8_t where, PointStateChange change,
                                                       std::string label) {
    return std::unique_ptr<SetPointStates>(new SetPointStates(layer, where, change, std::move(label)));
}

void SetPointStates::execute(Document& doc) {
    ScanLayer& l = pointLayer(doc, m_layer);
    const std::size_t n = l.pointCount();
    const auto apply = [this](std::uint8_t s) { return static_cast<std::uint8_t>((s & ~m_change.clear) | m_change.set); };
    std::vector<std::uint32_t> changed;
    std::vector<std::uint8_t> oldStates, newStates;
    if (m_all) {
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint8_t s = l.state(i);
            if ((s & m_where) != m_where) continue;
            const std::uint8_t t = apply(s);
            if (t == s) continue;
            changed.push_back(static_cast<std::uint32_t>(i));
            oldStates.push_back(s);
            newStates.push_back(t);
        }
    } else {
        for (std::uint32_t i : m_indices)
            if (i >= n)
                throw InvalidArgumentError("point index " + std::to_string(i) + " out of range for scan layer '" +
                                           l.name + "' (" + std::to_string(n) + " points)");
        // Duplicates (a lasso drawn twice over) must be recorded once; sorting also makes undo
        // write memory in order.
        std::sort(m_indices.begin(), m_indices.end());
        m_indices.erase(std::unique(m_indices.begin(), m_indices.end()), m_indices.end());
        for (std::uint32_t i : m_indices) {
            const std::uint8_t s = l.state(i);
            const std::uint8_t t = apply(s);
            if (t == s) continue;
            changed.push_back(i);
            oldStates.push_back(s);
            newStates.push_back(t);
        }
    }
    if (changed.empty()) throw InvalidStateError(m_label + ": no point of '" + l.name + "' changes");
    l.ensureStates();
    for (std::size_t k = 0; k < changed.size(); ++k) l.pointStates[changed[k]] = newStates[k];
    ++l.stateVersion;
    m_changed = std::move(changed);
    m_old = std::move(oldStates);
    m_new = std::move(newStates);
    m_indices.clear();
    m_indices.shrink_to_fit();
}

void SetPointStates::undo(Document& doc) {
    ScanLayer& l = pointLayer(doc, m_layer);
    for (std::size_t k = 0; k < m_changed.size(); ++k) l.pointStates[m_changed[k]] = m_old[k];
    ++l.stateVersion;
}

void SetPointStates::redo(Document& doc) {
    ScanLayer& l = pointLayer(doc, m_layer);
    for (std::size_t k = 0; k < m_changed.size(); ++k) l.pointStates[m_changed[k]] = m_new[k];
    ++l.stateVersion;
}

std::size_t SetPointStates::memoryBytes() const {
    return sizeof(*this) + m_changed.capacity() * sizeof(std::uint32_t) + m_old.capacity() + m_new.capacity() +
           m_indices.capacity() * sizeof(std::uint32_t);
}

}  // namespace fenestra
