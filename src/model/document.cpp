#include "model/document.h"

#include "model/error.h"

#include <algorithm>
#include <charconv>
#include <string>

namespace fenestra {

int Document::facadeIndexOf(NodeId node) const {
    const NodeId root = m_tree.rootOf(node);
    for (std::size_t i = 0; i < m_facades.size(); ++i)
        if (m_facades[i].root == root) return static_cast<int>(i);
    throw InvalidArgumentError("shape " + std::to_string(node) + " belongs to no façade");
}

const Facade& Document::facadeOf(NodeId node) const { return m_facades[static_cast<std::size_t>(facadeIndexOf(node))]; }

const Group& Document::group(GroupId id) const {
    if (const Group* g = findGroup(id)) return *g;
    throw InvalidArgumentError("no group with id " + std::to_string(id));
}

Group& Document::editGroup(GroupId id) {
    for (Group& g : m_groups)
        if (g.id == id) return g;
    throw InvalidArgumentError("no group with id " + std::to_string(id));
}

const Group* Document::findGroup(GroupId id) const {
    for (const Group& g : m_groups)
        if (g.id == id) return &g;
    return nullptr;
}

const Group& Document::groupByName(const std::string& name) const {
    for (const Group& g : m_groups)
        if (g.name == name) return g;
    throw InvalidArgumentError("no group named '" + name + "'");
}

std::vector<GroupId> Document::syncGroupsAbove(NodeId node) const {
    std::vector<GroupId> out;
    for (const Group& g : m_groups) {
        if (!g.sync) continue;
        for (NodeId m : g.members)
            if (m_tree.contains(m) && m_tree.isAncestorOrSelf(m, node)) {
                out.push_back(g.id);
                break;
            }
    }
    return out;
}

std::vector<NodeId> Document::shapesUsingTemplate(const std::string& name) const {
    std::vector<NodeId> out;
    m_tree.forEach([&](const Shape& s) {
        if (s.attributes.templateAssignment && s.attributes.templateAssignment->name == name) out.push_back(s.id);
    });
    std::sort(out.begin(), out.end());
    return out;
}

NodeId Document::nodeAtPath(const std::string& path) const {
    std::vector<int> parts;
    std::size_t pos = 0;
    while (pos <= path.size()) {
        const std::size_t slash = path.find('/', pos);
        const std::size_t end = slash == std::string::npos ? path.size() : slash;
        int value = -1;
        auto [ptr, ec] = std::from_chars(path.data() + pos, path.data() + end, value);
        if (ec != std::errc() || ptr != path.data() + end || value < 0)
            throw InvalidArgumentError("bad shape path '" + path + "' (expected e.g. 0/2/1)");
        parts.push_back(value);
        if (slash == std::string::npos) break;
        pos = slash + 1;
    }
    if (parts.empty() || parts[0] >= static_cast<int>(m_facades.size()))
        throw InvalidArgumentError("shape path '" + path + "': no façade " + (parts.empty() ? std::string("?") : std::to_string(parts[0])));
    const NodeId n = m_tree.follow(m_facades[static_cast<std::size_t>(parts[0])].root, std::vector<int>(parts.begin() + 1, parts.end()));
    if (n == kNoNode) throw InvalidArgumentError("shape path '" + path + "' does not exist");
    return n;
}

std::string Document::pathOf(NodeId node) const {
    std::string out = std::to_string(facadeIndexOf(node));
    for (int i : m_tree.pathFrom(m_tree.rootOf(node), node)) {
        out += '/';
        out += std::to_string(i);
    }
    return out;
}

}  // namespace fenestra
