#include "app/copc_streaming.h"

#include "io/laz/copc_streamer.h"
#include "io/point_cloud_io.h"
#include "model/error.h"

#include <imgui.h>

#include <chrono>
#include <cstdio>

namespace fenestra {

PointCloud copcRootCloud(const std::string& path) {
    laz::CopcReader reader(path);
    const std::vector<laz::CopcNode> root = reader.nodesIn(reader.rootCube(), 0);
    std::vector<uint8_t> records;
    for (const laz::CopcNode& n : root) {
        const std::vector<uint8_t> r = reader.decodeNode(n);
        records.insert(records.end(), r.begin(), r.end());
    }
    return reader.toCloud(records);
}

bool isCopcFile(const std::string& path) { return laz::CopcReader::isCopc(path); }

std::size_t loadFullCopc(Document& doc, ScanLayerId id) {
    ScanLayer& l = doc.scans().edit(id);
    if (!l.isCloud() || l.sourcePath.empty() || !isCopcFile(l.sourcePath))
        throw InvalidStateError("scan layer '" + l.name + "' was not read from a COPC file");
    if (!l.pointStates.empty() || l.stateVersion != 0)
        throw InvalidStateError("scan layer '" + l.name + "' has had points selected, hidden or deleted; those edits refer to the streamed points' indices (open the file again to load it whole)");
    auto full = std::make_shared<const PointCloud>(readPointCloud(l.sourcePath));
    if (full->size() == l.pointCount()) throw InvalidStateError("scan layer '" + l.name + "' already holds all " + std::to_string(full->size()) + " points");
    l.cloud = std::move(full);
    doc.touch();
    return l.pointCount();
}

namespace {

/// What the camera looked like when a stream was last retargeted.
struct CameraKey {
    glm::dvec3 target{0.0};
    double yaw = 0, pitch = 0, distance = 0, fov = 0, aspect = 0;
    glm::dmat4 transform{1.0};
    bool operator==(const CameraKey& o) const {
        return target == o.target && yaw == o.yaw && pitch == o.pitch && distance == o.distance && fov == o.fov && aspect == o.aspect &&
               transform == o.transform;
    }
};

}  // namespace

struct CopcStreaming::Stream {
    std::unique_ptr<laz::CopcStreamer> streamer;
    std::string name;
    std::shared_ptr<const PointCloud> shown;  // the cloud this stream last put into the layer
    bool retargeted = false;
    bool loadingAll = false;
    CameraKey lastView;
    double openedAt = 0.0;
    bool reportedFirst = false;
};

namespace {
double nowSeconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

CopcStreaming::CopcStreaming(std::function<void(const std::string&)> log) : m_log(std::move(log)) {}
CopcStreaming::~CopcStreaming() = default;

bool CopcStreaming::update(Document& doc, const render::ScanCamera& camera, double aspect, bool moving, std::size_t budget) {
    ScanLayers& scans = doc.scans();
    // Streams of layers that are gone or now have point states (indices would no longer match).
    for (auto it = m_streams.begin(); it != m_streams.end();) {
        const ScanLayer* l = scans.find(it->first);
        // (or whose cloud someone else replaced: scan-load-full)
        if (!l || !l->isCloud() || !l->pointStates.empty() || l->stateVersion != 0 || l->cloud != it->second->shown)
            it = m_streams.erase(it);
        else ++it;
    }
    // New COPC cloud layers.
    for (const ScanLayer& l : scans.all()) {
        if (!l.isCloud() || m_seen.count(l.id)) continue;
        m_seen.insert(l.id);
        if (l.sourcePath.empty() || !l.pointStates.empty() || l.stateVersion != 0 || !isCopcFile(l.sourcePath)) continue;
        try {
            auto s = std::make_unique<Stream>();
            s->openedAt = nowSeconds();
            s->streamer = std::make_unique<laz::CopcStreamer>(l.sourcePath, budget);
            s->name = l.name;
            s->shown = l.cloud;
            if (s->streamer->filePoints() == l.pointCount()) continue;  // already whole (a one-node file, or read in full)
            m_streams[l.id] = std::move(s);
        } catch (const Error& e) {
            if (m_log) m_log(std::string("COPC streaming: ") + e.what());
        }
    }
    bool changed = false;
    for (auto it = m_streams.begin(); it != m_streams.end();) {
        const ScanLayerId id = it->first;
        Stream& s = *it->second;
        laz::CopcStreamer& st = *s.streamer;
        ScanLayer& layer = scans.edit(id);
        if (st.poll()) {
            std::shared_ptr<const PointCloud> cloud = st.residentCloud();
            if (!cloud->empty()) {
                layer.cloud = std::move(cloud);
                s.shown = layer.cloud;
                changed = true;
                if (!s.reportedFirst && st.progress().residentDepth >= 1) {
                    s.reportedFirst = true;
                    if (m_log) {
                        char buf[160];
                        std::snprintf(buf, sizeof buf, "%s: COPC depth 1 shown %.3f s after streaming started", s.name.c_str(), nowSeconds() - s.openedAt);
                        m_log(buf);
                    }
                }
            }
        }
        // Retarget when the camera rests somewhere new (and at the start). After the poll, so the
        // first frame shows the root alone and an eviction shows on the next frame.
        CameraKey key{camera.target, camera.yaw, camera.pitch, camera.distance, camera.fovYDegrees, aspect, layer.transform};
        if (!s.loadingAll && !moving && (!s.retargeted || !(key == s.lastView))) {
            laz::StreamView v;
            v.hasView = true;
            // The streamer works in the file's coordinates: undo the layer's registration.
            v.viewProjection = camera.projection(aspect) * camera.view(glm::dvec3(0.0)) * layer.transform;
            v.eye = glm::dvec3(glm::inverse(layer.transform) * glm::dvec4(camera.eye(), 1.0));
            st.setView(v);
            s.lastView = key;
            s.retargeted = true;
        }
        const std::string err = st.error();
        if (!err.empty()) {
            if (m_log) m_log("COPC streaming stopped: " + err);
            it = m_streams.erase(it);
            continue;
        }
        if (s.loadingAll && st.complete()) {
            if (m_log) m_log(s.name + ": all " + std::to_string(st.filePoints()) + " points loaded; streaming off for this layer");
            it = m_streams.erase(it);
            continue;
        }
        ++it;
    }
    if (changed) doc.touch();
    return changed;
}

bool CopcStreaming::busy() const {
    for (const auto& [id, s] : m_streams)
        if (!s->streamer->complete()) return true;
    return false;
}

bool CopcStreaming::loadAll(ScanLayerId layer) {
    auto it = m_streams.find(layer);
    if (it == m_streams.end()) return false;
    it->second->streamer->loadAll();
    it->second->loadingAll = true;
    return true;
}

const laz::CopcStreamer* CopcStreaming::stream(ScanLayerId layer) const {
    auto it = m_streams.find(layer);
    return it == m_streams.end() ? nullptr : it->second->streamer.get();
}

void CopcStreaming::panel() {
    for (const auto& [id, s] : m_streams) {
        const laz::StreamProgress p = s->streamer->progress();
        ImGui::Text("%u %s: COPC depth %d, %llu of %llu points wanted (budget %llu, file %llu)", id, s->name.c_str(), p.residentDepth,
                    static_cast<unsigned long long>(p.residentPoints), static_cast<unsigned long long>(p.targetPoints),
                    static_cast<unsigned long long>(s->streamer->budget()), static_cast<unsigned long long>(s->streamer->filePoints()));
        ImGui::SameLine();
        ImGui::PushID(static_cast<int>(id));
        if (!s->loadingAll && ImGui::SmallButton("Load all points")) loadAll(id);
        ImGui::PopID();
    }
}

void CopcStreaming::toolbar() {
    uint64_t have = 0, want = 0;
    for (const auto& [id, s] : m_streams) {
        const laz::StreamProgress p = s->streamer->progress();
        have += p.residentPoints;
        want += p.targetPoints;
    }
    if (want == 0 || have >= want) return;
    ImGui::SameLine();
    char label[64];
    std::snprintf(label, sizeof label, "COPC %.1f / %.1f M", have / 1e6, want / 1e6);
    ImGui::ProgressBar(float(double(have) / double(want)), ImVec2(160, 0), label);
}

}  // namespace fenestra
