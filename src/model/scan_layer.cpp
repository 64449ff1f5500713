#include "model/scan_layer.h"

#include "model/error.h"

#include <algorithm>
#include <string>

namespace fenestra {

void ScanLayer::ensureStates() {
    if (pointStates.empty() && cloud) pointStates.assign(cloud->size(), 0);
}

glm::dvec3 ScanLayer::origin() const {
    if (cloud) return cloud->origin;
    if (mesh) return mesh->origin;
    return glm::dvec3(0.0);
}

std::size_t ScanLayer::countWith(std::uint8_t bits) const {
    return static_cast<std::size_t>(
        std::count_if(pointStates.begin(), pointStates.end(), [bits](std::uint8_t s) { return (s & bits) != 0; }));
}

void ScanLayers::add(ScanLayer layer, std::size_t position) {
    if (layer.id == kNoScanLayer) throw InvalidArgumentError("scan layer without an id");
    if (find(layer.id)) throw InvalidArgumentError("scan layer id " + std::to_string(layer.id) + " is already used");
    if ((layer.cloud != nullptr) == (layer.mesh != nullptr))
        throw InvalidArgumentError("scan layer '" + layer.name + "' must hold either a point cloud or a mesh");
    if (!layer.pointStates.empty() && layer.pointStates.size() != layer.pointCount())
        throw InvalidArgumentError("scan layer '" + layer.name + "': point states do not match the point count");
    m_nextId = std::max(m_nextId, layer.id + 1);
    position = std::min(position, m_layers.size());
    m_layers.insert(m_layers.begin() + static_cast<std::ptrdiff_t>(position), std::move(layer));
}

ScanLayer ScanLayers::remove(ScanLayerId id, std::size_t* position) {
    auto it = std::find_if(m_layers.begin(), m_layers.end(), [id](const ScanLayer& l) { return l.id == id; });
    if (it == m_layers.end()) throw InvalidArgumentError("no scan layer with id " + std::to_string(id));
    if (position) *position = static_cast<std::size_t>(it - m_layers.begin());
    ScanLayer out = std::move(*it);
    m_layers.erase(it);
    return out;
}

const ScanLayer* ScanLayers::find(ScanLayerId id) const {
    for (const auto& l : m_layers)
        if (l.id == id) return &l;
    return nullptr;
}

const ScanLayer& ScanLayers::get(ScanLayerId id) const {
    const ScanLayer* l = find(id);
    if (!l) throw InvalidArgumentError("no scan layer with id " + std::to_string(id));
    return *l;
}

ScanLayer& ScanLayers::edit(ScanLayerId id) { return const_cast<ScanLayer&>(get(id)); }

}  // namespace fenestra
