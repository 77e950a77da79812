#include "kpn/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace kpn::log {
namespace {

// The logging state is process-wide by nature (one stderr, one journal); it is
// the single exception to "no mutable globals", kept behind this file.
struct State {
    std::mutex mutex;
    Sink sink;
    std::atomic<int> level{static_cast<int>(Level::Info)};
};

State& state() {
    static State s;
    return s;
}

}  // namespace

void setSink(Sink sink) {
    std::lock_guard lock(state().mutex);
    state().sink = std::move(sink);
}

void setLevel(Level level) { state().level.store(static_cast<int>(level)); }

Level level() { return static_cast<Level>(state().level.load()); }

bool enabled(Level lvl) { return static_cast<int>(lvl) >= state().level.load(); }

const char* levelName(Level lvl) {
    switch (lvl) {
        case Level::Debug: return "debug";
        case Level::Info: return "info";
        case Level::Warning: return "warning";
        case Level::Error: return "error";
        case Level::Off: return "off";
    }
    return "?";
}

void write(Level lvl, std::string_view component, std::string_view message) {
    if (!enabled(lvl)) return;
    State& s = state();
    std::lock_guard lock(s.mutex);
    if (s.sink) {
        s.sink(lvl, component, message);
        return;
    }
    std::fprintf(stderr, "%s %.*s: %.*s\n", levelName(lvl), static_cast<int>(component.size()),
                 component.data(), static_cast<int>(message.size()), message.data());
}

}  // namespace kpn::log
