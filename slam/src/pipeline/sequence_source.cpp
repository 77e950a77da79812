#include <chrono>
#include <thread>

#include "slam/io/sequence.h"
#include "slam/pipeline/frame_source.h"

namespace slam {
namespace {

class SequenceSource final : public FrameSource {
public:
    SequenceSource(const Sequence& seq, bool paced, size_t maxFrames)
        : seq_(seq), paced_(paced), count_(maxFrames ? std::min(maxFrames, seq.size()) : seq.size()) {}

    void awaitNext() override {
        if (!paced_ || awaited_ || next_ >= count_) return;
        if (next_ == 0) start_ = std::chrono::steady_clock::now();
        const double due = seq_.timestamp(next_) - seq_.timestamp(0);
        std::this_thread::sleep_until(start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                   std::chrono::duration<double>(due)));
        awaited_ = true;
    }

    std::optional<kpn::Result<SourceFrame>> next() override {
        if (next_ >= count_) return std::nullopt;
        awaitNext();
        awaited_ = false;
        const size_t i = next_++;
        auto img = seq_.image(i);
        if (!img) return kpn::Result<SourceFrame>(img.error());
        return kpn::Result<SourceFrame>(SourceFrame{i, seq_.timestamp(i), std::move(*img)});
    }

private:
    const Sequence& seq_;
    bool paced_;
    size_t count_;
    size_t next_ = 0;
    bool awaited_ = false;  // the pacing wait for next_ is done
    std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::unique_ptr<FrameSource> makeSequenceSource(const Sequence& sequence, bool paced, size_t maxFrames) {
    return std::make_unique<SequenceSource>(sequence, paced, maxFrames);
}

}  // namespace slam
