#include "kpn/process.h"

#include "kpn/port_base.h"

namespace kpn {

Process::Process() = default;

Process::~Process() = default;

Process::BlockedScope::BlockedScope(Process& process)
    : process_(process), start_(std::chrono::steady_clock::now()) {}

Process::BlockedScope::~BlockedScope() {
    const auto waited = std::chrono::steady_clock::now() - start_;
    process_.addBlockedNs(
        static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(waited).count()));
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
