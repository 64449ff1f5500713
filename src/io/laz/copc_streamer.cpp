#include "io/laz/copc_streamer.h"

#include "model/error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <queue>
#include <unordered_map>

namespace fenestra::laz {

namespace {

uint64_t keyHash(const VoxelKey& k) {
    return (uint64_t(uint32_t(k.d)) << 54) ^ (uint64_t(uint32_t(k.x)) << 36) ^ (uint64_t(uint32_t(k.y)) << 18) ^ uint64_t(uint32_t(k.z));
}

/// Appends `src` to `dst` (same attributes when dst is empty; attributes missing on one side are
/// dropped, since an attribute must be empty or cover every point).
void appendCloud(PointCloud& dst, const PointCloud& src) {
    if (dst.empty()) {
        dst = src;
        return;
    }
    const std::size_t before = dst.size();
    const glm::dvec3 shift = src.origin - dst.origin;
    dst.positions.reserve(before + src.size());
    for (const glm::vec3& p : src.positions) dst.positions.push_back(glm::vec3(glm::dvec3(p) + shift));
    const auto join = [&](auto& a, const auto& b) {
        if (a.size() == before && b.size() == src.size()) a.insert(a.end(), b.begin(), b.end());
        else a.clear();
    };
    join(dst.normals, src.normals);
    join(dst.colors, src.colors);
    join(dst.intensity, src.intensity);
    for (auto it = dst.scalars.begin(); it != dst.scalars.end();) {
        const ScalarField* s = src.scalar(it->name);
        if (s && s->values.size() == src.size() && it->values.size() == before) {
            it->values.insert(it->values.end(), s->values.begin(), s->values.end());
            ++it;
        } else {
            it = dst.scalars.erase(it);
        }
    }
}

}  // namespace

bool boxMeetsFrustum(const CopcBox& box, const glm::dmat4& vp) {
    glm::dvec4 c[8];
    for (int i = 0; i < 8; ++i)
        c[i] = vp * glm::dvec4(i & 1 ? box.hi.x : box.lo.x, i & 2 ? box.hi.y : box.lo.y, i & 4 ? box.hi.z : box.lo.z, 1.0);
    for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            bool allOut = true;
            for (int i = 0; i < 8 && allOut; ++i) allOut = sign * c[i][axis] > c[i].w;
            if (allOut) return false;
        }
    return true;
}

std::vector<StreamNode> streamNodes(CopcReader& reader) {
    const std::vector<CopcNode>& all = reader.allNodes();
    std::vector<StreamNode> out;
    out.reserve(all.size());
    std::unordered_map<uint64_t, int> index;
    // Parents first: sort by depth (stable, so file order within a level).
    std::vector<const CopcNode*> sorted;
    for (const CopcNode& n : all) sorted.push_back(&n);
    std::stable_sort(sorted.begin(), sorted.end(), [](const CopcNode* a, const CopcNode* b) { return a->key.d < b->key.d; });
    for (const CopcNode* n : sorted) {
        StreamNode s;
        s.node = *n;
        s.cube = reader.nodeCube(n->key);
        // The nearest ancestor with points (an empty intermediate node is not listed).
        for (VoxelKey k = n->key; k.d > 0 && s.parent < 0;) {
            k = {k.d - 1, k.x / 2, k.y / 2, k.z / 2};
            if (auto it = index.find(keyHash(k)); it != index.end()) s.parent = it->second;
        }
        index[keyHash(n->key)] = static_cast<int>(out.size());
        out.push_back(s);
    }
    return out;
}

int overviewDepthFor(const std::vector<StreamNode>& nodes, uint64_t budget) {
    std::vector<uint64_t> perLevel;
    for (const StreamNode& n : nodes) {
        if (perLevel.size() <= std::size_t(n.node.key.d)) perLevel.resize(n.node.key.d + 1, 0);
        perLevel[n.node.key.d] += n.node.pointCount;
    }
    int depth = 0;
    uint64_t sum = 0;
    for (std::size_t d = 0; d < perLevel.size(); ++d) {
        sum += perLevel[d];
        if (sum > budget / 4) break;
        depth = static_cast<int>(d);
    }
    return depth;
}

