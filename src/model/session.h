#pragma once
// An editing session: the open document with its undo stack, the selection, the active
// sync-group and the project path. The studio holds one, `fenestra-cli run` holds one; actions
// (actions/action_registry.h) operate on it.

#include "model/editing.h"
#include "model/selection.h"
#include "model/undo_stack.h"

#include <memory>
#include <string>

namespace fenestra {

class Session {
public:
    Session();

    Document& document() { return *m_document; }
    const Document& document() const { return *m_document; }
    UndoStack& undoStack() { return *m_undo; }
    const UndoStack& undoStack() const { return *m_undo; }

    /// Replaces the document (open project, new); clears history and selection.
    void replaceDocument(std::unique_ptr<Document> doc, std::string projectPath);

    const Selection& selection() const { return m_selection; }
    void setSelection(Selection s);
    /// Removes selected ids that no longer exist (call after undo/redo).
    void pruneSelection();

    GroupId activeSyncGroup() const { return m_activeSync; }
    /// Throws InvalidArgumentError if `id` is not a sync-group; kNoGroup deactivates.
    void setActiveSyncGroup(GroupId id);
    SyncScope syncScope() const;

    const std::string& projectPath() const { return m_projectPath; }
    void setProjectPath(std::string p) { m_projectPath = std::move(p); }
    bool modified() const { return !m_undo->isClean(); }

    /// Repeated-click state of cluster-id selection: the same shape clicked again climbs a level.
    int nextClusterLevel(NodeId clicked);

private:
    std::unique_ptr<Document> m_document;
    std::unique_ptr<UndoStack> m_undo;
    Selection m_selection;
    GroupId m_activeSync = kNoGroup;
    std::string m_projectPath;
    NodeId m_lastClusterClick = kNoNode;
    int m_clusterLevel = 0;
};

}  // namespace fenestra
