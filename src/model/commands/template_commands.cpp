#include "model/commands/template_commands.h"

#include "model/commands/set_attributes.h"
#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace fenestra {
namespace {

std::size_t entryBytes(const TemplateEntry& e) {
    std::size_t n = sizeof(e) + e.mesh.vertices.size() * sizeof(Vec2);
    for (const CodedFace& f : e.mesh.faces) n += sizeof(f) + f.vertices.size() * sizeof(int) + f.codes.size() * sizeof(FaceCode);
    return n;
}

std::string countSuffix(std::size_t n) { return n > 1 ? " (" + std::to_string(n) + " shapes)" : std::string(); }

std::string usedByMessage(const Document& doc, const std::string& name, const std::vector<NodeId>& users) {
    std::string list;
    for (std::size_t i = 0; i < users.size() && i < 3; ++i) list += (i ? ", " : "") + doc.pathOf(users[i]);
    if (users.size() > 3) list += ", …";
    return "template " + name + " is used by " + std::to_string(users.size()) + (users.size() == 1 ? " shape (" : " shapes (") + list + ")";
}

// Shapes of `nodes` and their sync counterparts, each once, in the order first met.
std::vector<NodeId> expandedTargets(const Document& doc, const std::vector<NodeId>& nodes, SyncScope scope) {
    std::vector<NodeId> out;
    std::set<NodeId> seen;
    for (NodeId n : nodes)
        for (NodeId t : correspondingShapes(doc, n, scope))
            if (seen.insert(t).second) out.push_back(t);
    return out;
}

}  // namespace

// ---- AddTemplate --------------------------------------------------------------------------------

AddTemplate::AddTemplate(TemplateEntry entry, std::size_t position) : m_entry(std::move(entry)), m_position(position) {}

void AddTemplate::execute(Document& doc) {
    TemplateLibrary& lib = doc.templates();
    m_inserted = std::min(m_position, lib.size());
    lib.insert(m_entry, m_inserted);
}

void AddTemplate::undo(Document& doc) { doc.templates().remove(m_entry.name()); }

std::size_t AddTemplate::memoryBytes() const { return sizeof(*this) + entryBytes(m_entry); }

// ---- RemoveTemplate -----------------------------------------------------------------------------

void RemoveTemplate::execute(Document& doc) {
    doc.templates().get(m_name);  // throws for an unknown name
    const std::vector<NodeId> users = doc.shapesUsingTemplate(m_name);
    if (!users.empty()) throw InvalidStateError(usedByMessage(doc, m_name, users) + ": clear those assignments first");
    m_removed = doc.templates().remove(m_name, &m_position);
}

void RemoveTemplate::undo(Document& doc) { doc.templates().insert(m_removed, m_position); }

std::size_t RemoveTemplate::memoryBytes() const { return sizeof(*this) + entryBytes(m_removed); }

// ---- ReplaceTemplate ----------------------------------------------------------------------------

ReplaceTemplate::ReplaceTemplate(std::string name, TemplateEntry entry, std::string label)
    : m_name(std::move(name)), m_new(std::move(entry)), m_label(std::move(label)) {
    if (m_label.empty()) m_label = m_new.name() == m_name ? "Edit template " + m_name : "Rename template " + m_name + " to " + m_new.name();
}

void ReplaceTemplate::execute(Document& doc) {
    m_old = doc.templates().replace(m_name, m_new);
    m_renamed.clear();
    if (m_new.name() == m_name) return;
    m_renamed = doc.shapesUsingTemplate(m_name);
    for (NodeId n : m_renamed) doc.tree().edit(n).attributes.templateAssignment->name = m_new.name();
}

void ReplaceTemplate::undo(Document& doc) {
    for (NodeId n : m_renamed) doc.tree().edit(n).attributes.templateAssignment->name = m_name;
    doc.templates().replace(m_new.name(), m_old);
}

std::size_t ReplaceTemplate::memoryBytes() const {
    return sizeof(*this) + entryBytes(m_new) + entryBytes(m_old) + m_renamed.size() * sizeof(NodeId);
}

// ---- gestures -----------------------------------------------------------------------------------

