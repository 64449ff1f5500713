#pragma once
// Edits of the document's template library (template_library.h) and of the templates assigned to
// shapes (Attributes::templateAssignment), as commands and as one-undo-step gestures.
//
// Template names are how shapes refer to templates, so the commands keep the two consistent:
// RemoveTemplate refuses while a shape uses the template (the gesture removeTemplate clears those
// assignments first in the same step when asked to), and ReplaceTemplate with a new name renames the
// assignments with it. Assignments themselves change through SetAttributes (set_attributes.h), so
// they undo like every other attribute.

#include "model/command.h"
#include "model/editing.h"
#include "model/template_library.h"

#include <optional>
#include <string>
#include <vector>

namespace fenestra {

class AddTemplate : public Command {
public:
    /// execute() throws InvalidArgumentError for a duplicate name or an invalid entry.
    explicit AddTemplate(TemplateEntry entry, std::size_t position = static_cast<std::size_t>(-1));
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Add template " + m_entry.name(); }
    std::size_t memoryBytes() const override;

private:
    TemplateEntry m_entry;
    std::size_t m_position;
    std::size_t m_inserted = 0;
};

class RemoveTemplate : public Command {
public:
    /// execute() throws InvalidArgumentError for an unknown name and InvalidStateError while a shape
    /// still uses the template (naming how many and one of them).
    explicit RemoveTemplate(std::string name) : m_name(std::move(name)) {}
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Remove template " + m_name; }
    std::size_t memoryBytes() const override;

private:
    std::string m_name;
    TemplateEntry m_removed;
    std::size_t m_position = 0;
};

/// Replaces an entry (edited vertices, faces, codes or weight). When `entry` has another name the
/// template is renamed and every assignment naming the old one follows.
class ReplaceTemplate : public Command {
public:
    /// execute() throws InvalidArgumentError (unknown name, new name taken, invalid entry).
    ReplaceTemplate(std::string name, TemplateEntry entry, std::string label = {});
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return m_label; }
    std::size_t memoryBytes() const override;

private:
    std::string m_name;
    TemplateEntry m_new;
    TemplateEntry m_old;
    std::vector<NodeId> m_renamed;  // shapes whose assignment was renamed
    std::string m_label;
};

// ---- gestures: each ONE undo step; the document is unchanged after any exception ------------------

/// Adds `entry` at the end of the library. Throws InvalidArgumentError (name taken, invalid).
void addTemplate(UndoStack& stack, const TemplateEntry& entry);
/// Removes a template. While shapes use it: with `clearAssignments` their assignments are cleared
/// in the same step, otherwise InvalidStateError ("template T1 is used by 12 shapes (0/1/2, …)").
void removeTemplate(UndoStack& stack, const std::string& name, bool clearAssignments);
/// Replaces the entry named `name` (edit; a new name renames, see ReplaceTemplate).
void replaceTemplate(UndoStack& stack, const std::string& name, const TemplateEntry& entry);
void renameTemplate(UndoStack& stack, const std::string& name, const std::string& newName);
/// Sets the entry's depth weight. Throws InvalidArgumentError (unknown, not finite and > 0).
void setTemplateWeight(UndoStack& stack, const std::string& name, double weight);

/// Throws InvalidArgumentError when `a` names no template of `doc`'s library, its weight is not
/// finite and > 0, or its offset or score is not finite.
void validateAssignment(const Document& doc, const TemplateAssignment& a);

/// Assigns `assignment` (nullopt: clears) to each of `nodes` and, under a sync-group scope, to the
/// corresponding shape of every member (editing.h): one undo step, "Assign template T1 (n shapes)".
/// Throws InvalidStateError for an empty list, InvalidArgumentError (unknown shape, validateAssignment).
void assignTemplate(UndoStack& stack, const std::vector<NodeId>& nodes, const std::optional<TemplateAssignment>& assignment,
                    SyncScope scope = {});
/// Sets the weight of the existing assignments of `nodes` (and their sync counterparts); shapes
/// without one are skipped. Throws InvalidStateError when none of them has an assignment.
void setAssignmentWeight(UndoStack& stack, const std::vector<NodeId>& nodes, double weight, SyncScope scope = {});

/// Inside a caller's transaction (fit-templates: all placements and the library additions as one
/// step): sets the assignment of one shape through SetAttributes. Validates as assignTemplate.
void appendAssignment(Transaction& tx, NodeId node, const std::optional<TemplateAssignment>& assignment);

}  // namespace fenestra
