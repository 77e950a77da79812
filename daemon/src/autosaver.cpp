#include "autosaver.h"

#include <chrono>

#include "kpn/log.h"

namespace slamd {

Autosaver::Autosaver(double periodS, Save save) : periodS_(periodS), save_(std::move(save)) {
    state_.periodS = periodS;
}

Autosaver::~Autosaver() { stop(); }

void Autosaver::tick(double nowS, uint64_t processed) {
    if (periodS_ <= 0 || stopped_ || state().writing) return;
    if (thread_.joinable()) thread_.join();  // the previous save, finished (or logging that it did)
    // The first period counts from the first tick, as from the start.
    if (!lastBeganS_) lastBeganS_ = nowS;
    // Nothing new since a good save: nothing to write (the drone waits on
    // the ground, the camera is unplugged). A failed one is tried again.
    const bool failed = !state().lastError.empty();
    if (nowS - *lastBeganS_ < periodS_ || (processed == processedAtLast_ && !failed)) return;
    lastBeganS_ = nowS;
    processedAtLast_ = processed;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        state_.writing = true;
    }
    thread_ = std::thread(&Autosaver::run, this, nowS);
}

void Autosaver::setPeriod(double periodS) {
    periodS_ = periodS;
    std::lock_guard<std::mutex> lock(mutex_);
    state_.periodS = periodS;
}

void Autosaver::run(double beganS) {
    const auto t0 = std::chrono::steady_clock::now();
    const kpn::Status st = save_();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double periodS = 0;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        periodS = state_.periodS;  // periodS_ belongs to the ticking thread (setPeriod)
        ++state_.saves;
        state_.writing = false;
        state_.lastDurationS = took;
        if (st) {
            state_.lastOkS = beganS;
            state_.lastError.clear();
        } else {
            ++state_.failures;
            state_.lastError = st.error().message;
        }
    }
    if (st)
        KPN_LOG_DEBUG("autosave") << "map and trajectory saved in " << took * 1e3 << " ms";
    else
        KPN_LOG_WARN("autosave") << st.error().message << "; trying again in " << periodS << " s";
}

void Autosaver::stop() {
    stopped_ = true;
    if (thread_.joinable()) thread_.join();
}

Autosaver::State Autosaver::state() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return state_;
}

}  // namespace slamd
