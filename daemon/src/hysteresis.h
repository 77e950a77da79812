#pragma once
// A boolean that follows a requested value only after the request has held
// for a set time, in the manner of PX4's systemlib::Hysteresis. Time is
// passed in (seconds, monotonic), so tests drive it with a fake clock.
// Thread-compatible value type.

namespace slamd {

class Hysteresis {
public:
    explicit Hysteresis(bool initial = false) : state_(initial), requested_(initial) {}

    void setTimeFromFalse(double s) { fromFalseS_ = s; }
    void setTimeFromTrue(double s) { fromTrueS_ = s; }

    bool state() const { return state_; }
    // Resets to `state` with no pending change.
    void reset(bool state) { state_ = requested_ = state; }

    void update(bool requested, double nowS);
    // Seconds the pending request has held (0 when none is pending).
    double pendingFor(double nowS) const;

private:
    bool state_;
    bool requested_;
    double sinceS_ = 0.0;
    double fromFalseS_ = 0.0;
    double fromTrueS_ = 0.0;
};

}  // namespace slamd
