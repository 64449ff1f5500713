#pragma once
// The command pattern behind undo (after Aseprite's app/cmd). A command records, when it is
// built or first executed, everything it needs to undo itself; it refers to shapes and groups by
// stable id, never by pointer, and owns any subtree it removed.
//
// Contract: execute() either fully applies the change or throws fenestra::Error and leaves the
// document exactly as it was. undo() is only called on the state execute()/redo() produced, redo()
// only on the state undo() produced; neither may fail on such a state.

#include "model/document.h"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace fenestra {

class Command {
public:
    virtual ~Command() = default;
    virtual void execute(Document& doc) = 0;
    virtual void undo(Document& doc) = 0;
    virtual void redo(Document& doc) { execute(doc); }
    /// Human label for the history list ("Split shape 0/2 at y=120").
    virtual std::string label() const = 0;
    /// Approximate heap memory held for undo, for the undo stack's memory cap.
    virtual std::size_t memoryBytes() const { return sizeof(*this); }
};

/// Several commands as one undo step. execute() runs the parts in order and, if one throws,
/// undoes those already run before rethrowing, so the composite is all-or-nothing.
class CompositeCommand : public Command {
public:
    explicit CompositeCommand(std::string label) : m_label(std::move(label)) {}
    void add(std::unique_ptr<Command> c) { m_parts.push_back(std::move(c)); }
    bool empty() const { return m_parts.empty(); }
    std::size_t size() const { return m_parts.size(); }

    void execute(Document& doc) override;
    void undo(Document& doc) override;
    void redo(Document& doc) override;
    std::string label() const override { return m_label; }
    std::size_t memoryBytes() const override;

private:
    std::string m_label;
    std::vector<std::unique_ptr<Command>> m_parts;
};

}  // namespace fenestra
