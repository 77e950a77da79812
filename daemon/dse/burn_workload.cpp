#include "dse/burn_workload.h"

#include <pthread.h>
#include <sched.h>

#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>

namespace dse {

namespace {

// Bounded FIFO of frame numbers; close() wakes every waiter and makes
// push/pop fail so that stop() never hangs on a full or empty queue.
class FrameQueue {
public:
    explicit FrameQueue(size_t capacity) : capacity_(capacity) {}

    bool push(long long frame) {
        std::unique_lock<std::mutex> lock(mutex_);
        notFull_.wait(lock, [&] { return closed_ || items_.size() < capacity_; });
        if (closed_) return false;
        items_.push_back(frame);
        notEmpty_.notify_one();
        return true;
    }
    std::optional<long long> pop() {
        std::unique_lock<std::mutex> lock(mutex_);
        notEmpty_.wait(lock, [&] { return closed_ || !items_.empty(); });
        if (closed_) return std::nullopt;
        const long long f = items_.front();
        items_.pop_front();
        notFull_.notify_one();
        return f;
    }
    void close() {
        std::lock_guard<std::mutex> lock(mutex_);
        closed_ = true;
        notEmpty_.notify_all();
        notFull_.notify_all();
    }

private:
    size_t capacity_;
    std::mutex mutex_;
    std::condition_variable notEmpty_, notFull_;
    std::deque<long long> items_;
    bool closed_ = false;
};

}  // namespace

struct BurnWorkload::Instance {
    Stage* stage = nullptr;
    int replica = 0;
    int cpu = 0;
    std::unique_ptr<FrameQueue> input;  // null for the source stage
};

struct BurnWorkload::Stage {
    std::string process;
    bool keyframesOnly = false;  // consumes keyframes only (LM, LC)
    bool lastPerFrame = false;   // its output is a finished frame
    long long iterationsPerFrame = 0;
    long long iterationsPerKeyframe = 0;
    std::vector<std::unique_ptr<Instance>> replicas;
    Stage* next = nullptr;
};

BurnWorkload::BurnWorkload(ServiceTimes times, WorkloadConfig config)
    : times_(std::move(times)), config_(config) {}

BurnWorkload::~BurnWorkload() { stop(); }

bool BurnWorkload::isKeyframe(long long frame, double ratio) {
    return std::floor(static_cast<double>(frame + 1) * ratio) >
           std::floor(static_cast<double>(frame) * ratio);
}

unsigned BurnWorkload::burn(long long iterations, const std::atomic<bool>& stop) {
    unsigned x = 2463534242u;
    for (long long i = 0; i < iterations; ++i) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        if ((i & 0xFFFF) == 0 && stop.load(std::memory_order_relaxed)) break;
    }
    return x;
}

kpn::Status BurnWorkload::start(const Mapping& mapping, FrameCallback onFrame) {
    stop();
    stop_ = false;
    onFrame_ = std::move(onFrame);
    stages_.clear();
    for (const auto& inst : mapping.instances) {
        auto cost = times_.processes.find(inst.process);
        if (cost == times_.processes.end())
            return kpn::Error("mapping '" + mapping.name + "': process '" + inst.process +
                              "' has no service times");
        Stage* stage = nullptr;
        for (auto& s : stages_)
            if (s->process == inst.process) stage = s.get();
        if (!stage) {
            stages_.push_back(std::make_unique<Stage>());
            stage = stages_.back().get();
            stage->process = inst.process;
            stage->keyframesOnly = cost->second.msPerFrame <= 0.0;
            stage->iterationsPerFrame =
                std::llround(cost->second.msPerFrame * config_.iterationsPerMs);
            stage->iterationsPerKeyframe =
                std::llround(cost->second.msPerKeyframe * config_.iterationsPerMs);
        }
        auto r = std::make_unique<Instance>();
        r->stage = stage;
        r->replica = static_cast<int>(stage->replicas.size());
        r->cpu = inst.cpu;
        stage->replicas.push_back(std::move(r));
    }
    if (stages_.empty() || stages_.front()->keyframesOnly)
        return kpn::Error("mapping '" + mapping.name + "': the first stage must handle every frame");
    for (size_t i = 0; i + 1 < stages_.size(); ++i) stages_[i]->next = stages_[i + 1].get();
    for (size_t i = 0; i < stages_.size(); ++i)
        stages_[i]->lastPerFrame =
            !stages_[i]->keyframesOnly && (!stages_[i]->next || stages_[i]->next->keyframesOnly);
    for (size_t i = 1; i < stages_.size(); ++i)
        for (auto& r : stages_[i]->replicas)
            r->input = std::make_unique<FrameQueue>(static_cast<size_t>(config_.queueCapacity));

    for (auto& stage : stages_) {
        for (auto& r : stage->replicas) {
            Instance* inst = r.get();
            threads_.emplace_back([this, inst] { runInstance(*inst); });
            if (!config_.pin) continue;
            cpu_set_t set;
            CPU_ZERO(&set);
            CPU_SET(inst->cpu, &set);
            const int err = pthread_setaffinity_np(threads_.back().native_handle(), sizeof(set), &set);
            if (err != 0) {
                stop();
                return kpn::Error("pinning " + stage->process + " replica " +
                                  std::to_string(inst->replica) + " to cpu " +
                                  std::to_string(inst->cpu) + ": " + std::strerror(err));
            }
        }
    }
    return kpn::Status::success();
}

void BurnWorkload::runInstance(Instance& inst) {
    Stage& stage = *inst.stage;
    const int n = static_cast<int>(stage.replicas.size());
    long long produced = inst.replica;  // source stage: frames replica, replica + n, ...
    while (!stop_.load()) {
        long long frame = 0;
        if (inst.input) {
            auto f = inst.input->pop();
            if (!f) return;
            frame = *f;
        } else {
            frame = produced;
            produced += n;
        }
        const bool keyframe = isKeyframe(frame, times_.keyframeRatio);
        long long work = stage.keyframesOnly ? 0 : stage.iterationsPerFrame;
        if (keyframe) work += stage.iterationsPerKeyframe;
        sink_.fetch_add(burn(work, stop_), std::memory_order_relaxed);
        if (stop_.load()) return;
        if (stage.lastPerFrame && onFrame_) onFrame_();
        Stage* next = stage.next;
        if (!next || (next->keyframesOnly && !keyframe)) continue;
        // Keyframe stages share keyframes round-robin by keyframe index.
        const long long index =
            next->keyframesOnly
                ? static_cast<long long>(std::floor(static_cast<double>(frame) * times_.keyframeRatio))
                : frame;
        const size_t target = static_cast<size_t>(index % static_cast<long long>(next->replicas.size()));
        if (!next->replicas[target]->input->push(frame)) return;
    }
}

void BurnWorkload::stop() {
    stop_ = true;
    for (auto& stage : stages_)
        for (auto& r : stage->replicas)
            if (r->input) r->input->close();
    for (auto& t : threads_)
        if (t.joinable()) t.join();
    threads_.clear();
}

}  // namespace dse
