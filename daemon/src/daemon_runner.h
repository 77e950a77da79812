#pragma once
// The daemon's life, systemd style: build the manager from configuration,
// start it, READY=1, one event loop (signalfd for SIGTERM/SIGINT/SIGHUP,
// timerfd for governor ticks and the watchdog, the control socket, the
// capture thread's eventfd), STOPPING=1, shut down. main() only parses the
// command line and calls runDaemon().

#include "daemon_config.h"
#include "kpn/result.h"
#include "slamd_options.h"

namespace slamd {

// Loads the file named by the options (or the built-in defaults when the
// default path is absent) and applies the overrides.
kpn::Result<DaemonConfig> loadConfig(const SlamdOptions& options);

// Returns the process exit code.
int runDaemon(const SlamdOptions& options);

}  // namespace slamd
