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

glm::dvec3 ScanLayer::transformedWorld(std::size_t i) const {
    const glm::dvec3 w = cloud->world(i);
    return hasTransform() ? glm::dvec3(transform * glm::dvec4(w, 1.0)) : w;
}

glm::dmat4 transformAbout(const glm::dmat4& t, const glm::dvec3& origin) {
    glm::dmat4 to(1.0), from(1.0);
    to[3] = glm::dvec4(origin, 1.0);
    from[3] = glm::dvec4(-origin, 1.0);
    return from * t * to;
}

PointCloud transformedPoints(const ScanLayer& layer, bool visibleOnly) {
    if (!layer.cloud) throw InvalidStateError("scan layer '" + layer.name + "' is a mesh, not a point cloud");
    const PointCloud& c = *layer.cloud;
    // Relative to the cloud's own origin, so float positions keep their precision after the move.
    const glm::dmat4 m = transformAbout(layer.transform, c.origin);
    const bool move = layer.hasTransform();
    PointCloud out;
    out.origin = c.origin;
    out.positions.reserve(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (visibleOnly && !layer.pointVisible(i)) continue;
        out.positions.push_back(move ? glm::vec3(m * glm::dvec4(glm::dvec3(c.positions[i]), 1.0)) : c.positions[i]);
    }
    return out;
}

Mesh transformedMesh(const ScanLayer& layer) {
    if (!layer.mesh) throw InvalidStateError("scan layer '" + layer.name + "' is a point cloud, not a mesh");
    Mesh out = *layer.mesh;
    if (!layer.hasTransform()) return out;
    const glm::dmat4 m = transformAbout(layer.transform, out.origin);
    for (auto& v : out.vertices) v = glm::dvec3(m * glm::dvec4(v, 1.0));
    return out;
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

namespace {

std::vector<std::uint32_t> rangesWith(const ScanLayer& layer, std::uint8_t bit) {
    std::vector<std::uint32_t> out;
    const std::size_t n = layer.pointStates.size();
    for (std::size_t i = 0; i < n;) {
        if (!(layer.pointStates[i] & bit)) {
            ++i;
            continue;
        }
        const std::size_t begin = i;
        while (i < n && (layer.pointStates[i] & bit)) ++i;
        out.push_back(static_cast<std::uint32_t>(begin));
        out.push_back(static_cast<std::uint32_t>(i));
    }
    return out;
}

}  // namespace

ScanLayerRef scanLayerRef(const ScanLayer& layer) {
    ScanLayerRef r;
    r.name = layer.name;
    r.sourcePath = layer.sourcePath;
    r.mesh = layer.isMesh();
    r.visible = layer.visible;
    r.hiddenRanges = rangesWith(layer, kPointHidden);
    r.deletedRanges = rangesWith(layer, kPointDeleted);
    r.transform = layer.transform;
    return r;
}

void applyScanLayerRef(ScanLayer& layer, const ScanLayerRef& ref) {
    layer.visible = ref.visible;
    if (layer.transform != ref.transform) {
        layer.transform = ref.transform;
        ++layer.transformVersion;
    }
    if (ref.hiddenRanges.empty() && ref.deletedRanges.empty()) return;
    layer.ensureStates();
    const std::size_t n = layer.pointCount();
    for (const auto& [ranges, bit] : {std::pair{&ref.hiddenRanges, kPointHidden}, std::pair{&ref.deletedRanges, kPointDeleted}})
        for (std::size_t k = 0; k + 1 < ranges->size(); k += 2) {
            if ((*ranges)[k + 1] > n)
                throw InvalidArgumentError(ref.sourcePath + ": the project marks points up to " + std::to_string((*ranges)[k + 1]) +
                                           " but the file has " + std::to_string(n) + " (it changed since the project was saved)");
            for (std::uint32_t i = (*ranges)[k]; i < (*ranges)[k + 1]; ++i) layer.pointStates[i] |= bit;
        }
    ++layer.stateVersion;
}

PointCloud pointsWithoutDeleted(const ScanLayer& layer) {
    if (!layer.cloud) throw InvalidStateError("scan layer '" + layer.name + "' is a mesh, not a point cloud");
    const PointCloud& c = *layer.cloud;
    PointCloud out;
    out.origin = c.origin;
    for (const ScalarField& f : c.scalars) out.scalars.push_back({f.name, {}});
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (layer.state(i) & kPointDeleted) continue;
        out.positions.push_back(c.positions[i]);
        if (c.hasNormals()) out.normals.push_back(c.normals[i]);
        if (c.hasColors()) out.colors.push_back(c.colors[i]);
        if (c.hasIntensity()) out.intensity.push_back(c.intensity[i]);
        for (std::size_t f = 0; f < c.scalars.size(); ++f) out.scalars[f].values.push_back(c.scalars[f].values[i]);
    }
    return out;
}

}  // namespace fenestra
