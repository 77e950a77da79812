#include "pose_feed.h"

#include <sys/eventfd.h>
#include <unistd.h>

namespace slamd {

nlohmann::json toJson(const PoseEvent& e) {
    nlohmann::json pose = nullptr;
    if (e.Twc) {
        const auto& q = e.Twc->rotation();
        const auto& t = e.Twc->translation();
        pose = {{"frame", "Twc"}, {"t", {t.x(), t.y(), t.z()}}, {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
    }
    return {{"frame_id", e.frameId},
            {"timestamp", e.timestamp},
            {"tracking", e.tracking},
            {"reset_counter", e.resetCounter},
            {"pose", pose}};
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
    std::lock_guard lock(mutex_);
    std::vector<PoseEvent> out(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
    queue_.clear();
    return out;
}

uint64_t PoseFeed::dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
}

}  // namespace slamd
