#include "hysteresis.h"

namespace slamd {

void Hysteresis::update(bool requested, double nowS) {
    if (requested != requested_) {
        requested_ = requested;
        sinceS_ = nowS;
    }
    if (requested_ == state_) return;
    const double need = state_ ? fromTrueS_ : fromFalseS_;
    if (nowS - sinceS_ >= need) state_ = requested_;
}

double Hysteresis::pendingFor(double nowS) const {
    return requested_ != state_ ? nowS - sinceS_ : 0.0;
}

}  // namespace slamd
