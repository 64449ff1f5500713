#include "model/commands/group_commands.h"

#include "model/error.h"

#include <algorithm>
#include <unordered_set>

namespace fenestra {
namespace {

void checkName(const Document& doc, const std::string& name, GroupId self) {
    if (name.empty()) throw InvalidArgumentError("a group needs a name");
    for (const Group& g : doc.groups())
        if (g.name == name && g.id != self) throw InvalidArgumentError("a group named '" + name + "' exists already");
}

void checkMembers(const Document& doc, const std::vector<NodeId>& members) {
    if (members.empty()) throw InvalidArgumentError("a group needs at least one shape (the selection is empty)");
    for (NodeId n : members)
        if (!doc.tree().contains(n)) throw InvalidArgumentError("no shape with id " + std::to_string(n));
}

}  // namespace

void validateSyncGroupMembers(const Document& doc, const std::vector<NodeId>& members) {
    checkMembers(doc, members);
    if (members.size() < 2) throw InvalidArgumentError("a sync-group needs at least two shapes");
    std::unordered_set<NodeId> seen;
    for (NodeId n : members) {
        if (!seen.insert(n).second) throw InvalidArgumentError("shape " + doc.pathOf(n) + " is in the sync-group twice");
        // Leaves of a guillotine tree never overlap, so "leaves only" is what keeps any pixel from
        // being covered twice (Section 4.2, restriction 1).
        if (!doc.tree().shape(n).isLeaf())
            throw InvalidArgumentError("shape " + doc.pathOf(n) + " is not a leaf: sync-groups are built from leaves only");
    }
}

CreateGroup::CreateGroup(std::string name, std::vector<NodeId> members, bool sync)
    : m_name(std::move(name)), m_members(std::move(members)), m_sync(sync) {}

void CreateGroup::execute(Document& doc) {
    checkName(doc, m_name, kNoGroup);
    if (m_sync)
        validateSyncGroupMembers(doc, m_members);
    else
        checkMembers(doc, m_members);
    if (m_id == kNoGroup) m_id = doc.allocateGroupId();
    std::vector<NodeId> unique;
    for (NodeId n : m_members)
        if (std::find(unique.begin(), unique.end(), n) == unique.end()) unique.push_back(n);
    doc.groups().push_back(Group{m_id, m_name, std::move(unique), m_sync});
}

void CreateGroup::undo(Document& doc) {
    auto& gs = doc.groups();
    gs.erase(std::remove_if(gs.begin(), gs.end(), [&](const Group& g) { return g.id == m_id; }), gs.end());
}

void DeleteGroup::execute(Document& doc) {
    auto& gs = doc.groups();
    auto it = std::find_if(gs.begin(), gs.end(), [&](const Group& g) { return g.id == m_id; });
    if (it == gs.end()) throw InvalidArgumentError("no group with id " + std::to_string(m_id));
    m_group = *it;
    m_index = static_cast<std::size_t>(it - gs.begin());
    gs.erase(it);
}

void DeleteGroup::undo(Document& doc) {
    auto& gs = doc.groups();
    gs.insert(gs.begin() + static_cast<long>(std::min(m_index, gs.size())), m_group);
}

void RenameGroup::execute(Document& doc) {
    checkName(doc, m_new, m_id);
    Group& g = doc.editGroup(m_id);
    m_old = g.name;
    g.name = m_new;
}

void RenameGroup::undo(Document& doc) { doc.editGroup(m_id).name = m_old; }

void SetGroupMembers::execute(Document& doc) {
    Group& g = doc.editGroup(m_id);
    if (g.sync) throw InvalidArgumentError("'" + g.name + "' is a sync-group: release it and build a new one to change its members");
    if (m_new.empty()) throw InvalidStateError("group '" + g.name + "' would become empty; delete it instead");
    for (NodeId n : m_new)
        if (!doc.tree().contains(n)) throw InvalidArgumentError("no shape with id " + std::to_string(n));
    m_old = g.members;
    g.members = m_new;
}

void SetGroupMembers::undo(Document& doc) { doc.editGroup(m_id).members = m_old; }

}  // namespace fenestra
