#include "kpn/port_base.h"

#include <cxxabi.h>

#include <cstdlib>
#include <memory>

#include "kpn/process.h"

namespace kpn {

PortBase::PortBase(Process& owner, std::string name, std::type_index type)
    : owner_(owner), name_(std::move(name)), type_(type) {}

PortBase::~PortBase() = default;

std::string PortBase::fullName() const {
    return owner_.name() + "." + name_;
}

std::string PortBase::tokenTypeName() const {
    int status = 0;
    std::unique_ptr<char, void (*)(void*)> demangled(
        abi::__cxa_demangle(type_.name(), nullptr, nullptr, &status), std::free);
    return status == 0 && demangled ? std::string(demangled.get()) : std::string(type_.name());
}

std::atomic<std::uint64_t>* PortBase::ownerBlockedCounter() const {
    return &owner_.blockedNs_;
}

InPortBase::InPortBase(Process& owner, std::string name, std::type_index type)
    : PortBase(owner, std::move(name), type) {
    owner.inputs_.push_back(this);
}

OutPortBase::OutPortBase(Process& owner, std::string name, std::type_index type)
    : PortBase(owner, std::move(name), type) {
    owner.outputs_.push_back(this);
}

Status OutPortBase::checkConnectable(const InPortBase& in, const ChannelOptions& options) const {
    if (connected()) return Error("port " + fullName() + " is already connected");
    if (in.connected()) return Error("port " + in.fullName() + " is already connected");
    if (tokenType() != in.tokenType()) {
        return Error("cannot connect " + fullName() + " (tokens of type " + tokenTypeName() +
                     ") to " + in.fullName() + " (tokens of type " + in.tokenTypeName() + ")");
    }
    if (options.capacity == 0) {
        return Error("channel " + fullName() + "->" + in.fullName() +
                     ": capacity must be >= 1 token");
    }
    return Status::success();
}

}  // namespace kpn
