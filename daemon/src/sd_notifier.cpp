#include "sd_notifier.h"

#include <systemd/sd-daemon.h>

#include <cstring>

#include "kpn/log.h"

namespace slamd {

void SdNotifier::send(const std::string& msg) {
    const int r = sd_notify(0, msg.c_str());
    if (r < 0) KPN_LOG_WARN("notify") << "sd_notify(" << msg.substr(0, 20) << "): " << std::strerror(-r);
}

void SdNotifier::ready() { send("READY=1"); }
void SdNotifier::reloading() { send("RELOADING=1"); }
void SdNotifier::stopping() { send("STOPPING=1"); }
void SdNotifier::watchdog() { send("WATCHDOG=1"); }

void SdNotifier::extendTimeout(double seconds) {
    send("EXTEND_TIMEOUT_USEC=" + std::to_string(static_cast<uint64_t>(seconds * 1e6)));
}

void SdNotifier::status(const std::string& line) {
    if (line == lastStatus_) return;
    lastStatus_ = line;
    send("STATUS=" + line);
}

double SdNotifier::watchdogIntervalS() const {
    uint64_t usec = 0;
    return sd_watchdog_enabled(0, &usec) > 0 ? static_cast<double>(usec) * 1e-6 : 0.0;
}

}  // namespace slamd
