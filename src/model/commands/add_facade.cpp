#include "model/commands/add_facade.h"

#include "model/error.h"

namespace fenestra {

void AddFacade::execute(Document& doc) {
    if (m_facade.imageWidth <= 0 || m_facade.imageHeight <= 0)
        throw InvalidArgumentError("façade '" + m_facade.name + "' needs a positive image size");
    if (m_facade.root == kNoNode) m_facade.root = doc.tree().allocateId();
    Shape root;
    root.id = m_facade.root;
    root.rect = Rect{0.0, 0.0, static_cast<double>(m_facade.imageWidth), static_cast<double>(m_facade.imageHeight)};
    doc.tree().insert(std::move(root), 0);
    doc.facades().push_back(m_facade);
}

void AddFacade::undo(Document& doc) {
    doc.facades().pop_back();
    doc.tree().extractSubtree(m_facade.root);
}

}  // namespace fenestra
