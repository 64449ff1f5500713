#include "algo/photo/modeling_effort.h"

#include "algo/algo_actions.h"
#include "model/editing.h"
#include "model/error.h"
#include "model/selection.h"
#include "model/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

namespace fenestra {
namespace {

// A line closer than this to where it should be is good enough: a person does not re-click for
// two pixels, and the IoU threshold absorbs it.
constexpr double kTolerance = 2.0;
constexpr double kMatchIou = 0.8;
// Floors whose window sides agree within this fraction of a window width are synchronized.
// cb-manual draws a group's columns by hand and moves the lines of the floors that are off (on CMP
// 1-60 half a window width syncs best: 1.50x manual against 1.45x at 15 %); in cb-interactive a
// floor left out gets its own automatic column split, which finds that floor's edges, so only
// floors that truly repeat are synced (on 1-60: 3166 split+selection ops at 15 %, 3264 at half).
constexpr double kSyncToleranceByHand = 0.5;
constexpr double kSyncToleranceAuto = 0.15;
// A line within this fraction of a window's extent from its edge is that edge, misplaced (one
// move-line fixes it if the IoU needs it), not a line through the window.
constexpr double kInset = 0.2;

double iou(const Rect& a, const PixelRect& b) {
    const double ix = std::max(0.0, std::min(a.right(), double(b.x + b.w)) - std::max(a.x, double(b.x)));
    const double iy = std::max(0.0, std::min(a.bottom(), double(b.y + b.h)) - std::max(a.y, double(b.y)));
    const double inter = ix * iy;
    const double uni = a.w * a.h + double(b.w) * b.h - inter;
    return uni > 0 ? inter / uni : 0.0;
}

std::string num(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

/// Windows grouped into floors (rows) by vertical overlap, as a person reads a façade.
struct Row {
    double top = 0, bottom = 0;
    std::vector<std::size_t> windows;
};

std::vector<Row> rowsOf(const std::vector<PixelRect>& windows) {
    std::vector<std::size_t> order(windows.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return windows[a].y + windows[a].h * 0.5 < windows[b].y + windows[b].h * 0.5;
    });
    std::vector<Row> rows;
    for (std::size_t i : order) {
        const PixelRect& w = windows[i];
        if (!rows.empty()) {
            Row& r = rows.back();
            const double overlap = std::min(r.bottom, double(w.y + w.h)) - std::max(r.top, double(w.y));
            if (overlap >= 0.5 * std::min<double>(w.h, r.bottom - r.top)) {
                r.top = std::min(r.top, double(w.y));
                r.bottom = std::max(r.bottom, double(w.y + w.h));
                r.windows.push_back(i);
                continue;
            }
        }
        rows.push_back({double(w.y), double(w.y + w.h), {i}});
    }
    for (Row& r : rows)
        std::sort(r.windows.begin(), r.windows.end(), [&](std::size_t a, std::size_t b) { return windows[a].x < windows[b].x; });
    return rows;
}

class Expert {
public:
    Expert(const std::string& imagePath, const EffortTruth& truth, EffortMode mode, int budget)
        : m_registry(makeStandardActions()), m_truth(truth), m_mode(mode), m_budget(budget), m_rows(rowsOf(truth.windows)) {
        for (std::size_t r = 0; r < m_rows.size(); ++r)
            for (std::size_t w : m_rows[r].windows) m_rowOf[w] = r;
        ActionArgs a;
        a.positional = {imagePath};
        m_registry.run(m_session, "open-image", a);
        m_script.push_back("open-image \"" + imagePath + "\"");
        const Facade& f = m_session.document().facades().at(0);
        if (f.imageWidth != truth.width || f.imageHeight != truth.height)
            throw InvalidArgumentError(imagePath + ": image is " + std::to_string(f.imageWidth) + "x" + std::to_string(f.imageHeight) +
                                       " but the truth label map is " + std::to_string(truth.width) + "x" + std::to_string(truth.height));
    }

    void model() {
        // Every mode first cuts off the ground floor when there is one: the benchmark is about the
        // floors above it, and the automatic split should not see the shop fronts.
        m_upper = root();
        if (m_truth.groundFloorTop < m_truth.height - kTolerance && !m_truth.windows.empty()) {
            if (split(root(), SplitDirection::Horizontal, m_truth.groundFloorTop)) m_upper = leafAt(m_truth.width * 0.5, m_truth.groundFloorTop * 0.5);
        }
        if (m_mode == EffortMode::CbManual) syncFloors();
        if (m_mode == EffortMode::CbInteractive) autoFloors();
        correct();
    }