void addTemplate(UndoStack& stack, const TemplateEntry& entry) { stack.push(std::make_unique<AddTemplate>(entry)); }

void removeTemplate(UndoStack& stack, const std::string& name, bool clearAssignments) {
    Document& doc = stack.document();
    doc.templates().get(name);
    const std::vector<NodeId> users = doc.shapesUsingTemplate(name);
    if (!users.empty() && !clearAssignments)
        throw InvalidStateError(usedByMessage(doc, name, users) + " (remove with clear=1 to clear them too)");
    Transaction tx(stack, "Remove template " + name + (users.empty() ? std::string() : " and its " + std::to_string(users.size()) + " placement(s)"));
    for (NodeId n : users) appendAssignment(tx, n, std::nullopt);
    tx.add(std::make_unique<RemoveTemplate>(name));
    tx.commit();
}

void replaceTemplate(UndoStack& stack, const std::string& name, const TemplateEntry& entry) {
    stack.push(std::make_unique<ReplaceTemplate>(name, entry));
}

void renameTemplate(UndoStack& stack, const std::string& name, const std::string& newName) {
    TemplateEntry e = stack.document().templates().get(name);
    e.mesh.name = newName;
    stack.push(std::make_unique<ReplaceTemplate>(name, std::move(e)));
}

void setTemplateWeight(UndoStack& stack, const std::string& name, double weight) {
    TemplateEntry e = stack.document().templates().get(name);
    e.weight = weight;
    stack.push(std::make_unique<ReplaceTemplate>(name, std::move(e), "Set weight of template " + name));
}

void validateAssignment(const Document& doc, const TemplateAssignment& a) {
    doc.templates().get(a.name);
    if (!std::isfinite(a.weight) || !(a.weight > 0.0)) throw InvalidArgumentError("template " + a.name + ": weight must be a positive number");
    if (!std::isfinite(a.offset.x) || !std::isfinite(a.offset.y)) throw InvalidArgumentError("template " + a.name + ": offset must be finite");
    if (a.score && !std::isfinite(*a.score)) throw InvalidArgumentError("template " + a.name + ": score must be finite");
}

void appendAssignment(Transaction& tx, NodeId node, const std::optional<TemplateAssignment>& assignment) {
    Document& doc = tx.document();
    if (assignment) validateAssignment(doc, *assignment);
    Attributes a = doc.tree().shape(node).attributes;
    a.templateAssignment = assignment;
    tx.add(std::make_unique<SetAttributes>(node, std::move(a)));
}

void assignTemplate(UndoStack& stack, const std::vector<NodeId>& nodes, const std::optional<TemplateAssignment>& assignment, SyncScope scope) {
    Document& doc = stack.document();
    if (nodes.empty()) throw InvalidStateError("nothing selected to assign a template to");
    if (assignment) validateAssignment(doc, *assignment);
    const std::vector<NodeId> targets = expandedTargets(doc, nodes, scope);
    Transaction tx(stack, (assignment ? "Assign template " + assignment->name : std::string("Clear template")) + countSuffix(targets.size()));
    for (NodeId n : targets) appendAssignment(tx, n, assignment);
    tx.commit();
}

void setAssignmentWeight(UndoStack& stack, const std::vector<NodeId>& nodes, double weight, SyncScope scope) {
    Document& doc = stack.document();
    if (nodes.empty()) throw InvalidStateError("nothing selected to set a template weight on");
    if (!std::isfinite(weight) || !(weight > 0.0)) throw InvalidArgumentError("template weight must be a positive number");
    std::vector<NodeId> with;
    for (NodeId n : expandedTargets(doc, nodes, scope))
        if (doc.tree().shape(n).attributes.templateAssignment) with.push_back(n);
    if (with.empty()) throw InvalidStateError("none of the shapes has a template assigned");
    Transaction tx(stack, "Set template weight" + countSuffix(with.size()));
    for (NodeId n : with) {
        TemplateAssignment a = *doc.tree().shape(n).attributes.templateAssignment;
        a.weight = weight;
        appendAssignment(tx, n, a);
    }
    tx.commit();
}

}  // namespace fenestra
