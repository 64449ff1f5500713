#include "model/actions/action_registry.h"

#include "model/error.h"

#include <charconv>
#include <cmath>
#include <filesystem>

namespace fenestra {

std::string ActionArgs::string(const std::string& key) const {
    auto it = named.find(key);
    if (it == named.end()) throw InvalidArgumentError("missing argument " + key + "=…");
    return it->second;
}

double ActionArgs::number(const std::string& key) const {
    const std::string v = string(key);
    double d = 0.0;
    auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
    if (ec != std::errc() || ptr != v.data() + v.size() || !std::isfinite(d))
        throw InvalidArgumentError(key + "=" + v + " is not a number");
    return d;
}

int ActionArgs::integer(const std::string& key) const {
    const std::string v = string(key);
    int i = 0;
    auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), i);
    if (ec != std::errc() || ptr != v.data() + v.size()) throw InvalidArgumentError(key + "=" + v + " is not a whole number");
    return i;
}

std::string ActionArgs::stringOr(const std::string& key, const std::string& fallback) const { return has(key) ? string(key) : fallback; }
double ActionArgs::numberOr(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }
int ActionArgs::integerOr(const std::string& key, int fallback) const { return has(key) ? integer(key) : fallback; }

std::vector<double> ActionArgs::numbers(const std::string& key) const {
    const std::string v = string(key);
    std::vector<double> out;
    std::size_t pos = 0;
    while (pos <= v.size()) {
        const std::size_t comma = std::min(v.find(',', pos), v.size());
        double d = 0.0;
        auto [ptr, ec] = std::from_chars(v.data() + pos, v.data() + comma, d);
        if (ec != std::errc() || ptr != v.data() + comma || !std::isfinite(d))
            throw InvalidArgumentError(key + "=" + v + " is not a comma-separated list of numbers");
        out.push_back(d);
        pos = comma + 1;
    }
    return out;
}

SplitDirection ActionArgs::direction(const std::string& key) const {
    const std::string v = string(key);
    if (v == "h" || v == "horizontal") return SplitDirection::Horizontal;
    if (v == "v" || v == "vertical") return SplitDirection::Vertical;
    throw InvalidArgumentError(key + "=" + v + ": expected h or v");
}

const std::string& ActionArgs::word(std::size_t index, const std::string& what) const {
    if (index >= positional.size()) throw InvalidArgumentError(what + " missing");
    return positional[index];
}

std::string ActionArgs::filePath(const std::string& raw) const {
    std::filesystem::path p(raw);
    if (p.is_relative() && !baseDir.empty()) p = std::filesystem::path(baseDir) / p;
    return p.lexically_normal().string();
}

std::vector<NodeId> ActionArgs::shapesOrSelection(const Session& s, std::size_t first) const {
    std::vector<NodeId> out;
    for (std::size_t i = first; i < positional.size(); ++i) out.push_back(s.document().nodeAtPath(positional[i]));
    if (out.empty()) out = s.selection();
    if (out.empty()) throw InvalidStateError("no shape given and nothing selected");
    return out;
}

void ActionRegistry::add(Action action) {
    if (find(action.id)) throw InvalidArgumentError("action '" + action.id + "' is registered twice");
    m_actions.push_back(std::move(action));
}

const Action* ActionRegistry::find(const std::string& id) const {
    for (const Action& a : m_actions)
        if (a.id == id) return &a;
    return nullptr;
}

void ActionRegistry::run(Session& session, const std::string& id, const ActionArgs& args, std::optional<double> now) const {
    const Action* a = find(id);
    if (!a) throw InvalidArgumentError("unknown action '" + id + "'");
    if (a->enabled && !a->enabled(session)) throw InvalidStateError("'" + id + "' does not apply now (" + a->help + ")");
    a->run(session, args);
    session.pruneSelection();
    session.document().log().record(a->category, now ? *now : OperationLog::monotonicSeconds());
}

}  // namespace fenestra
