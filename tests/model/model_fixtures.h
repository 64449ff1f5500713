#pragma once
// Small helpers shared by the model tests.

#include "model/editing.h"
#include "model/session.h"

namespace fenestra::test {

/// A session with one 1000×800 façade (no image file needed by the model).
inline Session sessionWithFacade(int w = 1000, int h = 800) {
    Session s;
    Facade f;
    f.name = "test";
    f.imagePath = "/nonexistent/test.png";
    f.imageWidth = w;
    f.imageHeight = h;
    addFacade(s.undoStack(), f);
    s.undoStack().clear();
    s.undoStack().markClean();
    return s;
}

inline NodeId root(const Session& s) { return s.document().facades().at(0).root; }
inline NodeId child(const Session& s, NodeId n, int i) { return s.document().tree().shape(n).children.at(static_cast<std::size_t>(i)); }

}  // namespace fenestra::test
