#pragma once
// Adds a façade (an image and the root shape covering it) to the document.

#include "model/command.h"

namespace fenestra {

class AddFacade : public Command {
public:
    /// execute() throws InvalidArgumentError for a non-positive image size.
    explicit AddFacade(Facade facade) : m_facade(std::move(facade)) {}
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return "Add façade " + m_facade.name; }
    NodeId root() const { return m_facade.root; }

private:
    Facade m_facade;
};

}  // namespace fenestra