std::vector<std::size_t> selectStreamNodes(const std::vector<StreamNode>& nodes, const StreamView& view, uint64_t budget,
                                           int overviewDepth) {
    if (nodes.empty()) return {};
    if (overviewDepth < 0) overviewDepth = overviewDepthFor(nodes, budget);
    std::vector<std::vector<std::size_t>> children(nodes.size());
    std::vector<std::size_t> roots;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (nodes[i].parent >= 0) children[std::size_t(nodes[i].parent)].push_back(i);
        else roots.push_back(i);
    }
    // Priority: overview levels first (level by level), then projected size.
    struct Item {
        bool overview;
        double value;
        std::size_t index;
        bool operator<(const Item& o) const {  // std::priority_queue pops the largest
            if (overview != o.overview) return !overview;
            if (value != o.value) return value < o.value;
            return index > o.index;
        }
    };
    const auto item = [&](std::size_t i) -> std::optional<Item> {
        const StreamNode& n = nodes[i];
        const int d = n.node.key.d;
        if (d <= overviewDepth) return Item{true, -double(d), i};
        if (!view.hasView) return Item{false, -double(d), i};
        if (!boxMeetsFrustum(n.cube, view.viewProjection)) return std::nullopt;
        const glm::dvec3 centre = 0.5 * (n.cube.lo + n.cube.hi);
        const double radius = 0.5 * glm::length(n.cube.hi - n.cube.lo);
        const double dist = std::max(glm::length(view.eye - centre) - radius, 1e-3 * radius);
        return Item{false, radius / dist, i};
    };
    std::priority_queue<Item> queue;
    for (std::size_t r : roots)
        if (auto it = item(r)) queue.push(*it);
    std::vector<std::size_t> chosen;
    uint64_t total = 0;
    while (!queue.empty()) {
        const Item top = queue.top();
        queue.pop();
        const StreamNode& n = nodes[top.index];
        const bool root = n.parent < 0 && n.node.key.d == 0;
        if (!root && total + n.node.pointCount > budget) continue;  // its subtree is skipped
        chosen.push_back(top.index);
        total += n.node.pointCount;
        for (std::size_t c : children[top.index])
            if (auto it = item(c)) queue.push(*it);
    }
    return chosen;
}

CopcStreamer::CopcStreamer(const std::string& path, uint64_t budget) : m_path(path), m_budget(budget) {
    m_reader = std::make_unique<CopcReader>(path);
    m_nodes = streamNodes(*m_reader);
    m_filePoints = 0;
    for (const StreamNode& n : m_nodes) m_filePoints += n.node.pointCount;
    m_overviewDepth = overviewDepthFor(m_nodes, budget);
    m_target.assign(m_nodes.size(), 0);
    if (!m_nodes.empty() && m_nodes[0].node.key.d == 0) {
        m_resident[0] = std::make_shared<const PointCloud>(m_reader->toCloud(m_reader->decodeNode(m_nodes[0].node)));
        m_target[0] = 1;
        m_targetOrder = {0};
        m_changed = true;
    }
    m_thread = std::thread([this] { worker(); });
}

CopcStreamer::~CopcStreamer() {
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_stop = true;
    }
    m_workCv.notify_all();
    if (m_thread.joinable()) m_thread.join();
}

void CopcStreamer::worker() {
    std::unique_lock<std::mutex> lock(m_mutex);
    while (true) {
        m_workCv.wait(lock, [&] { return m_stop || (!m_queue.empty() && m_error.empty()); });
        if (m_stop) return;
        const std::size_t i = m_queue.front();
        m_queue.pop_front();
        m_decoding = long(i);
        lock.unlock();
        std::shared_ptr<const PointCloud> cloud;
        std::string error;
        try {
            cloud = std::make_shared<const PointCloud>(m_reader->toCloud(m_reader->decodeNode(m_nodes[i].node)));
        } catch (const std::exception& e) {
            error = e.what();
        }
        lock.lock();
        m_decoding = -1;
        if (!error.empty()) m_error = error;
        else if (m_target[i] && !m_resident.count(i)) m_ready[i] = std::move(cloud);
        m_readyCv.notify_all();
    }
}

