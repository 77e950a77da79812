#include "sequence_adapter.h"

#include <memory>

#include "slam/io/sequence.h"

namespace slamd {

kpn::Result<SequenceAdapter> openReplaySequence(const std::string& path) {
    auto opened = slam::openSequence(path);
    if (!opened) return kpn::Error(opened.error()).context("replay");
    std::shared_ptr<slam::Sequence> seq(std::move(opened.value()));
    if (seq->size() == 0) return kpn::Error("replay: " + path + ": sequence has no frames");
    SequenceAdapter a;
    a.name = seq->name();
    a.size = seq->size();
    a.fps = seq->camera().fps;
    a.timestamp = [seq](std::size_t i) { return seq->timestamp(i); };
    a.image = [seq](std::size_t i) { return seq->image(i); };
    return a;
}

}  // namespace slamd