    EffortResult result(double ms) const {
        EffortResult r;
        r.mode = m_mode;
        const OperationLog& log = m_session.document().log();
        r.splitOps = log.splitOps;
        r.selectionOps = log.selectionOps;
        r.attributeOps = log.attributeOps;
        r.undoOps = log.undoOps;
        r.shapes = static_cast<int>(m_session.document().tree().size());
        r.windows = static_cast<int>(m_truth.windows.size());
        const Evaluation e = evaluate();
        r.windowsMatched = e.matched;
        r.windowIou = e.iou.empty() ? 0.0 : std::accumulate(e.iou.begin(), e.iou.end(), 0.0) / double(e.iou.size());
        r.done = e.matched == r.windows;
        r.ms = ms;
        r.script = m_script;
        return r;
    }

private:
    const ShapeTree& tree() const { return m_session.document().tree(); }
    NodeId root() const { return m_session.document().facades().at(0).root; }
    NodeId leafAt(double x, double y) const { return tree().deepestAt(root(), {x, y}); }
    const Rect& rectOf(NodeId n) const { return tree().shape(n).rect; }
    int ops() const { return m_session.document().log().splitOps + m_session.document().log().selectionOps; }
    bool overBudget() const { return ops() >= m_budget; }

    /// One user gesture through the registry; false when the tool refuses it (a person sees the
    /// message and does something else; a refused action is not counted).
    bool act(const std::string& id, std::vector<std::string> positional, std::map<std::string, std::string> named = {}) {
        if (overBudget()) return false;
        ActionArgs a;
        a.positional = std::move(positional);
        a.named = std::move(named);
        try {
            m_registry.run(m_session, id, a);
            std::string line = id;
            for (const auto& w : a.positional) line += " " + (w.find(' ') == std::string::npos ? w : "\"" + w + "\"");
            for (const auto& [k, v] : a.named) line += " " + k + "=" + v;
            m_script.push_back(std::move(line));
            return true;
        } catch (const InvalidArgumentError&) {
            return false;
        } catch (const InvalidStateError&) {
            return false;
        }
    }
    std::string path(NodeId n) const { return m_session.document().pathOf(n); }
    bool split(NodeId n, SplitDirection d, double at) {
        return act("split", {path(n)}, {{"dir", toString(d)}, {"at", num(at)}});
    }
    bool clickToggle(NodeId n) {
        const Rect& r = rectOf(n);
        return act("click", {}, {{"x", num(r.x + r.w * 0.5)}, {"y", num(r.y + r.h * 0.5)}, {"mode", "toggle"}});
    }

    PixelRect window(std::size_t i) const { return m_truth.windows[i]; }

    /// Cuts a floor strip around row `r` out of whatever leaf holds it (two clicks at most).
    void cutFloor(const Row& r) {
        const double cx = window(r.windows.front()).x + window(r.windows.front()).w * 0.5;
        const double cy = (r.top + r.bottom) * 0.5;
        for (int step = 0; step < 2; ++step) {
            const NodeId leaf = leafAt(cx, cy);
            const Rect& R = rectOf(leaf);
            if (R.y < r.top - kTolerance)
                split(leaf, SplitDirection::Horizontal, r.top);
            else if (R.bottom() > r.bottom + kTolerance)
                split(leaf, SplitDirection::Horizontal, r.bottom);
        }
    }

    NodeId floorLeaf(const Row& r) const {
        const PixelRect w = window(r.windows.front());
        return leafAt(w.x + w.w * 0.5, (r.top + r.bottom) * 0.5);
    }

    /// Whether two floors have the same window columns (a person syncs only floors that repeat):
    /// as many windows, each side within a fraction of the window width (kSyncToleranceByHand /
    /// kSyncToleranceAuto, at least the tolerance). A synchronized line lands at one place for all of them; a floor whose window
    /// is off by more than the IoU allows gets its own move-line later (sync off: the move keeps
    /// the topology, so the sync-group stays).
    bool sameLayout(const Row& a, const Row& b) const {
        if (a.windows.size() != b.windows.size()) return false;
        const double syncTolerance = m_mode == EffortMode::CbInteractive ? kSyncToleranceAuto : kSyncToleranceByHand;
        for (std::size_t k = 0; k < a.windows.size(); ++k) {
            const PixelRect u = window(a.windows[k]), v = window(b.windows[k]);
            const double tol = std::max(kTolerance, syncTolerance * std::max(u.w, v.w));
            if (std::abs(u.x - v.x) > tol || std::abs(u.x + u.w - v.x - v.w) > tol) return false;
        }
        return true;
    }

