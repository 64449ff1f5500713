#pragma once
// Replaces the attributes of one shape (depth, material, colour, class, key/values).

#include "model/command.h"

namespace fenestra {

class SetAttributes : public Command {
public:
    /// execute() throws InvalidArgumentError for an unknown shape or a non-finite depth.
    SetAttributes(NodeId node, Attributes attributes);
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Set attributes"; }

private:
    NodeId m_node;
    Attributes m_new;
    Attributes m_old;
};

}  // namespace fenestra
