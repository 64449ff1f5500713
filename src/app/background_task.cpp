#include "app/background_task.h"

#include <algorithm>

namespace fenestra {

void TaskProgress::report(double fraction, const std::string& stage) {
    m_fraction = std::clamp(fraction, 0.0, 1.0);
    bool changed = false;
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        if (stage != m_stage) {
            m_stage = stage;
            changed = true;
        }
    }
    // Throttled: a job may report thousands of times; the UI needs ~20 redraws a second at most.
    const auto now = std::chrono::steady_clock::now();
    if (m_wake && (changed || now - m_lastWake > std::chrono::milliseconds(50))) {
        m_lastWake = now;
        m_wake();
    }
}

void TaskProgress::checkCancelled() const {
    if (m_cancel.load()) throw TaskCancelled();
}

std::string TaskProgress::stage() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_stage;
}

BackgroundTasks::~BackgroundTasks() {
    if (m_progress) m_progress->requestCancel();
    if (m_thread.joinable()) m_thread.join();
}

void BackgroundTasks::start(const std::string& label, TaskWork work) {
    if (busy()) throw InvalidStateError("'" + m_label + "' is still running: wait for it or cancel it first");
    if (!work) throw InvalidArgumentError("background task '" + label + "' has no work");
    m_label = label;
    m_done = false;
    m_outcome = {};
    m_outcome.label = label;
    m_progress = std::make_shared<TaskProgress>();
    m_progress->setWakeUp(m_wake);
    m_start = std::chrono::steady_clock::now();
    ++m_started;
    // The closure owns the work (and so its copied inputs) and a share of the progress; `this`
    // outlives the thread because the destructor joins it.
    m_thread = std::thread([this, work = std::move(work), progress = m_progress]() mutable {
        TaskOutcome out;
        out.label = m_label;
        try {
            out.apply = work(*progress);
            out.status = progress->cancelRequested() ? TaskOutcome::Status::Cancelled : TaskOutcome::Status::Finished;
            if (out.status == TaskOutcome::Status::Cancelled) out.apply = nullptr;
        } catch (const TaskCancelled&) {
            out.status = TaskOutcome::Status::Cancelled;
        } catch (const std::exception& e) {
            out.status = TaskOutcome::Status::Failed;
            out.error = e.what();
        } catch (...) {
            out.status = TaskOutcome::Status::Failed;
            out.error = "unknown error";
        }
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
        m_outcome = std::move(out);
        m_done = true;  // release: the UI thread reads m_outcome only after seeing this
        if (m_wake) m_wake();
    });
}

double BackgroundTasks::elapsedSeconds() const {
    if (!busy()) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

void BackgroundTasks::cancel() {
    if (m_progress && running()) m_progress->requestCancel();
}

std::optional<TaskOutcome> BackgroundTasks::poll() {
    if (!busy() || !m_done.load()) return std::nullopt;
    m_thread.join();
    m_progress.reset();
    return std::move(m_outcome);
}

void BackgroundTasks::wait() {
    if (!busy()) return;
    // join() then poll() sees m_done; keep the thread object joinable-state consistent.
    while (!m_done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

}  // namespace fenestra