    /// A line a person wants: a window edge (or a floor's top or bottom); a line within `near` of
    /// it is that line, slightly misplaced (one move-line fixes it if the IoU needs it).
    struct Edge {
        double at = 0, near = 0;
    };

    std::vector<Edge> floorEdges() const {
        std::vector<Edge> out;
        for (const Row& r : m_rows)
            for (double at : {r.top, r.bottom}) out.push_back({at, kInset * (r.bottom - r.top)});
        return out;
    }

    /// The window sides of the floors `rows` (one sync-group): per column the median side.
    std::vector<Edge> columnEdges(const std::vector<std::size_t>& rows) const {
        std::vector<Edge> out;
        const std::size_t n = m_rows[rows.front()].windows.size();
        auto median = [](std::vector<double> v) {
            std::sort(v.begin(), v.end());
            return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
        };
        for (std::size_t k = 0; k < n; ++k) {
            std::vector<double> left, right, width;
            for (std::size_t r : rows) {
                const PixelRect w = window(m_rows[r].windows[k]);
                left.push_back(w.x), right.push_back(w.x + w.w), width.push_back(w.w);
            }
            const double near = kInset * median(width);
            out.push_back({median(left), near});
            out.push_back({median(right), near});
        }
        return out;
    }

    GroupId activeSync() const { return m_session.syncScope().syncGroup; }
    /// The sync-group whose member holds `n` (kNoGroup if none).
    GroupId syncGroupOf(NodeId n) const {
        const std::vector<GroupId> g = m_session.document().syncGroupsAbove(n);
        return g.empty() ? kNoGroup : g.front();
    }
    /// Picks the sync-group edits act on (the studio's sync-group list; not a counted operation).
    void activate(GroupId g) {
        if (activeSync() == g) return;
        act("sync-activate", {g == kNoGroup ? std::string("none") : m_session.document().group(g).name});
    }

    /// Whether a line at `at` in `n` (direction `d`) would cut a window other than `except` in `n`
    /// or, edited under sync-group `g`, in any corresponding shape.
    bool crossesWindowIn(NodeId n, SplitDirection d, double at, std::size_t except, GroupId g, double inset = 0.0) const {
        const Rect& r = rectOf(n);
        const double t = (at - r.start(d)) / r.extent(d);
        for (NodeId c : g == kNoGroup ? std::vector<NodeId>{n} : correspondingShapes(m_session.document(), n, SyncScope{g})) {
            const Rect& cr = rectOf(c);
            if (crossesWindow(cr, d, cr.start(d) + t * cr.extent(d), except, inset)) return true;
        }
        return false;
    }

    /// What the windows would look like after `edit` — applied to the undo stack directly and
    /// undone at once, so neither the operation log nor the script sees it. This is the person
    /// looking at where a synchronized line would land in every floor before committing to it;
    /// nullopt when the tool would refuse the edit.
    struct Outcome {
        int matched = 0;
        double iou = 0.0;
        bool better(const Outcome& o) const { return matched != o.matched ? matched > o.matched : iou > o.iou + 1e-9; }
        /// No window fewer matched and more IoU in all.
        bool beats(const Outcome& o) const { return matched >= o.matched && iou > o.iou + 1e-6; }
    };
    Outcome outcome() const {
        const Evaluation e = evaluate();
        return {e.matched, std::accumulate(e.iou.begin(), e.iou.end(), 0.0)};
    }
    template <class Edit>
    std::optional<Outcome> foresee(Edit&& edit) {
        UndoStack& stack = m_session.undoStack();
        try {
            edit(stack);
        } catch (const Error&) {
            return std::nullopt;
        }
        const Outcome o = outcome();
        stack.undo();
        return o;
    }

    /// The better of editing `n` synchronized over its sync-group or alone (ties: synchronized, one
    /// edit for every floor): the outcome and the group to activate; nullopt when the tool refuses
    /// both. `allowed(g)` rules a scope out beforehand.
    template <class Edit, class Allowed>
    std::optional<std::pair<Outcome, GroupId>> bestScope(NodeId n, Edit&& edit, Allowed&& allowed) {
        std::vector<GroupId> options;
        if (const GroupId g = syncGroupOf(n); g != kNoGroup) options.push_back(g);
        options.push_back(kNoGroup);
        std::optional<std::pair<Outcome, GroupId>> best;
        for (GroupId g : options) {
            if (!allowed(g)) continue;
            const auto o = foresee([&](UndoStack& s) { edit(s, SyncScope{g}); });
            if (o && (!best || o->better(best->first))) best = std::make_pair(*o, g);
        }
        return best;
    }

