#pragma once
// kpn-demo's processes: a frame source, a replicable checksum stage whose
// replicas pass a running checksum around their ring in frame order (the
// shape of SLAM tracking: parallel work per frame, then a short sequential
// step that needs the previous frame's result), and a verifying sink.

#include <cstdint>
#include <memory>
#include <vector>

#include "kpn/port.h"
#include "kpn/process.h"
#include "kpn/process_registry.h"

namespace kpn::demo {

struct Frame {
    std::int64_t index = 0;
    std::vector<std::uint8_t> pixels;
};

struct Checked {
    std::int64_t index = 0;
    std::uint64_t running = 0;  // checksum of frames 0..index, in order
};

// The value frame `index` holds; the same function the verifier uses.
std::vector<std::uint8_t> framePixels(std::int64_t index, std::size_t pixels);
// Parallel part: `rounds` passes of FNV-1a over the pixels.
std::uint64_t frameHash(const std::vector<std::uint8_t>& pixels, int rounds);
// Sequential part.
std::uint64_t combine(std::uint64_t running, std::uint64_t hash);

class FrameSource : public Process {
public:
    FrameSource(std::int64_t count, std::size_t pixels) : count_(count), pixels_(pixels) {}
    OutPort<std::unique_ptr<Frame>> out{*this, "out"};
    void run() override;

private:
    std::int64_t count_;
    std::size_t pixels_;
};

class Checksum : public Process {
public:
    explicit Checksum(int rounds) : rounds_(rounds) {}
    InPort<std::unique_ptr<Frame>> in{*this, "in"};
    OutPort<Checked> out{*this, "out"};
    InPort<std::uint64_t> ringIn{*this, "ring_in"};
    OutPort<std::uint64_t> ringOut{*this, "ring_out"};
    void run() override;

private:
    int rounds_;
};

// Checks frames arrive in order (throws, failing the graph, otherwise) and
// keeps the running checksums for main() to compare with a single-threaded
// recomputation after the run, which keeps the sink cheap.
class Collect : public Process {
public:
    InPort<Checked> in{*this, "in"};
    void run() override;
    const std::vector<std::uint64_t>& running() const { return running_; }

private:
    std::vector<std::uint64_t> running_;
};

// What a single process would have computed for frames 0..count-1.
std::vector<std::uint64_t> referenceRunning(std::int64_t count, std::size_t pixels, int rounds);

// Registers "frames", "checksum" (ring ports ring_out/ring_in) and "collect".
Status registerDemoTypes(ProcessRegistry& registry);

}  // namespace kpn::demo
