#include "kpn/process.h"

#include <utility>

#include "kpn/port_base.h"

namespace kpn {

Process::Process() = default;

Process::~Process() = default;

Process::BlockedScope::BlockedScope(Process& process, int wait)
    : process_(process), wait_(wait), start_(std::chrono::steady_clock::now()) {}

Process::BlockedScope::~BlockedScope() {
    const auto waited = std::chrono::steady_clock::now() - start_;
    const auto ns =
        static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(waited).count());
    process_.addBlockedNs(ns);
    if (wait_ >= 0 && static_cast<std::size_t>(wait_) < process_.waits_.size())
        process_.waits_[static_cast<std::size_t>(wait_)]->ns.fetch_add(ns, std::memory_order_relaxed);
}

Process::SerialScope::SerialScope(Process& process)
    : process_(process), moved_(process.serialMove_ && process.serialMove_(true)) {}

Process::SerialScope::~SerialScope() {
    if (moved_) process_.serialMove_(false);
}

Process::Worker::Worker(Process& process, std::function<void()> work) {
    std::function<void()> body = [this, work = std::move(work)] {
        try {
            work();
        } catch (...) {
            error_ = std::current_exception();
        }
    };
    thread_ =
        process.startWorker_ ? process.startWorker_(std::move(body)) : std::thread(std::move(body));
}

Process::Worker::~Worker() {
    if (thread_.joinable()) thread_.join();
}

void Process::Worker::join() {
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

int Process::declareWait(std::string what, std::string producer) {
    auto w = std::make_unique<WaitCounter>();
    w->what = std::move(what);
    w->producer = std::move(producer);
    waits_.push_back(std::move(w));
    return static_cast<int>(waits_.size()) - 1;
}

std::vector<WaitStats> Process::externalWaits() const {
    std::vector<WaitStats> out;
    out.reserve(waits_.size());
    for (const auto& w : waits_) out.push_back({w->what, w->producer, w->ns.load(std::memory_order_relaxed)});
    return out;
}

InPortBase* Process::input(std::string_view name) const {
    for (InPortBase* p : inputs_) {
        if (p->name() == name) return p;
    }
    return nullptr;
}

OutPortBase* Process::output(std::string_view name) const {
    for (OutPortBase* p : outputs_) {
        if (p->name() == name) return p;
    }
    return nullptr;
}

}  // namespace kpn