    /// Moves line `index` of `n` to `at`, synchronized or alone (bestScope). False when neither is
    /// possible without cutting another window. `mustBeat`: only when the result is better than
    /// that; `inset`: a line this close to another window's edge (fraction of its extent) does
    /// not cut it.
    bool moveLine(NodeId n, int index, SplitDirection d, double at, std::size_t except, std::optional<Outcome> mustBeat = std::nullopt,
                  double inset = 0.0) {
        // Other floors' windows may sit a little off this one's edge: the lookahead judges them.
        const auto best = bestScope(
            n, [&](UndoStack& s, SyncScope scope) { moveSplitLine(s, n, index, at, scope); },
            [&](GroupId g) { return !crossesWindowIn(n, d, at, except, g, g == kNoGroup ? inset : kInset); });
        if (!best || (mustBeat && !best->first.beats(*mustBeat))) return false;
        activate(best->second);
        return act("move-line", {path(n)}, {{"index", std::to_string(index)}, {"at", num(at)}});
    }

    /// Removes line `index` of `n` (its two sides merge; synchronized or alone, bestScope) when
    /// that leaves the windows better than `current`.
    bool removeLine(NodeId n, int index, const Outcome& current) {
        const auto best = bestScope(
            n, [&](UndoStack& s, SyncScope scope) { removeSplitLine(s, n, index, scope); }, [](GroupId) { return true; });
        if (!best || !best->first.beats(current)) return false;
        activate(best->second);
        return act("remove-line", {path(n)}, {{"index", std::to_string(index)}});
    }

    /// Splits leaf `n` at `at`: synchronized over its sync-group unless splitting it alone leaves
    /// the windows better (which releases the group: the members no longer share a topology).
    /// `mayCross`: the line may cut other windows of `n` (the last resort of fix()).
    bool splitLeaf(NodeId n, SplitDirection d, double at, std::size_t except, bool mayCross) {
        GroupId chosen = kNoGroup;
        if (const GroupId g = syncGroupOf(n); g != kNoGroup && (mayCross || !crossesWindowIn(n, d, at, except, g, kInset)))
            if (const auto best = bestScope(
                    n, [&](UndoStack& s, SyncScope scope) { splitAt(s, n, d, at, scope); }, [](GroupId) { return true; }))
                chosen = best->second;
        activate(chosen);
        return split(n, d, at);
    }

    /// The leaf under `n` at coordinate `at` along `d` (the middle of `n` across).
    NodeId leafAcross(NodeId n, SplitDirection d, double at) const {
        const Rect& r = rectOf(n);
        return d == SplitDirection::Horizontal ? tree().deepestAt(n, {r.x + r.w * 0.5, at}) : tree().deepestAt(n, {at, r.y + r.h * 0.5});
    }

    /// The automatic lines of `n` (direction `d`) checked against the lines a person wants: a line
    /// near none of `edges` that cuts through a window is moved to the nearest wanted line not yet
    /// drawn between its neighbours, or removed when there is none; then the wanted lines still
    /// missing are split. Edits act under sync-group `g` (kNoGroup: `n` alone).
    void repairLines(NodeId n, SplitDirection d, const std::vector<Edge>& edges, GroupId g) {
        activate(g);
        const std::size_t none = m_truth.windows.size();
        auto drawn = [&](const Edge& e, const std::vector<double>& lines) {
            return std::any_of(lines.begin(), lines.end(), [&](double l) { return std::abs(l - e.at) <= e.near; });
        };
        for (int guard = 0; guard < 4 * static_cast<int>(edges.size()) + 8; ++guard) {
            const Shape& s = tree().shape(n);
            if (s.children.size() < 2 || s.splitDirection != d) break;
            const std::vector<double> lines = tree().splitPositions(n);
            int bad = -1;
            for (std::size_t i = 0; i < lines.size() && bad < 0; ++i) {
                const bool wanted = std::any_of(edges.begin(), edges.end(), [&](const Edge& e) { return drawn(e, {lines[i]}); });
                if (!wanted && crossesWindowIn(n, d, lines[i], none, g, kInset)) bad = static_cast<int>(i);
            }
            if (bad < 0) break;
            const double lo = bad > 0 ? lines[bad - 1] : s.rect.start(d);
            const double hi = bad + 1 < static_cast<int>(lines.size()) ? lines[bad + 1] : s.rect.start(d) + s.rect.extent(d);
            std::optional<double> target;
            for (const Edge& e : edges)
                if (e.at > lo + kTolerance && e.at < hi - kTolerance && !drawn(e, lines) && !crossesWindowIn(n, d, e.at, none, g, kInset) &&
                    (!target || std::abs(e.at - lines[bad]) < std::abs(*target - lines[bad])))
                    target = e.at;
            const bool ok = target ? act("move-line", {path(n)}, {{"index", std::to_string(bad)}, {"at", num(*target)}})
                                   : act("remove-line", {path(n)}, {{"index", std::to_string(bad)}});
            if (!ok) break;
        }
        for (const Edge& e : edges) {
            const NodeId leaf = leafAcross(n, d, e.at);
            if (leaf == kNoNode) continue;
            const Rect& R = rectOf(leaf);
            const double lo = R.start(d), hi = R.start(d) + R.extent(d);
            if (std::abs(lo - e.at) <= e.near || std::abs(hi - e.at) <= e.near) continue;
            if (e.at > lo + kTolerance && e.at < hi - kTolerance && !crossesWindowIn(leaf, d, e.at, none, g, kInset)) split(leaf, d, e.at);
        }
    }

