#include "kpn/process.h"

#include "kpn/port_base.h"

namespace kpn {

Process::Process() = default;

Process::~Process() = default;

InPortBase* Process::input(std::string_view name) const {
    for (InPortBase* p : inputs_) {
        if (p->name() == name) return p;
    }
    return nullptr;
}

OutPortBase* Process::output(std::string_view name) const {
    for (OutPortBase* p : outputs_) {
        if (p->name() == name) return p;
    }
    return nullptr;
}

}  // namespace kpn
