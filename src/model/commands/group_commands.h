#pragma once
// Commands on groups and sync-groups: create, delete (= release a sync-group), rename, and set
// the member list (which group add, subtract and union are built on).

#include "model/command.h"

namespace fenestra {

class CreateGroup : public Command {
public:
    /// execute() throws InvalidArgumentError for an empty member list, an unknown shape, a
    /// duplicate name, or — for a sync-group — members that are not leaves, repeat a shape, or
    /// number fewer than two (Musialski et al. 2012, Section 4.2).
    CreateGroup(std::string name, std::vector<NodeId> members, bool sync);
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return m_sync ? "Create sync-group " + m_name : "Create group " + m_name; }
    GroupId groupId() const { return m_id; }

private:
    std::string m_name;
    std::vector<NodeId> m_members;
    bool m_sync;
    GroupId m_id = kNoGroup;
};

/// Deletes a group, or releases a sync-group. Its shapes are untouched.
class DeleteGroup : public Command {
public:
    explicit DeleteGroup(GroupId id) : m_id(id) {}
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return (m_group.sync ? "Release sync-group " : "Delete group ") + m_group.name; }

private:
    GroupId m_id;
    Group m_group;
    std::size_t m_index = 0;
};

class RenameGroup : public Command {
public:
    RenameGroup(GroupId id, std::string name) : m_id(id), m_new(std::move(name)) {}
    /// Throws InvalidArgumentError for an empty or duplicate name.
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Rename group to " + m_new; }

private:
    GroupId m_id;
    std::string m_new;
    std::string m_old;
};

/// Replaces a plain group's members (sync-groups keep their members: release and rebuild instead).
class SetGroupMembers : public Command {
public:
    SetGroupMembers(GroupId id, std::vector<NodeId> members, std::string label)
        : m_id(id), m_new(std::move(members)), m_label(std::move(label)) {}
    /// Throws InvalidArgumentError for an unknown shape or a sync-group; InvalidStateError for an
    /// empty result (delete the group instead).
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return m_label; }

private:
    GroupId m_id;
    std::vector<NodeId> m_new;
    std::vector<NodeId> m_old;
    std::string m_label;
};

/// Validates a would-be sync-group; throws InvalidArgumentError saying which rule is broken.
void validateSyncGroupMembers(const Document& doc, const std::vector<NodeId>& members);

}  // namespace fenestra
