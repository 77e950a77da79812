#include "demo_processes.h"

#include <stdexcept>
#include <string>

namespace kpn::demo {

std::vector<std::uint8_t> framePixels(std::int64_t index, std::size_t pixels) {
    std::vector<std::uint8_t> p(pixels);
    std::uint32_t x = static_cast<std::uint32_t>(index) * 2654435761u + 1u;
    for (std::uint8_t& v : p) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        v = static_cast<std::uint8_t>(x);
    }
    return p;
}

std::uint64_t frameHash(const std::vector<std::uint8_t>& pixels, int rounds) {
    std::uint64_t h = 1469598103934665603ull;
    for (int r = 0; r < rounds; ++r) {
        for (std::uint8_t v : pixels) h = (h ^ v) * 1099511628211ull;
    }
    return h;
}

std::uint64_t combine(std::uint64_t running, std::uint64_t hash) {
    return (running ^ hash) * 0x9E3779B97F4A7C15ull + 1;
}

void FrameSource::run() {
    for (std::int64_t k = 0; k < count_; ++k) {
        auto f = std::make_unique<Frame>();
        f->index = k;
        f->pixels = framePixels(k, pixels_);
        if (!out.write(std::move(f))) return;
    }
}

void Checksum::run() {
    while (std::optional<std::unique_ptr<Frame>> frame = in.read()) {
        const std::int64_t k = (*frame)->index;
        const std::uint64_t hash = frameHash((*frame)->pixels, rounds_);  // in parallel
        std::uint64_t running = 0;
        if (k > 0) {  // wait for frame k-1's result from the previous replica
            std::optional<std::uint64_t> prev = ringIn.read();
            if (!prev) return;
            running = *prev;
        }
        running = combine(running, hash);
        if (!ringOut.write(running)) return;
        if (!out.write(Checked{k, running})) return;
    }
}

void Collect::run() {
    while (std::optional<Checked> c = in.read()) {
        const auto due = static_cast<std::int64_t>(running_.size());
        if (c->index != due) {
            throw std::runtime_error("frame " + std::to_string(c->index) + " arrived where frame " +
                                     std::to_string(due) + " was due");
        }
        running_.push_back(c->running);
    }
}

std::vector<std::uint64_t> referenceRunning(std::int64_t count, std::size_t pixels, int rounds) {
    std::vector<std::uint64_t> out;
    std::uint64_t running = 0;
    for (std::int64_t k = 0; k < count; ++k) {
        running = combine(running, frameHash(framePixels(k, pixels), rounds));
        out.push_back(running);
    }
    return out;
}

Status registerDemoTypes(ProcessRegistry& registry) {
    using Made = Result<std::unique_ptr<Process>>;
    Status s = registry.add("frames", [](const ProcessSpec& spec, int) -> Made {
        Result<std::int64_t> count = spec.intParam("count", 1000);
        if (!count) return count.error();
        Result<std::int64_t> px = spec.intParam("pixels", 4096);
        if (!px) return px.error();
        return std::unique_ptr<Process>(
            std::make_unique<FrameSource>(*count, static_cast<std::size_t>(*px)));
    });
    if (!s) return s;
    s = registry.add(
        "checksum",
        [](const ProcessSpec& spec, int) -> Made {
            Result<std::int64_t> r = spec.intParam("rounds", 4);
            if (!r) return r.error();
            return std::unique_ptr<Process>(std::make_unique<Checksum>(static_cast<int>(*r)));
        },
        {.ringOut = "ring_out", .ringIn = "ring_in"});
    if (!s) return s;
    return registry.add("collect", [](const ProcessSpec&, int) -> Made {
        return std::unique_ptr<Process>(std::make_unique<Collect>());
    });
}

}  // namespace kpn::demo
