#include "model/undo_stack.h"

#include "model/error.h"

namespace fenestra {

// ---- CompositeCommand ------------------------------------------------------------------------

void CompositeCommand::execute(Document& doc) {
    std::size_t done = 0;
    try {
        for (; done < m_parts.size(); ++done) m_parts[done]->execute(doc);
    } catch (...) {
        while (done > 0) m_parts[--done]->undo(doc);
        throw;
    }
}

void CompositeCommand::undo(Document& doc) {
    for (auto it = m_parts.rbegin(); it != m_parts.rend(); ++it) (*it)->undo(doc);
}

void CompositeCommand::redo(Document& doc) {
    for (auto& p : m_parts) p->redo(doc);
}

std::size_t CompositeCommand::memoryBytes() const {
    std::size_t bytes = sizeof(*this) + m_label.capacity();
    for (const auto& p : m_parts) bytes += p->memoryBytes();
    return bytes;
}

// ---- Transaction -----------------------------------------------------------------------------

Transaction::Transaction(UndoStack& stack, std::string label)
    : m_stack(stack), m_composite(std::make_unique<CompositeCommand>(std::move(label))) {}

Transaction::~Transaction() {
    if (!m_done) {
        m_composite->undo(m_stack.document());
        m_stack.document().touch();
    }
}

Document& Transaction::document() { return m_stack.document(); }

void Transaction::add(std::unique_ptr<Command> command) {
    if (m_done) throw InvalidStateError("transaction already committed");
    command->execute(m_stack.document());
    m_composite->add(std::move(command));
}

void Transaction::commit() {
    if (m_done) return;
    m_done = true;
    if (!m_composite->empty()) m_stack.pushExecuted(std::move(m_composite));
}

// ---- UndoStack -------------------------------------------------------------------------------

void UndoStack::push(std::unique_ptr<Command> command) {
    command->execute(m_doc);
    pushExecuted(std::move(command));
}

void UndoStack::pushExecuted(std::unique_ptr<Command> command) {
    // A new edit discards the redo branch; if the saved state was on it, nothing is clean any more.
    m_commands.resize(m_applied);
    if (m_cleanIndex > static_cast<long long>(m_applied)) m_cleanIndex = -1;
    m_commands.push_back(std::move(command));
    ++m_applied;
    m_doc.touch();
    enforceLimits();
}

void UndoStack::undo() {
    if (!canUndo()) throw InvalidStateError("nothing to undo");
    m_commands[--m_applied]->undo(m_doc);
    m_doc.touch();
}

void UndoStack::redo() {
    if (!canRedo()) throw InvalidStateError("nothing to redo");
    m_commands[m_applied++]->redo(m_doc);
    m_doc.touch();
}

void UndoStack::jumpTo(std::size_t applied) {
    if (applied > m_commands.size()) throw InvalidArgumentError("history has only " + std::to_string(m_commands.size()) + " entries");
    while (m_applied > applied) undo();
    while (m_applied < applied) redo();
}

void UndoStack::clear() {
    m_commands.clear();
    m_applied = 0;
    m_cleanIndex = 0;
    m_trimmed = 0;
}

void UndoStack::setLimits(std::size_t maxCommands, std::size_t maxBytes) {
    m_maxCommands = maxCommands < 1 ? 1 : maxCommands;
    m_maxBytes = maxBytes;
    enforceLimits();
}

std::size_t UndoStack::memoryBytes() const {
    std::size_t bytes = 0;
    for (const auto& c : m_commands) bytes += c->memoryBytes();
    return bytes;
}

void UndoStack::enforceLimits() {
    // Drop from the oldest end; never the newest entry, so the last gesture can always be undone.
    std::size_t bytes = memoryBytes();
    std::size_t drop = 0;
    while (drop < m_applied && m_commands.size() - drop > 1 &&
           (m_commands.size() - drop > m_maxCommands || bytes > m_maxBytes)) {
        bytes -= m_commands[drop]->memoryBytes();
        ++drop;
    }
    if (drop == 0) return;
    m_commands.erase(m_commands.begin(), m_commands.begin() + static_cast<long>(drop));
    // Only applied entries are dropped (drop < m_applied), so the redo branch stays intact.
    m_applied -= drop;
    m_cleanIndex = m_cleanIndex < static_cast<long long>(drop) ? -1 : m_cleanIndex - static_cast<long long>(drop);
    m_trimmed += drop;
}

}  // namespace fenestra
