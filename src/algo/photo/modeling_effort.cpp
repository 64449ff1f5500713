#include "algo/photo/modeling_effort.h"

#include "algo/algo_actions.h"
#include "model/error.h"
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
    /// as many windows, each side within 15 % of the window width (at least the tolerance) — closer
    /// than that, a synchronized line still leaves each window an IoU of about 0.8 or more.
    bool sameLayout(const Row& a, const Row& b) const {
        if (a.windows.size() != b.windows.size()) return false;
        for (std::size_t k = 0; k < a.windows.size(); ++k) {
            const PixelRect u = window(a.windows[k]), v = window(b.windows[k]);
            const double tol = std::max(kTolerance, 0.15 * std::max(u.w, v.w));
            if (std::abs(u.x - v.x) > tol || std::abs(u.x + u.w - v.x - v.w) > tol) return false;
        }
        return true;
    }

    /// cb-manual: floors by hand; every set of floors with the same window columns becomes a
    /// sync-group, and one floor's columns, split once, land in all of them.
    void syncFloors() {
        for (const Row& r : m_rows) cutFloor(r);
        std::vector<bool> used(m_rows.size(), false);
        int groups = 0;
        for (std::size_t a = 0; a < m_rows.size(); ++a) {
            if (used[a]) continue;
            std::vector<std::size_t> same{a};
            for (std::size_t b = a + 1; b < m_rows.size(); ++b)
                if (!used[b] && sameLayout(m_rows[a], m_rows[b])) same.push_back(b);
            // Floors that did not become a leaf of their own (too close to a neighbour) stay out.
            std::vector<NodeId> strips;
            for (std::size_t r : same) {
                const NodeId n = floorLeaf(m_rows[r]);
                if (tree().shape(n).isLeaf() && std::find(strips.begin(), strips.end(), n) == strips.end()) strips.push_back(n);
            }
            if (strips.size() < 2) continue;
            for (std::size_t r : same) used[r] = true;
            act("select", {path(strips.front())});
            for (std::size_t i = 1; i < strips.size(); ++i) clickToggle(strips[i]);
            if (!act("sync-group-create", {}, {{"name", "floors" + std::to_string(++groups)}})) continue;
            splitColumnsOnce(m_rows[same.front()]);
            act("sync-activate", {"none"});
        }
    }

    /// The window columns of floor `ref`, split in that floor (synchronized into the other
    /// members by the active sync-group).
    void splitColumnsOnce(const Row& ref) {
        const double cy = (ref.top + ref.bottom) * 0.5;
        for (std::size_t w : ref.windows) {
            const PixelRect p = window(w);
            for (double x : {double(p.x), double(p.x + p.w)}) {
                const NodeId leaf = leafAt(x + (x == p.x ? 0.5 : -0.5), cy);
                const Rect& R = rectOf(leaf);
                if (x > R.x + kTolerance && x < R.right() - kTolerance) split(leaf, SplitDirection::Vertical, x);
            }
        }
    }

    /// cb-interactive: the floors by one automatic split of the upper façade; the floors holding
    /// windows selected by their cluster id (plus the clicks the clustering left to fix); their
    /// window columns by one automatic split of that meta-image.
    void autoFloors() {
        if (!act("autosplit", {path(m_upper)}, {{"dir", "h"}})) return;
        // A person looks at the result first: floor lines through windows are worse than none,
        // so such an automatic split is undone and the floors are cut by hand (cb-manual's way).
        if (linesThroughWindows(m_upper) > 0) {
            act("undo", {});
            syncFloors();
            return;
        }
        const Shape& up = tree().shape(m_upper);
        std::vector<NodeId> windowFloors;
        for (NodeId c : up.children) {
            const Rect& R = rectOf(c);
            const double cy = R.y + R.h * 0.5;
            for (const Row& r : m_rows)
                if (cy >= r.top && cy < r.bottom) {
                    windowFloors.push_back(c);
                    break;
                }
        }
        if (windowFloors.empty()) return;
        if (!act("select-cluster", {path(windowFloors.front())}, {{"level", "0"}})) act("select", {path(windowFloors.front())});
        std::vector<NodeId> sel = m_session.selection();
        for (NodeId c : windowFloors)
            if (std::find(sel.begin(), sel.end(), c) == sel.end()) clickToggle(c);
        for (NodeId c : sel)
            if (std::find(windowFloors.begin(), windowFloors.end(), c) == windowFloors.end()) clickToggle(c);
        if (!act("autosplit", {}, {{"dir", "v"}})) return;
        int crossing = 0;
        for (NodeId c : windowFloors) crossing += linesThroughWindows(c);
        if (crossing * 4 > static_cast<int>(m_truth.windows.size())) {
            // Columns through many windows: undone; columns by hand, synchronized over the floors
            // that repeat (cb-manual's way; its floor cuts find the automatic floors in place).
            act("undo", {});
            syncFloors();
        }
    }

    /// Split lines of `n`'s children that cut through a window (by more than the tolerance).
    int linesThroughWindows(NodeId n) const {
        const Shape& s = tree().shape(n);
        if (s.children.size() < 2) return 0;
        int count = 0;
        for (double at : tree().splitPositions(n))
            for (std::size_t j = 0; j < m_truth.windows.size(); ++j) {
                const PixelRect v = window(j);
                const Rect& R = s.rect;
                // A line within a fifth of the window's extent from its edge is a slightly misplaced
                // edge (one move-line fixes it), not a line through the window.
                const double th = 0.2 * v.h, tw = 0.2 * v.w;
                if (s.splitDirection == SplitDirection::Horizontal
                        ? at > v.y + th && at < v.y + v.h - th && v.x < R.right() && v.x + v.w > R.x
                        : at > v.x + tw && at < v.x + v.w - tw && v.y < R.bottom() && v.y + v.h > R.y) {
                    ++count;
                    break;
                }
            }
        return count;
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
    /// than `except` — a person does not draw such a line.
    bool crossesWindow(const Rect& span, SplitDirection d, double at, std::size_t except) const {
        for (std::size_t j = 0; j < m_truth.windows.size(); ++j) {
            if (j == except) continue;
            const PixelRect v = window(j);
            if (d == SplitDirection::Horizontal) {
                if (at > v.y + kTolerance && at < v.y + v.h - kTolerance &&
                    std::min(span.right(), double(v.x + v.w)) - std::max(span.x, double(v.x)) > kTolerance)
                    return true;
            } else if (at > v.x + kTolerance && at < v.x + v.w - kTolerance &&
                       std::min(span.bottom(), double(v.y + v.h)) - std::max(span.y, double(v.y)) > kTolerance) {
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
        // window (else leave this window: fixing it would break its neighbours).
        const double exceed[4] = {R.y - W.y, W.bottom() - R.bottom(), R.x - W.x, W.right() - R.right()};
        const double edge[4] = {W.y, W.bottom(), W.x, W.right()};
        bool lineThrough = false;
        for (int side = 0; side < 4; ++side) {
            if (exceed[side] <= kTolerance) continue;
            lineThrough = true;
            const auto b = boundary(leaf, side);
            if (!b) continue;
            const SplitDirection d = side < 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
            if (crossesWindow(rectOf(b->first), d, edge[side], i)) continue;
            if (act("move-line", {path(b->first)}, {{"index", std::to_string(b->second)}, {"at", num(edge[side])}})) return true;
        }
        if (lineThrough) return false;
        // The leaf is larger than the window: the floor first (full-width strips, as a person
        // splits a façade), then the window's sides, then its own top and bottom — each only where
        // the line crosses no other window; the sides and top/bottom as a last resort anyway.
        const Row& row = m_rows[m_rowOf.at(i)];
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
                return split(leaf, d, at);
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