    /// What making the selection exactly `want` costs and how: a click and Ctrl-clicks, or (after
    /// an automatic split) a cluster-id click at some level plus the Ctrl-clicks that fix it.
    struct SelectPlan {
        std::size_t cost = 0;
        int clusterLevel = -1;  ///< -1: plain click
    };
    SelectPlan planSelection(const std::vector<NodeId>& want) const {
        auto has = [](const std::vector<NodeId>& v, NodeId n) { return std::find(v.begin(), v.end(), n) != v.end(); };
        SelectPlan best{want.size(), -1};
        const Selection& cur = m_session.selection();
        if (want.empty() || (cur.size() == want.size() && std::all_of(want.begin(), want.end(), [&](NodeId n) { return has(cur, n); })))
            return {0, -1};
        if (m_mode != EffortMode::CbInteractive) return best;
        for (int level = 0; level < 3; ++level) {
            Selection cluster;
            try {
                cluster = clusterSelect(m_session.document(), want.front(), level);
            } catch (const Error&) {
                break;
            }
            std::size_t cost = 1;
            for (NodeId n : want) cost += !has(cluster, n);
            for (NodeId n : cluster) cost += !has(want, n);
            if (cost < best.cost) best = {cost, level};
        }
        return best;
    }

    void selectExactly(const std::vector<NodeId>& want) {
        auto has = [](const std::vector<NodeId>& v, NodeId n) { return std::find(v.begin(), v.end(), n) != v.end(); };
        const SelectPlan plan = planSelection(want);
        if (plan.cost == 0) return;
        if (!(plan.clusterLevel >= 0 && act("select-cluster", {path(want.front())}, {{"level", std::to_string(plan.clusterLevel)}})))
            act("select", {path(want.front())});
        const Selection sel = m_session.selection();
        for (NodeId n : want)
            if (!has(sel, n)) clickToggle(n);
        for (NodeId n : sel)
            if (!has(want, n)) clickToggle(n);
    }

    /// The floor strip of each row: the leaf holding it when no other row shares it (kNoNode else).
    std::vector<NodeId> floorStrips() const {
        std::vector<NodeId> out;
        for (const Row& r : m_rows) {
            NodeId n = floorLeaf(r);
            if (n != kNoNode && !tree().shape(n).isLeaf()) n = kNoNode;
            if (n != kNoNode) {
                const Rect& R = rectOf(n);
                for (const Row& o : m_rows)
                    if (&o != &r && (o.top + o.bottom) * 0.5 > R.y && (o.top + o.bottom) * 0.5 < R.bottom()) n = kNoNode;
            }
            out.push_back(n);
        }
        return out;
    }

    /// The window columns, once the floors are strips: every set of floors with the same columns
    /// becomes a sync-group, whose columns are drawn once — by hand (cb-manual) or by one
    /// automatic split of the meta-image of its members (cb-interactive), checked as the floors
    /// were. cb-interactive splits the remaining floors by one automatic split of their selection.
    void columns(bool automatic) {
        const std::vector<NodeId> strips = floorStrips();
        std::vector<bool> used(m_rows.size(), false);
        std::vector<std::size_t> singles;
        int groups = 0;
        for (std::size_t a = 0; a < m_rows.size(); ++a) {
            if (used[a] || strips[a] == kNoNode) continue;
            std::vector<std::size_t> same{a};
            for (std::size_t b = a + 1; b < m_rows.size(); ++b)
                if (!used[b] && strips[b] != kNoNode && strips[b] != strips[a] && sameLayout(m_rows[a], m_rows[b])) same.push_back(b);
            if (same.size() < 2) {
                singles.push_back(a);
                continue;
            }
            std::vector<NodeId> members;
            for (std::size_t r : same) used[r] = true, members.push_back(strips[r]);
            selectExactly(members);
            if (!act("sync-group-create", {}, {{"name", "floors" + std::to_string(++groups)}})) continue;
            const GroupId g = activeSync();
            if (automatic) {
                // With the sync-group active, an automatic split of one member splits the
                // meta-image of all of them (Section 4.2) at the same relative positions.
                selectExactly({members.front()});
                act("autosplit", {}, {{"dir", "v"}});
            }
            repairLines(members.front(), SplitDirection::Vertical, columnEdges(same), g);
        }
        activate(kNoGroup);
        if (!automatic || singles.empty()) return;
        std::vector<NodeId> members;
        for (std::size_t r : singles) members.push_back(strips[r]);
        selectExactly(members);
        act("autosplit", {}, {{"dir", "v"}});
        for (std::size_t r : singles) repairLines(strips[r], SplitDirection::Vertical, columnEdges({r}), kNoGroup);
    }

