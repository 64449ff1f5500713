#pragma once
// The user-effort counters of Musialski et al. 2012, Section 5.1:
//  - split-ops: every operation that changes the number of splits or shapes or their locations
//    (add split, remove split, move split; an automatic split counts once per click),
//  - selection-ops: every click that selects or groups shapes,
//  - modeling time.
// Modeling time is the sum of the gaps between consecutive counted operations, each gap capped at
// kIdleCapSeconds so a coffee break does not count (the paper measured an expert working without
// pauses). Undo and redo are counted separately; none of this is itself undone.

#include <chrono>
#include <optional>

namespace fenestra {

enum class OpCategory { None, Split, Selection, Attribute, Undo };

struct OperationLog {
    static constexpr double kIdleCapSeconds = 30.0;

    int splitOps = 0;
    int selectionOps = 0;
    int attributeOps = 0;
    int undoOps = 0;
    double modelingSeconds = 0.0;

    /// Counts one operation at time `now` (seconds on any monotonic clock).
    void record(OpCategory category, double now) {
        switch (category) {
            case OpCategory::Split: ++splitOps; break;
            case OpCategory::Selection: ++selectionOps; break;
            case OpCategory::Attribute: ++attributeOps; break;
            case OpCategory::Undo: ++undoOps; break;
            case OpCategory::None: return;
        }
        if (m_lastOp) {
            const double gap = now - *m_lastOp;
            if (gap > 0.0) modelingSeconds += gap < kIdleCapSeconds ? gap : kIdleCapSeconds;
        }
        m_lastOp = now;
    }
    static double monotonicSeconds() {
        using namespace std::chrono;
        return duration<double>(steady_clock::now().time_since_epoch()).count();
    }

private:
    std::optional<double> m_lastOp;
};

}  // namespace fenestra
