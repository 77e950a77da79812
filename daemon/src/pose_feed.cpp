#include "pose_feed.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <utility>

#include "kpn/log.h"

namespace slamd {

nlohmann::json toJson(const slam::SE3& Twc) {
    const auto& q = Twc.rotation();
    const auto& t = Twc.translation();
    return {{"frame", "Twc"}, {"t", {t.x(), t.y(), t.z()}}, {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json toJson(const PoseEvent& e) {
    return {{"frame_id", e.frameId},
            {"timestamp", e.timestamp},
            {"tracking", e.tracking},
            {"reset_counter", e.resetCounter},
            {"pose", e.Twc ? toJson(*e.Twc) : nlohmann::json(nullptr)}};
}

PoseFeed::PoseFeed(std::size_t capacity)
    : capacity_(capacity == 0 ? 1 : capacity), eventFd_(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {}

PoseFeed::~PoseFeed() {
    if (eventFd_ >= 0) ::close(eventFd_);
}

void PoseFeed::push(PoseEvent e) {
    {
        std::lock_guard lock(mutex_);
        queue_.push_back(std::move(e));
        while (queue_.size() > capacity_) {
            queue_.pop_front();
            ++dropped_;
        }
    }
    if (eventFd_ >= 0) {
        const uint64_t one = 1;
        (void)!::write(eventFd_, &one, sizeof one);
    }
}

std::vector<PoseEvent> PoseFeed::drain() {
    if (eventFd_ >= 0) {
        uint64_t v;
        (void)!::read(eventFd_, &v, sizeof v);
    }
    uint64_t dropped;
    std::vector<PoseEvent> out;
    {
        std::lock_guard lock(mutex_);
        out.assign(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
        queue_.clear();
        dropped = std::exchange(dropped_, 0);
    }
    if (dropped > 0)
        KPN_LOG_WARN("poses") << dropped << " frames' pose events dropped: the event loop fell more than "
                              << capacity_ << " frames behind";
    return out;
}

}  // namespace slamd