    /// cb-manual: floors by hand, then the columns (sync-groups over the floors that repeat).
    void syncFloors() {
        for (const Row& r : m_rows) cutFloor(r);
        columns(false);
    }

    /// cb-interactive: the floors by one automatic split of the upper façade, accepted and
    /// repaired (a line through a window moved to the floor edge it missed, or removed; missing
    /// floor lines split), then the columns by automatic splits of the floors' meta-images.
    void autoFloors() {
        selectExactly({m_upper});
        if (!act("autosplit", {}, {{"dir", "h"}})) {
            syncFloors();
            return;
        }
        repairLines(m_upper, SplitDirection::Horizontal, floorEdges(), kNoGroup);
        columns(true);
    }

    struct Evaluation {
        std::vector<double> iou;     // per window, of its best leaf
        std::vector<NodeId> leaf;    // per window
        int matched = 0;
        std::vector<bool> ok;
    };

    Evaluation evaluate() const {
        Evaluation e;
        const std::vector<NodeId> leaves = tree().leaves(root());
        std::map<NodeId, int> claims;
        for (std::size_t i = 0; i < m_truth.windows.size(); ++i) {
            const PixelRect w = window(i);
            const NodeId atCentre = leafAt(w.x + w.w * 0.5, w.y + w.h * 0.5);
            NodeId best = atCentre;
            double bestIou = atCentre == kNoNode ? 0.0 : iou(rectOf(atCentre), w);
            const Rect wr{double(w.x), double(w.y), double(w.w), double(w.h)};
            for (NodeId l : leaves) {
                const Rect& R = rectOf(l);
                if (!R.intersects(wr)) continue;
                const double v = iou(R, w);
                if (v > bestIou) bestIou = v, best = l;
            }
            e.iou.push_back(bestIou);
            e.leaf.push_back(best);
            if (bestIou >= kMatchIou) ++claims[best];
        }
        for (std::size_t i = 0; i < e.iou.size(); ++i) {
            const bool ok = e.iou[i] >= kMatchIou && claims[e.leaf[i]] == 1;
            e.ok.push_back(ok);
            e.matched += ok;
        }
        return e;
    }

    /// Where `leaf`'s `side` (0 top, 1 bottom, 2 left, 3 right) comes from: the ancestor whose
    /// split line it is, and that line's index.
    std::optional<std::pair<NodeId, int>> boundary(NodeId leaf, int side) const {
        const SplitDirection axis = side < 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
        const bool before = side == 0 || side == 2;
        NodeId node = leaf;
        while (tree().shape(node).parent != kNoNode) {
            const NodeId p = tree().shape(node).parent;
            const Shape& ps = tree().shape(p);
            if (ps.splitDirection == axis) {
                const int i = tree().childIndex(node);
                if (before && i > 0) return std::make_pair(p, i - 1);
                if (!before && i + 1 < static_cast<int>(ps.children.size())) return std::make_pair(p, i);
            }
            node = p;
        }
        return std::nullopt;
    }

    /// Whether a split line at `at` across `span` (direction `d`) would cut through a window other
    /// than `except` — a person does not draw such a line. `inset`: a line within this fraction of
    /// a window's extent from its edge does not count as cutting it (a slightly misplaced edge).
    bool crossesWindow(const Rect& span, SplitDirection d, double at, std::size_t except, double inset = 0.0) const {
        for (std::size_t j = 0; j < m_truth.windows.size(); ++j) {
            if (j == except) continue;
            const PixelRect v = window(j);
            if (d == SplitDirection::Horizontal) {
                const double in = std::max(kTolerance, inset * v.h);
                if (at > v.y + in && at < v.y + v.h - in &&
                    std::min(span.right(), double(v.x + v.w)) - std::max(span.x, double(v.x)) > kTolerance)
                    return true;
            } else {
                const double in = std::max(kTolerance, inset * v.w);
                if (at > v.x + in && at < v.x + v.w - in &&
                    std::min(span.bottom(), double(v.y + v.h)) - std::max(span.y, double(v.y)) > kTolerance)
                    return true;
            }
        }
        return false;
    }

