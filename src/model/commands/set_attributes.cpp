#include "model/commands/set_attributes.h"

#include "model/error.h"

#include <cmath>

namespace fenestra {

SetAttributes::SetAttributes(NodeId node, Attributes attributes) : m_node(node), m_new(std::move(attributes)) {}

void SetAttributes::execute(Document& doc) {
    if (m_new.depth && !std::isfinite(*m_new.depth)) throw InvalidArgumentError("depth must be a finite number");
    Shape& s = doc.tree().edit(m_node);
    m_old = s.attributes;
    s.attributes = m_new;
}

void SetAttributes::undo(Document& doc) { doc.tree().edit(m_node).attributes = m_old; }

}  // namespace fenestra
