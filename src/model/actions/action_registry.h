#pragma once
// User actions: what a user can ask for, by id, with parameters — separate from the commands that
// change the document. One registry feeds the studio's menus, key bindings and command palette,
// `fenestra-cli run` scripts and the GUI tests (after f3d's string commands).
//
// Arguments: positional words and key=value pairs, as in a script line
//   split 0/1 dir=v at=512
// Shapes are named by path ("0/2/1", see Document::nodeAtPath); where an action takes shapes and
// none is given, it uses the selection. Relative file paths resolve against ActionArgs::baseDir.

#include "model/operation_log.h"
#include "model/session.h"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fenestra {

class ActionArgs {
public:
    std::vector<std::string> positional;
    std::map<std::string, std::string> named;
    std::string baseDir;  // for relative paths; empty = current directory

    bool has(const std::string& key) const { return named.count(key) != 0; }
    /// Throw InvalidArgumentError naming the key when it is missing or malformed.
    std::string string(const std::string& key) const;
    double number(const std::string& key) const;
    int integer(const std::string& key) const;
    std::string stringOr(const std::string& key, const std::string& fallback) const;
    double numberOr(const std::string& key, double fallback) const;
    int integerOr(const std::string& key, int fallback) const;
    /// Comma-separated numbers ("0.25,0.5").
    std::vector<double> numbers(const std::string& key) const;
    SplitDirection direction(const std::string& key = "dir") const;
    /// Positional word `index`, or InvalidArgumentError("<what> missing").
    const std::string& word(std::size_t index, const std::string& what) const;
    /// A path made absolute against baseDir.
    std::string filePath(const std::string& raw) const;

    /// Shapes named by the positional words from `first` on; the selection if there are none.
    /// Throws InvalidStateError if that is empty too.
    std::vector<NodeId> shapesOrSelection(const Session& s, std::size_t first = 0) const;
};

struct Action {
    std::string id;        // "split", "autosplit", "undo" …
    std::string label;     // menu text
    std::string syntax;    // "split [SHAPE] dir=h|v (at=POS | rel=T[,T…])"
    std::string help;      // one sentence
    std::string shortcut;  // "Ctrl+Z", empty if none
    OpCategory category = OpCategory::None;
    /// Whether the action applies to the session as it is (greys out menu entries); null = always.
    std::function<bool(const Session&)> enabled;
    std::function<void(Session&, const ActionArgs&)> run;
};

class ActionRegistry {
public:
    /// Throws InvalidArgumentError for a duplicate id.
    void add(Action action);
    const Action* find(const std::string& id) const;
    const std::vector<Action>& all() const { return m_actions; }

    /// Runs an action, then counts it in the document's operation log at `now` (seconds; defaults
    /// to the monotonic clock). Throws InvalidArgumentError for an unknown id, InvalidStateError when
    /// the action is not enabled, and whatever the action throws (the document is then unchanged:
    /// every action is one gesture, one transaction).
    void run(Session& session, const std::string& id, const ActionArgs& args, std::optional<double> now = std::nullopt) const;

private:
    std::vector<Action> m_actions;
};

/// Actions that need only the model: selection, manual splits, groups, attributes, polygons,
/// undo/redo, project save/open. (Image and algorithm actions are in algo/algo_actions.h.)
void registerModelActions(ActionRegistry& registry);

}  // namespace fenestra