    /// One correction a person makes for window `i`; false when there is nothing left to do.
    bool fix(std::size_t i) {
        const PixelRect p = window(i);
        const Rect W{double(p.x), double(p.y), double(p.w), double(p.h)};
        const NodeId leaf = leafAt(W.x + W.w * 0.5, W.y + W.h * 0.5);
        if (leaf == kNoNode) return false;
        const Rect R = rectOf(leaf);
        // A line runs through the window: move it to the window's edge, where it crosses no other
        // window — or, for a floor line that would cut a taller neighbour, to the floor's edge.
        // Else the leaf is cut where it is larger than the window, if it is; else this window is
        // left (fixing it would break its neighbours).
        const Row& row = m_rows[m_rowOf.at(i)];
        const double exceed[4] = {R.y - W.y, W.bottom() - R.bottom(), R.x - W.x, W.right() - R.right()};
        const double edge[4] = {W.y, W.bottom(), W.x, W.right()};
        const double rowEdge[4] = {row.top, row.bottom, W.x, W.right()};
        for (int side = 0; side < 4; ++side) {
            if (exceed[side] <= kTolerance) continue;
            const auto b = boundary(leaf, side);
            if (!b) continue;
            const SplitDirection d = side < 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
            if (moveLine(b->first, b->second, d, edge[side], i)) return true;
            if (rowEdge[side] != edge[side] && moveLine(b->first, b->second, d, rowEdge[side], i)) return true;
        }
        const Outcome current = outcome();
        // A line through the window that cannot go to the edge without touching a neighbour: moved
        // there anyway when it only grazes the neighbour (within a fifth of its extent), or removed,
        // when that leaves the windows better.
        for (int side = 0; side < 4; ++side) {
            if (exceed[side] <= kTolerance) continue;
            const auto b = boundary(leaf, side);
            if (!b) continue;
            const SplitDirection d = side < 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
            if (moveLine(b->first, b->second, d, edge[side], i, current, kInset)) return true;
            if (removeLine(b->first, b->second, current)) return true;
        }
        // The leaf reaches beyond the window: its side may be a line that is simply off (a floor
        // line above the floor, a column line in the wall): moving it in fixes every leaf along
        // it — when that leaves no window worse off.
        for (int side = 0; side < 4; ++side) {
            const double target = side < 2 ? rowEdge[side] : edge[side];
            const double beyond[4] = {target - R.y, R.bottom() - target, target - R.x, R.right() - target};
            if (beyond[side] <= kTolerance) continue;
            const auto b = boundary(leaf, side);
            if (!b) continue;
            const SplitDirection d = side < 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
            if (moveLine(b->first, b->second, d, target, i, current)) return true;
        }
        // The leaf is larger than the window: the floor first (full-width strips, as a person
        // splits a façade), then the window's sides, then its own top and bottom — each only where
        // the line crosses no other window; the sides and top/bottom as a last resort anyway.
        const double cuts[6][2] = {{0, row.top}, {1, row.bottom}, {2, W.x}, {3, W.right()}, {0, W.y}, {1, W.bottom()}};
        for (int pass = 0; pass < 2; ++pass) {
            for (int k = pass == 0 ? 0 : 2; k < 6; ++k) {
                const int side = static_cast<int>(cuts[k][0]);
                const double at = cuts[k][1];
                const SplitDirection d = side < 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
                const double lo = d == SplitDirection::Horizontal ? R.y : R.x;
                const double hi = d == SplitDirection::Horizontal ? R.bottom() : R.right();
                if (k >= 4 && iou(R, p) >= kMatchIou) break;
                if (!(at > lo + kTolerance && at < hi - kTolerance)) continue;
                if (pass == 0 && crossesWindow(R, d, at, i)) continue;
                return splitLeaf(leaf, d, at, i, pass == 1);
            }
        }
        return false;
    }

    void correct() {
        std::vector<int> attempts(m_truth.windows.size(), 0);
        for (;;) {
            const Evaluation e = evaluate();
            if (e.matched == static_cast<int>(m_truth.windows.size()) || overBudget()) return;
            bool changed = false;
            // Reading order: floor by floor, left to right — the first wrong window gets one fix,
            // then the expert looks again (a fix may have repaired others). A window fixed eight
            // times without success is given up (its neighbours keep breaking it).
            for (const Row& r : m_rows) {
                for (std::size_t w : r.windows)
                    if (!e.ok[w] && attempts[w] < 8 && fix(w)) {
                        ++attempts[w];
                        changed = true;
                        break;
                    }
                if (changed) break;
            }
            if (!changed) return;
        }
    }

