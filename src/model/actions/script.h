#pragma once
// Action scripts (docs/scripting.md): one action per line,
//   # comment
//   open-image "facade photo.png"
//   autosplit 0 dir=h k=3
// Words are separated by spaces; double quotes group a word; key=value words are named
// arguments. Lines are run through the ActionRegistry in order.

#include "model/actions/action_registry.h"

#include <string>
#include <vector>

namespace fenestra {

struct ScriptLine {
    int number = 0;  // 1-based line in the file
    std::string action;
    ActionArgs args;
};

/// Throws ParseError naming `path`, the line and the column (unterminated quote, say).
std::vector<ScriptLine> parseScript(const std::string& text, const std::string& path, const std::string& baseDir);

/// Runs the lines; stops at the first failing line and throws its error, prefixed with
/// "<path>: line N: " so the user knows where. Lines before it stay applied (each is one undo step).
/// `onLine` (may be null) is called after each line, e.g. to print progress.
void runScript(const ActionRegistry& registry, Session& session, const std::vector<ScriptLine>& lines, const std::string& path,
               const std::function<void(const ScriptLine&)>& onLine = nullptr);

}  // namespace fenestra
