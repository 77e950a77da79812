#pragma once
// sd_notify(3) messages to the service manager (no-ops when NOTIFY_SOCKET is
// unset, e.g. when run by hand). Thread-compatible.

#include <string>

namespace slamd {

class SdNotifier {
public:
    void ready();
    void reloading();
    void stopping();
    void status(const std::string& line);
    void watchdog();
    // EXTEND_TIMEOUT_USEC: the current state (here: stopping) may last `seconds`
    // more from now. Safe from another thread than the other calls.
    void extendTimeout(double seconds);
    // WatchdogSec of the unit in seconds, 0 when the watchdog is off.
    double watchdogIntervalS() const;

private:
    void send(const std::string& msg);
    std::string lastStatus_;
};

}  // namespace slamd