    Session m_session;
    ActionRegistry m_registry;
    const EffortTruth& m_truth;
    EffortMode m_mode;
    int m_budget;
    std::vector<Row> m_rows;
    std::map<std::size_t, std::size_t> m_rowOf;
    NodeId m_upper = kNoNode;
    std::vector<std::string> m_script;
};

}  // namespace

namespace {

struct Component {
    PixelRect box;
    int area = 0;
};

/// 4-connected components of the pixels whose class satisfies `match` (iterative flood fill).
template <class Match>
std::vector<Component> components(const ImageGray8& labels, Match match) {
    const std::size_t n = static_cast<std::size_t>(labels.width) * labels.height;
    std::vector<char> seen(n, 0);
    std::vector<std::size_t> stack;
    std::vector<Component> out;
    for (std::size_t s = 0; s < n; ++s) {
        if (seen[s] || !match(labels.data[s])) continue;
        int x0 = labels.width, y0 = labels.height, x1 = -1, y1 = -1, area = 0;
        stack.assign(1, s);
        seen[s] = 1;
        while (!stack.empty()) {
            const std::size_t i = stack.back();
            stack.pop_back();
            const int x = static_cast<int>(i % labels.width), y = static_cast<int>(i / labels.width);
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
            ++area;
            auto push = [&](int nx, int ny) {
                if (nx < 0 || ny < 0 || nx >= labels.width || ny >= labels.height) return;
                const std::size_t j = static_cast<std::size_t>(ny) * labels.width + nx;
                if (!seen[j] && match(labels.data[j])) {
                    seen[j] = 1;
                    stack.push_back(j);
                }
            };
            push(x - 1, y), push(x + 1, y), push(x, y - 1), push(x, y + 1);
        }
        out.push_back({{x0, y0, x1 - x0 + 1, y1 - y0 + 1}, area});
    }
    return out;
}

}  // namespace

EffortTruth effortTruthFromLabels(const ImageGray8& labels, int minArea) {
    if (labels.width <= 0 || labels.height <= 0) throw InvalidArgumentError("effort: the label map is empty");
    EffortTruth t;
    t.width = labels.width;
    t.height = labels.height;
    // The ground floor begins at the top of the shops and of the doors that reach the street (the
    // lowest 15 % of the image); doors higher up are balcony doors of upper floors.
    t.groundFloorTop = labels.height;
    for (const Component& c : components(labels, [](std::uint8_t v) { return v == CmpClass::Door || v == CmpClass::Shop; }))
        if (c.area >= minArea && c.box.y + c.box.h >= 0.85 * labels.height) t.groundFloorTop = std::min(t.groundFloorTop, c.box.y);
    for (const Component& c : components(labels, [](std::uint8_t v) { return v == CmpClass::Window; }))
        if (c.area >= minArea && c.box.y + c.box.h * 0.5 < t.groundFloorTop) t.windows.push_back(c.box);
    // Reading order: floors top to bottom, left to right inside a floor.
    const std::vector<Row> rows = rowsOf(t.windows);
    std::vector<PixelRect> ordered;
    for (const Row& r : rows)
        for (std::size_t w : r.windows) ordered.push_back(t.windows[w]);
    t.windows = std::move(ordered);
    return t;
}

EffortMode effortModeFromString(const std::string& name) {
    if (name == "manual") return EffortMode::Manual;
    if (name == "cb-manual") return EffortMode::CbManual;
    if (name == "cb-interactive") return EffortMode::CbInteractive;
    throw InvalidArgumentError("mode " + name + ": expected manual, cb-manual or cb-interactive");
}

const char* toString(EffortMode mode) {
    switch (mode) {
        case EffortMode::Manual: return "manual";
        case EffortMode::CbManual: return "cb-manual";
        case EffortMode::CbInteractive: return "cb-interactive";
    }
    return "?";
}

EffortResult runModelingEffort(const std::string& imagePath, const EffortTruth& truth, EffortMode mode, int opBudget) {
    const auto t0 = std::chrono::steady_clock::now();
    const int budget = opBudget > 0 ? opBudget : 6 * static_cast<int>(truth.windows.size()) + 40;
    Expert expert(imagePath, truth, mode, budget);
    expert.model();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return expert.result(ms);
}

}  // namespace fenestra
