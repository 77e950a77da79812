#pragma once
// Typed process ports. Declare them as members of a Process:
//
//   class Square : public kpn::Process {
//       kpn::InPort<int> in_{*this, "in"};
//       kpn::OutPort<int> out_{*this, "out"};
//       void run() override {
//           while (auto x = in_.read()) {
//               if (!out_.write(*x * *x)) return;
//           }
//       }
//   };
//
// Ports are wired from outside by a Graph; reading or writing a port that was
// never connected throws std::logic_error (the graph reports it as an error
// of the owning process; Graph::start() refuses unconnected ports anyway).
// Thread-safety: bound to the owning process's thread once the graph runs.

#include <optional>
#include <stdexcept>
#include <string>
#include <typeindex>

#include "kpn/endpoints.h"
#include "kpn/port_base.h"

namespace kpn {

template <typename T>
class Distributor;
template <typename T>
class Collector;

template <typename T>
class InPort final : public InPortBase {
public:
    InPort(Process& owner, std::string name) : InPortBase(owner, std::move(name), typeid(T)) {}

    // Blocks while the FIFO is empty; an empty optional is end of stream or
    // cancellation (status() tells which).
    std::optional<T> read() {
        requireConnected();
        return reader_.read();
    }
    ChannelStatus read(T& out) {
        requireConnected();
        return reader_.read(out);
    }
    ChannelStatus status() const { return reader_.status(); }

    void attach(Reader<T> reader) {
        reader_ = std::move(reader);
        reader_.setBlockedCounter(ownerBlockedCounter());
        markConnected();
    }

    std::unique_ptr<Process> makeDistributor(int n) const override;
    void abandon() override { reader_.abandon(); }

private:
    void requireConnected() const {
        if (!reader_.valid()) throw std::logic_error("port " + fullName() + " is not connected");
    }

    Reader<T> reader_;
};

template <typename T>
class OutPort final : public OutPortBase {
public:
    OutPort(Process& owner, std::string name) : OutPortBase(owner, std::move(name), typeid(T)) {}

    // Blocks while the FIFO is full. True when the token was queued; false
    // when the graph was cancelled or the reader finished (the token is
    // dropped and the process should return from run()).
    bool write(T token) {
        requireConnected();
        last_ = writer_.write(std::move(token));
        return last_ == ChannelStatus::Ok;
    }
    ChannelStatus status() const { return last_; }

    void attach(Writer<T> writer) {
        writer_ = std::move(writer);
        writer_.setBlockedCounter(ownerBlockedCounter());
        markConnected();
    }

    Result<std::shared_ptr<ChannelBase>> connectTo(InPortBase& in,
                                                   const ChannelOptions& options) override {
        if (Status s = checkConnectable(in, options); !s) return s.error();
        auto* typed = dynamic_cast<InPort<T>*>(&in);
        if (!typed) return Error("cannot connect " + fullName() + " to " + in.fullName());
        auto ends =
            makeChannel<T>(fullName() + "->" + in.fullName(), options.capacity, options.strategy);
        attach(std::move(ends.writer));
        typed->attach(std::move(ends.reader));
        return ends.channel;
    }

    std::unique_ptr<Process> makeCollector(int n) const override;
    void close() override { writer_.close(); }

private:
    void requireConnected() const {
        if (!writer_.valid()) throw std::logic_error("port " + fullName() + " is not connected");
    }

    Writer<T> writer_;
    ChannelStatus last_ = ChannelStatus::Ok;
};

}  // namespace kpn

// Distributor<T> and Collector<T> are themselves processes with typed ports;
// the ports' factories above are defined there.
#include "kpn/replication_nodes.h"
