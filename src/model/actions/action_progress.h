#pragma once
// Progress of a long action (enhance, …) for whoever shows it — the studio's background tasks.
// A caller installs a listener for the duration of a call with ScopedActionProgress; the action
// reports its stages with reportActionProgress(). The listener is per thread, because a background
// task runs its action on a worker thread while the UI thread runs others. The listener may throw
// to cancel the action between stages (its transaction then rolls back). Without a listener,
// reporting does nothing, so actions report unconditionally.
#include <functional>
#include <string>
#include <utility>

namespace fenestra {

using ActionProgressListener = std::function<void(double fraction, const std::string& stage)>;

namespace detail {
inline thread_local ActionProgressListener* t_actionProgress = nullptr;
}

/// Fraction in [0, 1], stage as the user should read it ("fitting templates").
inline void reportActionProgress(double fraction, const std::string& stage) {
    if (detail::t_actionProgress && *detail::t_actionProgress) (*detail::t_actionProgress)(fraction, stage);
}

/// Installs `listener` on this thread until destroyed (restoring the previous one).
class ScopedActionProgress {
public:
    explicit ScopedActionProgress(ActionProgressListener listener)
        : m_listener(std::move(listener)), m_previous(detail::t_actionProgress) {
        detail::t_actionProgress = &m_listener;
    }
    ~ScopedActionProgress() { detail::t_actionProgress = m_previous; }
    ScopedActionProgress(const ScopedActionProgress&) = delete;
    ScopedActionProgress& operator=(const ScopedActionProgress&) = delete;

private:
    ActionProgressListener m_listener;
    ActionProgressListener* m_previous;
};

}  // namespace fenestra
