#pragma once
// The undo stack: one entry per user gesture, with labels for a history list.
//
// Memory policy: the stack keeps at most maxCommands() entries and about maxBytes() of undo data
// (Command::memoryBytes). When a push exceeds either, the OLDEST entries are dropped — they can no
// longer be undone, the document is never touched — and trimmedCount() tells how many, so the UI
// can say "history trimmed". Defaults: 5,000 entries, 512 MiB.

#include "model/command.h"

#include <memory>
#include <string>
#include <vector>

namespace fenestra {

class UndoStack;

/// Groups the commands of one gesture. Each add() executes its command at once (so later ones
/// see its effect); commit() pushes them as one undo step. Destroyed without commit — an
/// exception in the middle of a gesture, say — it undoes everything it executed, in reverse.
class Transaction {
public:
    Transaction(UndoStack& stack, std::string label);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;

    /// Executes `command`; throws what it throws (the transaction is then still rolled back on
    /// destruction unless the caller catches and continues).
    void add(std::unique_ptr<Command> command);
    Document& document();
    bool empty() const { return m_composite->empty(); }
    /// Pushes the executed commands as one step (nothing if none). Idempotent.
    void commit();

private:
    UndoStack& m_stack;
    std::unique_ptr<CompositeCommand> m_composite;
    bool m_done = false;
};

class UndoStack {
public:
    explicit UndoStack(Document& doc) : m_doc(doc) {}

    /// Executes `command` and pushes it. If execute throws, nothing is pushed and the error propagates.
    void push(std::unique_ptr<Command> command);
    /// Pushes a command that has already been executed (used by Transaction).
    void pushExecuted(std::unique_ptr<Command> command);

    bool canUndo() const { return m_applied > 0; }
    bool canRedo() const { return m_applied < m_commands.size(); }
    /// Throws InvalidStateError when there is nothing to undo / redo.
    void undo();
    void redo();
    /// Undoes or redoes until `applied` commands are applied (click in a history list).
    void jumpTo(std::size_t applied);

    std::size_t size() const { return m_commands.size(); }
    std::size_t appliedCount() const { return m_applied; }
    std::string label(std::size_t index) const { return m_commands[index]->label(); }
    std::string undoLabel() const { return canUndo() ? m_commands[m_applied - 1]->label() : std::string(); }
    std::string redoLabel() const { return canRedo() ? m_commands[m_applied]->label() : std::string(); }

    /// The document is unmodified when the applied position equals the one at the last save.
    bool isClean() const { return m_cleanIndex == static_cast<long long>(m_applied); }
    void markClean() { m_cleanIndex = static_cast<long long>(m_applied); }
    void clear();

    void setLimits(std::size_t maxCommands, std::size_t maxBytes);
    std::size_t maxCommands() const { return m_maxCommands; }
    std::size_t maxBytes() const { return m_maxBytes; }
    std::size_t memoryBytes() const;
    std::size_t trimmedCount() const { return m_trimmed; }

    Document& document() { return m_doc; }

private:
    void enforceLimits();

    Document& m_doc;
    std::vector<std::unique_ptr<Command>> m_commands;
    std::size_t m_applied = 0;
    long long m_cleanIndex = 0;  // -1 when the saved state was dropped from history
    std::size_t m_maxCommands = 5000;
    std::size_t m_maxBytes = std::size_t(512) << 20;
    std::size_t m_trimmed = 0;
};

}  // namespace fenestra
