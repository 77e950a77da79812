#pragma once
// The one small logging facility of the libraries. Libraries never print to
// stdout; they log here. The default sink writes "<level> <component>: <msg>"
// to stderr (the daemon's journal). A sink can be replaced by the owner
// (daemon, tests). Thread-safe: sink calls are serialised.

#include <functional>
#include <sstream>
#include <string>
#include <string_view>

namespace kpn::log {

enum class Level { Debug = 0, Info = 1, Warning = 2, Error = 3, Off = 4 };

using Sink = std::function<void(Level, std::string_view component, std::string_view message)>;

// Installs a sink (nullptr restores stderr) and the minimum level written.
void setSink(Sink sink);
void setLevel(Level level);
Level level();
bool enabled(Level level);

void write(Level level, std::string_view component, std::string_view message);

const char* levelName(Level level);

// Stream-style helper: kpn::log::Line(Level::Info, "tracking") << "lost at " << k;
class Line {
public:
    Line(Level level, std::string_view component) : level_(level), component_(component) {}
    ~Line() {
        if (enabled(level_)) write(level_, component_, os_.str());
    }
    Line(const Line&) = delete;
    Line& operator=(const Line&) = delete;
    template <typename T>
    Line& operator<<(const T& v) {
        if (enabled(level_)) os_ << v;
        return *this;
    }

private:
    Level level_;
    std::string_view component_;
    std::ostringstream os_;
};

}  // namespace kpn::log

#define KPN_LOG_DEBUG(component) ::kpn::log::Line(::kpn::log::Level::Debug, component)
#define KPN_LOG_INFO(component) ::kpn::log::Line(::kpn::log::Level::Info, component)
#define KPN_LOG_WARN(component) ::kpn::log::Line(::kpn::log::Level::Warning, component)
#define KPN_LOG_ERROR(component) ::kpn::log::Line(::kpn::log::Level::Error, component)
