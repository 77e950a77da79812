#include "passthrough_backend.h"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "kpn/log.h"
#include "slam/data/durable_file.h"
#include "sysfs_file.h"

namespace slamd {

namespace {

constexpr std::size_t kWindow = 30;

std::vector<int> threadCpus(pthread_t t) {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (pthread_getaffinity_np(t, sizeof set, &set) != 0) return cpus;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) cpus.push_back(c);
    return cpus;
}

}  // namespace

PassthroughBackend::PassthroughBackend(double workMs) : workMs_(workMs) {}

PassthroughBackend::~PassthroughBackend() { (void)drainAndStop(); }

kpn::Status PassthroughBackend::start(const Mapping& mapping) {
    if (mapping.pins.empty()) return kpn::Error("passthrough: mapping '" + mapping.name + "' has no processes");
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (started_) return kpn::Error("passthrough: already started");
        started_ = true;
        stopping_ = false;
    }
    worker_ = std::thread(&PassthroughBackend::run, this);
    pthread_setname_np(worker_.native_handle(), "passthrough");
    {
        std::lock_guard<std::mutex> lock(mutex_);
        handle_ = worker_.native_handle();
        alive_ = true;
    }
    if (auto st = pin(mapping); !st) {
        (void)drainAndStop();
        return st;
    }
    KPN_LOG_INFO("backend") << "passthrough backend started (NO SLAM: frames are only counted)";
    return {};
}

kpn::Status PassthroughBackend::pin(const Mapping& mapping) {
    const ProcessPin& first = mapping.pins.front();
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : first.cpus) CPU_SET(c, &set);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!alive_) return kpn::Error("passthrough: not running");
    if (int r = pthread_setaffinity_np(handle_, sizeof set, &set); r != 0) {
        return kpn::Error("passthrough: pinning process '" + first.process + "' to CPUs " +
                          formatCpuList(first.cpus) + ": " + std::strerror(r));
    }
    mapping_ = mapping.name;
    return {};
}

bool PassthroughBackend::trySubmit(const Frame& frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!started_ || stopping_ || slot_) return false;
    slot_ = frame;
    slotSince_ = std::chrono::steady_clock::now();
    ++submitted_;
    cv_.notify_all();
    return true;
}

void PassthroughBackend::run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        cv_.wait(lock, [&] { return slot_.has_value() || stopping_; });
        if (!slot_) return;  // stopping with nothing left: drained
        Frame f = std::move(*slot_);
        const auto since = *slotSince_;
        slot_.reset();
        busy_ = true;
        lock.unlock();
        if (workMs_ > 0.0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(workMs_));
        const auto done = std::chrono::steady_clock::now();
        lock.lock();
        busy_ = false;
        ++processed_;
        timestamps_.push_back(f.timestamp);
        const double lat = std::chrono::duration<double>(done - since).count();
        recentLatency_.push_back(lat);
        recentDone_.push_back(done);
        if (recentLatency_.size() > kWindow) recentLatency_.pop_front();
        if (recentDone_.size() > kWindow) recentDone_.pop_front();
        cv_.notify_all();
    }
}

BackendStats PassthroughBackend::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    BackendStats s;
    s.framesSubmitted = submitted_;
    s.framesProcessed = processed_;
    s.trackingState = "no-slam";
    s.mapping = mapping_;
    if (recentDone_.size() >= 2) {
        const double span = std::chrono::duration<double>(recentDone_.back() - recentDone_.front()).count();
        if (span > 0) s.fps = static_cast<double>(recentDone_.size() - 1) / span;
    }
    if (!recentLatency_.empty())
        s.latencyS = std::accumulate(recentLatency_.begin(), recentLatency_.end(), 0.0) /
                     static_cast<double>(recentLatency_.size());
    ChannelStats in;
    in.name = "input";
    in.tokens = submitted_;
    in.fill = slot_ ? 1 : 0;
    in.capacity = 1;
    s.channels.push_back(in);
    ProcessStats p;
    p.name = "passthrough";
    if (alive_) p.cpus = threadCpus(handle_);
    s.processes.push_back(p);
    return s;
}

kpn::Status PassthroughBackend::setAffinity(const Mapping& mapping) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!started_) return kpn::Error("passthrough: not started");
    }
    return pin(mapping);
}

kpn::Status PassthroughBackend::reconfigure(const Mapping& mapping) {
    // One worker whatever the replication count: nothing to rebuild, and
    // frames in the slot stay where they are.
    return setAffinity(mapping);
}

kpn::Status PassthroughBackend::saveMap(const std::string& path) {
    std::ostringstream out;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        out << "{\"backend\": \"passthrough\", \"slam\": false, \"frames_processed\": " << processed_
            << ", \"note\": \"no SLAM ran; this file holds no map\"}\n";
    }
    return slam::writeFileDurably(path, out.str());
}

kpn::Status PassthroughBackend::writeTrajectory(const std::string& path) {
    std::ostringstream out;
    out << "# passthrough backend: no SLAM ran, no poses were estimated\n"
        << "# one line per processed frame: timestamp [s]\n"
        << std::setprecision(9) << std::fixed;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (double t : timestamps_) out << t << "\n";
    }
    return slam::writeFileDurably(path, out.str());
}

kpn::Status PassthroughBackend::drainAndStop() {
    {
        std::unique_lock<std::mutex> lock(mutex_);
        if (!started_) return {};
        stopping_ = true;  // refuses new frames; the worker still empties the slot
        alive_ = false;
        cv_.notify_all();
    }
    if (worker_.joinable()) worker_.join();
    std::lock_guard<std::mutex> lock(mutex_);
    started_ = false;
    return {};
}

std::vector<double> PassthroughBackend::processedTimestamps() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return timestamps_;
}

}  // namespace slamd
