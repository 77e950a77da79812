#include "daemon_runner.h"

#include <signal.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>

#include "command_dispatcher.h"
#include "control_server.h"
#include "daemon_config.h"
#include "daemon_factory.h"
#include "event_loop.h"
#include "kpn/log.h"
#include "manager.h"
#include "sd_notifier.h"
#include "slam/data/durable_file.h"
#include "slam/optimize/bundle_adjuster.h"
#include "stop_keepalive.h"

namespace slamd {

namespace {

// A stop that still writes after kStopCheckS gets kStopExtendS more, again
// and again while it goes on (the unit's TimeoutStopSec is 30 s).
constexpr double kStopCheckS = 5.0;
constexpr double kStopExtendS = 30.0;

double monotonicS() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

kpn::log::Level levelFrom(const std::string& s) {
    if (s == "debug") return kpn::log::Level::Debug;
    if (s == "warning") return kpn::log::Level::Warning;
    if (s == "error") return kpn::log::Level::Error;
    return kpn::log::Level::Info;
}

// An inherited listening socket from slam.socket, or -1.
int activatedSocket() {
    const int n = sd_listen_fds(1);
    if (n <= 0) return -1;
    if (n > 1) KPN_LOG_WARN("slamd") << "socket activation passed " << n << " sockets; using the first";
    const int fd = SD_LISTEN_FDS_START;
    if (sd_is_socket_unix(fd, SOCK_STREAM, 1, nullptr, 0) <= 0) {
        KPN_LOG_WARN("slamd") << "inherited fd " << fd << " is not a listening Unix stream socket; ignoring it";
        return -1;
    }
    return fd;
}

}  // namespace

kpn::Result<DaemonConfig> loadConfig(const SlamdOptions& options) {
    kpn::Result<IniFile> ini = IniFile::parse("", "(defaults)");
    if (options.configGiven || std::filesystem::exists(options.configPath)) {
        ini = IniFile::load(options.configPath);
        if (!ini) return ini.error();
    }
    for (const auto& o : options.overrides)
        if (auto st = ini->set(o); !st) return st.error();
    return parseDaemonConfig(*ini);
}

int runDaemon(const SlamdOptions& options) {
    // Blocked before any thread exists (OpenCV's pool, the capture thread,
    // the backend's): threads inherit the mask, so only signalfd sees them.
    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &mask, nullptr);
    ::signal(SIGPIPE, SIG_IGN);

    auto config = loadConfig(options);
    if (!config) {
        KPN_LOG_ERROR("slamd") << config.error().message;
        return 2;
    }
    kpn::log::setLevel(levelFrom(config->daemon.logLevel));

    // Requirements, checked before anything is touched.
    auto profiles = loadProfiles(config->profiles.file);
    if (!profiles) {
        KPN_LOG_ERROR("slamd") << profiles.error().message;
        return 2;
    }
    std::error_code ec;
    std::filesystem::create_directories(config->daemon.stateDir, ec);
    if (::access(config->daemon.stateDir.c_str(), W_OK) != 0) {
        KPN_LOG_ERROR("slamd") << config->daemon.stateDir << ": state directory is not writable";
        return 2;
    }
    auto backend = makeBackend(*config);
    if (!backend) {
        KPN_LOG_ERROR("slamd") << backend.error().message;
        return 2;
    }
    auto source = makeSource(*config);
    if (!source) {
        KPN_LOG_ERROR("slamd") << source.error().message;
        return 2;
    }
    if (options.checkOnly) {
        KPN_LOG_INFO("slamd") << "configuration OK";
        return 0;
    }

