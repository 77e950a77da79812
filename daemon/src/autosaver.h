#pragma once
// Saves the map and the trajectory while slamd runs, so that a power cut (a
// drone's battery pulled after landing) or a crash loses at most one period
// of the flight instead of all of it. The manager calls tick() from its
// timer; a save is due when the period has passed since the last one began
// and the backend processed frames since. It runs on a thread of its own, so
// the event loop (control socket, watchdog) never waits for the disk, and
// the backend holds SLAM still only while it encodes the map. One save at a
// time: one due while the previous still writes begins at a later tick. The
// files are written durably (slam/data/durable_file.h): a cut during a save
// leaves the previous one whole. A failed save (disk full) is logged, shown
// in status and tried again a period later; nothing else stops.

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "kpn/result.h"

namespace slamd {

class Autosaver {
public:
    // Writes everything (map and trajectory); runs on the saver's thread.
    using Save = std::function<kpn::Status()>;

    // periodS 0: never saves.
    Autosaver(double periodS, Save save);
    ~Autosaver();
    Autosaver(const Autosaver&) = delete;
    Autosaver& operator=(const Autosaver&) = delete;

    // `processed`: the backend's count of processed frames.
    void tick(double nowS, uint64_t processed);
    // A new period (SIGHUP), from the same thread as tick(); 0 stops saving.
    // The next save is due a new period after the last one began, or after
    // the first tick that saw a period when none has.
    void setPeriod(double periodS);
    // Waits for a save in flight; tick() starts none afterwards.
    void stop();

    struct State {
        double periodS = 0;
        uint64_t saves = 0, failures = 0;
        std::optional<double> lastOkS;  // when the last good save began
        double lastDurationS = 0;      // how long it took
        std::string lastError;         // of the last save, empty when it went well
        bool writing = false;
    };
    State state() const;

private:
    void run(double beganS);

    double periodS_;
    const Save save_;
    std::thread thread_;
    bool stopped_ = false;
    std::optional<double> lastBeganS_;
    uint64_t processedAtLast_ = 0;
    mutable std::mutex mutex_;  // guards state_ (state_.writing: a save is under way)
    State state_;
};

}  // namespace slamd
