#pragma once
// The document a user edits: façades with their shape trees, groups and sync-groups, and the
// operation log. Only commands change a document (see command.h); everything else reads it.

#include "model/facade.h"
#include "model/group.h"
#include "model/operation_log.h"
#include "model/scan_layer.h"
#include "model/shape_tree.h"
#include "model/template_library.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra {

class Document {
public:
    ShapeTree& tree() { return m_tree; }
    const ShapeTree& tree() const { return m_tree; }

    std::vector<Facade>& facades() { return m_facades; }
    const std::vector<Facade>& facades() const { return m_facades; }
    /// The façade whose tree holds `node`. Throws InvalidArgumentError if none does.
    const Facade& facadeOf(NodeId node) const;
    int facadeIndexOf(NodeId node) const;

    std::vector<Group>& groups() { return m_groups; }
    const std::vector<Group>& groups() const { return m_groups; }
    /// Throws InvalidArgumentError ("no group with id N") for an unknown id.
    const Group& group(GroupId id) const;
    Group& editGroup(GroupId id);
    const Group* findGroup(GroupId id) const;
    /// Throws InvalidArgumentError for an unknown name.
    const Group& groupByName(const std::string& name) const;
    GroupId allocateGroupId() { return m_nextGroupId++; }
    GroupId nextGroupId() const { return m_nextGroupId; }
    void setNextGroupId(GroupId id) { m_nextGroupId = id; }
    /// Sync-groups with a member that is an ancestor-or-self of `node`.
    std::vector<GroupId> syncGroupsAbove(NodeId node) const;

    /// Cluster ids are allocated per automatic split, so they are unique document-wide.
    int allocateClusterIds(int count) {
        const int base = m_nextClusterId;
        m_nextClusterId += count;
        return base;
    }
    int nextClusterId() const { return m_nextClusterId; }
    void setNextClusterId(int id) { m_nextClusterId = id; }

    /// Point clouds and meshes loaded for inspection (scan_layer.h); changed only by commands.
    ScanLayers& scans() { return m_scans; }
    const ScanLayers& scans() const { return m_scans; }

    /// Coded planar meshes shapes refer to by name (template_library.h); changed only by commands.
    TemplateLibrary& templates() { return m_templates; }
    const TemplateLibrary& templates() const { return m_templates; }
    /// Shapes (all façades) whose Attributes::templateAssignment names `name`, in id order.
    std::vector<NodeId> shapesUsingTemplate(const std::string& name) const;

    OperationLog& log() { return m_log; }
    const OperationLog& log() const { return m_log; }

    /// Incremented by every executed, undone or redone command; views redraw when it changes.
    std::uint64_t revision() const { return m_revision; }
    void touch() { ++m_revision; }

    /// Resolves a path such as "0/2/1": façade index, then child indices from its root.
    /// Throws InvalidArgumentError naming the path.
    NodeId nodeAtPath(const std::string& path) const;
    std::string pathOf(NodeId node) const;

private:
    ShapeTree m_tree;
    std::vector<Facade> m_facades;
    std::vector<Group> m_groups;
    OperationLog m_log;
    ScanLayers m_scans;
    TemplateLibrary m_templates;
    GroupId m_nextGroupId = 1;
    int m_nextClusterId = 0;
    std::uint64_t m_revision = 0;
};

}  // namespace fenestra
