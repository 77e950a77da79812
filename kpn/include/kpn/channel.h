#pragma once
// Channel<T>: a bounded FIFO of move-only tokens between exactly one writer
// and one reader. Create one with makeChannel<T>(), which hands out the only
// Writer<T> and the only Reader<T> (see endpoints.h); the channel itself is
// shared by its two endpoints and whoever monitors it (a Graph).
//
// Tokens are moved in and moved out, never copied: T only needs to be move
// constructible (std::unique_ptr<Frame>, std::shared_ptr<const Map>, int).
// Thread-safety: as ChannelBase.

#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <type_traits>
#include <utility>

#include "kpn/channel_base.h"

namespace kpn {

template <typename T>
class Writer;
template <typename T>
class Reader;

template <typename T>
class Channel final : public ChannelBase {
    static_assert(std::is_move_constructible_v<T>, "kpn::Channel tokens must be movable");

public:
    Channel(std::string name, std::size_t capacity, WaitStrategy strategy)
        : ChannelBase(std::move(name), capacity, strategy), slots_(new Slot[slotCount()]) {}

    // Tokens still queued (never read) are destroyed with the channel.
    ~Channel() override {
        for (std::uint64_t s = queuedBegin(); s != queuedEnd(); ++s) slot(s)->~T();
    }

private:
    friend class Writer<T>;
    friend class Reader<T>;

    ChannelStatus push(T&& token, std::atomic<std::uint64_t>* blockedNs) {
        std::uint64_t slot = 0;
        const ChannelStatus s = beginWrite(&slot, blockedNs);
        if (s != ChannelStatus::Ok) return s;
        ::new (static_cast<void*>(this->slot(slot))) T(std::move(token));
        endWrite(slot);
        return ChannelStatus::Ok;
    }

    ChannelStatus pop(std::optional<T>* out, std::atomic<std::uint64_t>* blockedNs) {
        std::uint64_t slot = 0;
        const ChannelStatus s = beginRead(&slot, blockedNs);
        if (s != ChannelStatus::Ok) return s;
        // Raw storage rather than std::optional: taking an int or pointer out
        // then writes nothing back into the slot's cache line.
        T* cell = this->slot(slot);
        out->emplace(std::move(*cell));
        cell->~T();
        endRead(slot);
        return ChannelStatus::Ok;
    }

    struct Slot {
        alignas(T) unsigned char bytes[sizeof(T)];
    };
    T* slot(std::uint64_t s) {
        // Through void*: the bytes are aligned for T (alignas above), which
        // -Wcast-align cannot see on strict-alignment targets (armhf).
        return std::launder(static_cast<T*>(static_cast<void*>(slots_[slotIndex(s)].bytes)));
    }

    std::unique_ptr<Slot[]> slots_;
};

}  // namespace kpn