    const int sigfd = ::signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK);
    if (sigfd < 0) {
        KPN_LOG_ERROR("slamd") << "signalfd: " << std::strerror(errno);
        return 1;
    }

    SdNotifier notifier;
    Manager manager(*config, std::move(*profiles), std::move(*backend), std::move(*source), makeBattery(*config),
                    monotonicS);
    if (auto st = manager.start(); !st) {
        KPN_LOG_ERROR("slamd") << st.error().message;
        (void)manager.shutdown();
        return 1;
    }

    EventLoop loop;
    CommandDispatcher dispatcher(manager, AccessPolicy::standard(config->control.group));
    ControlServerConfig scfg;
    scfg.path = config->control.socket;
    scfg.socketMode = config->control.socketMode;
    scfg.maxClients = config->control.maxClients;
    ControlServer server(loop, dispatcher, scfg);
    if (auto st = server.start(activatedSocket()); !st) {
        KPN_LOG_ERROR("slamd") << st.error().message;
        (void)manager.shutdown();
        return 1;
    }

    bool stopRequested = false;
    auto requestStop = [&](const char* why) {
        if (stopRequested) return;
        stopRequested = true;
        KPN_LOG_INFO("slamd") << why << ": stopping";
        loop.quit();
    };
    (void)loop.add(sigfd, EPOLLIN, [&](uint32_t) {
        signalfd_siginfo si{};
        while (::read(sigfd, &si, sizeof si) == sizeof si) {
            if (si.ssi_signo == SIGHUP) {
                notifier.reloading();
                auto fresh = loadConfig(options);
                if (fresh) {
                    manager.reload(*fresh);
                    kpn::log::setLevel(levelFrom(fresh->daemon.logLevel));
                } else {
                    KPN_LOG_ERROR("slamd") << "reload refused, keeping the running configuration: "
                                           << fresh.error().message;
                }
                notifier.ready();
            } else {
                requestStop(si.ssi_signo == SIGTERM ? "SIGTERM" : "SIGINT");
            }
        }
    });
    (void)loop.add(manager.captureEventFd(), EPOLLIN, [&](uint32_t) {
        manager.clearCaptureEvent();
        KPN_LOG_INFO("slamd") << "capture: " << manager.summary();
        if (manager.captureEnded() && manager.config().daemon.exitAtEnd) requestStop("end of replay");
    });
    if (manager.poseEventFd() >= 0)
        (void)loop.add(manager.poseEventFd(), EPOLLIN, [&](uint32_t) { server.publishPoses(manager.takePoseEvents()); });
    PeriodicTimer governorTimer, watchdogTimer;
    (void)governorTimer.start(loop, config->daemon.tickMs * 1e-3, [&]() {
        manager.tick();
        notifier.status(manager.summary());
    });
    const double wd = notifier.watchdogIntervalS();
    if (wd > 0.0) {
        (void)watchdogTimer.start(loop, wd / 2.0, [&]() {
            if (manager.progressing())
                notifier.watchdog();
            else
                KPN_LOG_WARN("slamd") << "pipeline made no progress; withholding WATCHDOG=1";
        });
    }

    notifier.status(manager.summary());
    notifier.ready();
    KPN_LOG_INFO("slamd") << "ready; control socket " << (server.activated() ? "(activated) " : "")
                          << config->control.socket;
    if (auto st = loop.run(); !st) KPN_LOG_ERROR("slamd") << st.error().message;

    notifier.stopping();
    notifier.status("stopping: draining the pipeline, writing trajectory and map");
    governorTimer.stop();
    watchdogTimer.stop();
    server.stop();
    kpn::Status st;
    {
        // Writing a large map, or the drain waiting for the global adjustment
        // of one, can outlast TimeoutStopSec: ask for more time while bytes
        // still reach storage or adjustments still iterate (stop_keepalive.h).
        StopKeepalive keepalive(
            [] { return slam::durableBytesWritten() + slam::bundleAdjustIterations(); },
            [&notifier, first = true](double s) mutable {
                if (first)
                    KPN_LOG_INFO("slamd") << "stopping takes long but goes on ("
                                          << slam::durableBytesWritten() / (1u << 20) << " MiB written, "
                                          << slam::bundleAdjustIterations()
                                          << " adjustment iterations so far): asking the service manager for " << s
                                          << " s more at a time while it does";
                first = false;
                notifier.extendTimeout(s);
            },
            kStopCheckS, kStopExtendS);
        st = manager.shutdown();
    }
    ::close(sigfd);
    KPN_LOG_INFO("slamd") << "stopped";
    return st ? 0 : 1;
}

}  // namespace slamd
