#include "model/session.h"

#include "model/error.h"

namespace fenestra {

Session::Session() : m_document(std::make_unique<Document>()), m_undo(std::make_unique<UndoStack>(*m_document)) {}

void Session::replaceDocument(std::unique_ptr<Document> doc, std::string projectPath) {
    // The stack refers to the document, so it goes first.
    m_undo.reset();
    m_document = std::move(doc);
    m_undo = std::make_unique<UndoStack>(*m_document);
    m_selection.clear();
    m_activeSync = kNoGroup;
    m_projectPath = std::move(projectPath);
    m_lastClusterClick = kNoNode;
}

void Session::setSelection(Selection s) { m_selection = fenestra::pruneSelection(*m_document, s); }

void Session::pruneSelection() {
    m_selection = fenestra::pruneSelection(*m_document, m_selection);
    if (m_activeSync != kNoGroup && !m_document->findGroup(m_activeSync)) m_activeSync = kNoGroup;
}

void Session::setActiveSyncGroup(GroupId id) {
    if (id != kNoGroup && !m_document->group(id).sync)
        throw InvalidArgumentError("'" + m_document->group(id).name + "' is not a sync-group");
    m_activeSync = id;
}

SyncScope Session::syncScope() const {
    if (m_activeSync != kNoGroup && m_document->findGroup(m_activeSync)) return {m_activeSync};
    return {};
}

int Session::nextClusterLevel(NodeId clicked) {
    if (clicked == m_lastClusterClick) {
        const int maxLevel = clusterSelectMaxLevel(*m_document, clicked);
        m_clusterLevel = m_clusterLevel >= maxLevel ? maxLevel : m_clusterLevel + 1;
    } else {
        m_lastClusterClick = clicked;
        m_clusterLevel = 0;
    }
    return m_clusterLevel;
}

}  // namespace fenestra