void CopcStreamer::retarget(const std::vector<std::size_t>& order) {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_target.assign(m_nodes.size(), 0);
    for (std::size_t i : order) m_target[i] = 1;
    m_targetOrder = order;
    for (auto it = m_resident.begin(); it != m_resident.end();) {
        if (m_target[it->first]) {
            ++it;
        } else {
            it = m_resident.erase(it);
            m_changed = true;
        }
    }
    for (auto it = m_ready.begin(); it != m_ready.end();) it = m_target[it->first] ? std::next(it) : m_ready.erase(it);
    std::vector<std::size_t> todo;
    for (std::size_t i : order)
        if (!m_resident.count(i) && !m_ready.count(i) && long(i) != m_decoding) todo.push_back(i);
    std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) { return m_nodes[a].node.key.d < m_nodes[b].node.key.d; });
    m_queue.assign(todo.begin(), todo.end());
    m_workCv.notify_all();
    m_readyCv.notify_all();
}

void CopcStreamer::setView(const StreamView& view) { retarget(selectStreamNodes(m_nodes, view, m_budget, m_overviewDepth)); }

void CopcStreamer::loadAll() {
    std::vector<std::size_t> all(m_nodes.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    retarget(all);
}

bool CopcStreamer::poll() {
    std::lock_guard<std::mutex> lock(m_mutex);
    int shallowest = -1;
    for (std::size_t i : m_targetOrder)
        if (!m_resident.count(i)) {
            const int d = m_nodes[i].node.key.d;
            if (shallowest < 0 || d < shallowest) shallowest = d;
        }
    for (auto it = m_ready.begin(); it != m_ready.end();) {
        if (m_nodes[it->first].node.key.d == shallowest) {
            m_resident[it->first] = std::move(it->second);
            it = m_ready.erase(it);
            m_changed = true;
        } else {
            ++it;
        }
    }
    const bool changed = m_changed;
    m_changed = false;
    return changed;
}

std::vector<std::size_t> CopcStreamer::resident() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    std::vector<std::size_t> out;
    for (std::size_t i : m_targetOrder)
        if (m_resident.count(i)) out.push_back(i);
    std::stable_sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) { return m_nodes[a].node.key.d < m_nodes[b].node.key.d; });
    return out;
}

std::shared_ptr<const PointCloud> CopcStreamer::residentCloud() const {
    const std::vector<std::size_t> order = resident();
    std::vector<std::shared_ptr<const PointCloud>> parts;
    std::size_t total = 0;
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        for (std::size_t i : order)
            if (auto it = m_resident.find(i); it != m_resident.end()) {
                parts.push_back(it->second);
                total += it->second->size();
            }
    }
    auto cloud = std::make_shared<PointCloud>();
    if (!parts.empty()) {
        *cloud = *parts.front();
        cloud->positions.reserve(total);
        for (std::size_t k = 1; k < parts.size(); ++k) appendCloud(*cloud, *parts[k]);
    }
    return cloud;
}

StreamProgress CopcStreamer::progress() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    StreamProgress p;
    for (std::size_t i : m_targetOrder) {
        p.targetPoints += m_nodes[i].node.pointCount;
        ++p.targetNodes;
    }
    for (const auto& [i, c] : m_resident) {
        p.residentPoints += m_nodes[i].node.pointCount;
        ++p.residentNodes;
        p.residentDepth = std::max(p.residentDepth, m_nodes[i].node.key.d);
    }
    return p;
}

bool CopcStreamer::complete() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    if (!m_error.empty()) return true;
    return m_queue.empty() && m_decoding < 0 && m_ready.empty();
}

void CopcStreamer::waitForReady(double seconds) const {
    std::unique_lock<std::mutex> lock(m_mutex);
    m_readyCv.wait_for(lock, std::chrono::duration<double>(seconds),
                       [&] { return !m_ready.empty() || !m_error.empty() || (m_queue.empty() && m_decoding < 0); });
}

std::string CopcStreamer::error() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_error;
}

}  // namespace fenestra::laz
