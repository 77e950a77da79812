#pragma once
// Type-erased view of a process port, so that a Graph (and a topology file)
// can connect ports by name and the replication transform can build
// distributors and collectors for any token type. The typed ports are
// InPort<T> and OutPort<T> (port.h).
//
// A port belongs to one Process and registers itself with it on
// construction; it is connected at most once, from outside, before the graph
// starts. Thread-safety: connect before start (one thread); afterwards a port
// is used only by its owner's thread.

#include <memory>
#include <string>
#include <typeindex>

#include "kpn/channel_base.h"
#include "kpn/channel_options.h"
#include "kpn/result.h"

namespace kpn {

class Process;

class PortBase {
public:
    PortBase(const PortBase&) = delete;
    PortBase& operator=(const PortBase&) = delete;
    virtual ~PortBase();

    const std::string& name() const { return name_; }
    Process& owner() const { return owner_; }
    // "<process>.<port>", for messages and channel names.
    std::string fullName() const;
    bool connected() const { return connected_; }
    std::type_index tokenType() const { return type_; }
    std::string tokenTypeName() const;  // demangled

protected:
    PortBase(Process& owner, std::string name, std::type_index type);
    std::atomic<std::uint64_t>* ownerBlockedCounter() const;
    void markConnected() { connected_ = true; }

private:
    Process& owner_;
    std::string name_;
    std::type_index type_;
    bool connected_ = false;
};

class InPortBase : public PortBase {
public:
    // A process with one input "in" and n outputs "out0".."out<n-1>" that
    // forwards token k to output k mod n.
    virtual std::unique_ptr<Process> makeDistributor(int n) const = 0;
    // Called by the graph when the owner's run() returns.
    virtual void abandon() = 0;

protected:
    InPortBase(Process& owner, std::string name, std::type_index type);
};

class OutPortBase : public PortBase {
public:
    // Connects this port to `in` through a new channel. Errors (already
    // connected, token types differ, capacity 0) name both ports.
    virtual Result<std::shared_ptr<ChannelBase>> connectTo(InPortBase& in,
                                                           const ChannelOptions& options) = 0;
    // A process with n inputs "in0".."in<n-1>" and one output "out" that
    // reads them round-robin, restoring the order a distributor split.
    virtual std::unique_ptr<Process> makeCollector(int n) const = 0;
    // End of stream. Called by the graph when the owner's run() returns.
    virtual void close() = 0;

protected:
    OutPortBase(Process& owner, std::string name, std::type_index type);
    // Shared checks of connectTo(); an error, or success.
    Status checkConnectable(const InPortBase& in, const ChannelOptions& options) const;
};

}  // namespace kpn
