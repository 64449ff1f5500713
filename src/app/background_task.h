#pragma once
// Long studio jobs off the UI thread (issue 6: enhance, a LiDAR façade split). One job at a time:
//
//   1. On the UI thread the caller COPIES what the job needs (clouds, meshes, templates,
//      parameters) into the job's closure and calls start(). The worker never sees the Session.
//   2. The job runs on a worker thread; it reports progress (fraction 0..1 and a stage name) and
//      calls TaskProgress::checkCancelled() at safe points.
//   3. poll(), called once per frame on the UI thread, returns the outcome once the job ended. A
//      finished job yields `apply`, a function that edits the session; the studio runs it inside
//      ONE action (template_studio.h: `task-apply`), so the result is one undo step, logged and
//      counted like any other edit. A cancelled or failed job applies nothing; the document is
//      exactly as it was.
//
// Nothing here blocks the UI thread except wait() (scripts and tests) and the destructor, which
// asks the job to cancel and joins it.

#include "model/error.h"
#include "model/session.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace fenestra {

/// Thrown by TaskProgress::checkCancelled() inside a job the user cancelled.
class TaskCancelled : public InvalidStateError {
public:
    TaskCancelled() : InvalidStateError("cancelled") {}
};

/// Progress of the running job, shared by the worker (report, checkCancelled) and the UI thread
/// (fraction, stage, requestCancel). All members are thread-safe.
class TaskProgress {
public:
    /// `fraction` is clamped to [0, 1]; `stage` names what runs now ("mapping", "sculpting").
    void report(double fraction, const std::string& stage);
    /// Throws TaskCancelled once requestCancel() was called.
    void checkCancelled() const;
    bool cancelRequested() const { return m_cancel.load(); }
    void requestCancel() { m_cancel = true; }
    double fraction() const { return m_fraction.load(); }
    std::string stage() const;
    /// Called (at most every 50 ms, and after every stage change) from the worker so the UI redraws.
    void setWakeUp(std::function<void()> wake) { m_wake = std::move(wake); }

private:
    std::atomic<double> m_fraction{0.0};
    std::atomic<bool> m_cancel{false};
    mutable std::mutex m_mutex;
    std::string m_stage;
    std::function<void()> m_wake;
    std::chrono::steady_clock::time_point m_lastWake{};
};

/// What a finished job does to the session on the UI thread. It must make ONE undo step (use a
/// model gesture or a Transaction) and throw fenestra::Error, with the document unchanged, if the
/// result no longer applies.
using TaskApply = std::function<void(Session&)>;
/// The job: runs on the worker thread on copied inputs.
using TaskWork = std::function<TaskApply(TaskProgress&)>;

struct TaskOutcome {
    enum class Status { Finished, Cancelled, Failed };
    std::string label;
    Status status = Status::Finished;
    TaskApply apply;    // Finished only
    std::string error;  // Failed only: the job's exception message
    double seconds = 0.0;
};

class BackgroundTasks {
public:
    BackgroundTasks() = default;
    ~BackgroundTasks();
    BackgroundTasks(const BackgroundTasks&) = delete;
    BackgroundTasks& operator=(const BackgroundTasks&) = delete;

    /// Starts `work` on a worker thread. Throws InvalidStateError when a job is still running (its
    /// outcome not yet collected by poll()).
    void start(const std::string& label, TaskWork work);
    /// A job was started and its outcome has not been collected yet.
    bool busy() const { return m_thread.joinable(); }
    /// The job is still computing (busy() and not finished).
    bool running() const { return busy() && !m_done.load(); }
    const std::string& label() const { return m_label; }
    double fraction() const { return m_progress ? m_progress->fraction() : 0.0; }
    std::string stage() const { return m_progress ? m_progress->stage() : std::string(); }
    double elapsedSeconds() const;
    /// Asks the job to stop at its next checkCancelled(); its result, if it still finishes, is dropped.
    void cancel();
    /// UI thread, once per frame: the outcome of a job that ended since (exactly once), else nothing.
    std::optional<TaskOutcome> poll();
    /// Blocks until the job has ended; poll() then returns its outcome. No-op when idle.
    void wait();
    /// Called from the worker when there is something new to draw (progress, the end).
    void setWakeUp(std::function<void()> wake) { m_wake = std::move(wake); }
    /// Jobs started so far (tests).
    int started() const { return m_started; }

private:
    std::thread m_thread;
    std::shared_ptr<TaskProgress> m_progress;
    std::atomic<bool> m_done{false};
    std::string m_label;
    std::function<void()> m_wake;
    std::chrono::steady_clock::time_point m_start{};
    int m_started = 0;
    // Written by the worker before m_done is set, read by the UI thread after it.
    TaskOutcome m_outcome;
};

}  // namespace fenestra
