#pragma once
// The project the kill tests save (issue 15): one 480×360 façade split into 100 rows × 100 columns
// (10 101 shapes, every leaf a window with an extra attribute) — several MB of JSON, so writing it
// takes tens of milliseconds and a SIGKILL can land inside the write.

#include "model/editing.h"
#include "model/project_file.h"
#include "model/session.h"

#include <string>
#include <vector>

namespace fenestra::test {

inline void writeBigProject(const std::string& path, const std::string& imagePath) {
    Session s;
    Facade f;
    f.name = "big";
    f.imagePath = imagePath;
    f.imageWidth = 480;
    f.imageHeight = 360;
    const NodeId root = addFacade(s.undoStack(), f);
    std::vector<double> rel;
    for (int i = 1; i < 100; ++i) rel.push_back(i / 100.0);
    splitRelative(s.undoStack(), {root}, SplitDirection::Horizontal, rel, "rows");
    splitRelative(s.undoStack(), s.document().tree().shape(root).children, SplitDirection::Vertical, rel, "columns");
    AttributeEdit e;
    e.semantic = SemanticClass::Window;
    e.extraSet = {{"note", "kill test"}};
    setAttributes(s.undoStack(), s.document().tree().leaves(root), e);
    saveProject(s.document(), path);
}

}  // namespace fenestra::test
