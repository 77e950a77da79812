#pragma once
// The two helper processes of the replication transform (Graph::addReplicated):
// a Distributor<T> deals its input round-robin to n replicas, a Collector<T>
// reads the replicas' outputs in the same round-robin order, so the merged
// stream is exactly the stream one process would have produced, provided each
// replica emits exactly one token per output port for each token it takes.
// Thread-safety: as Process.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "kpn/port.h"
#include "kpn/process.h"

namespace kpn {

template <typename T>
class Distributor final : public Process {
public:
    explicit Distributor(int n) {
        for (int i = 0; i < n; ++i) {
            outs_.push_back(std::make_unique<OutPort<T>>(*this, "out" + std::to_string(i)));
        }
    }

    void run() override {
        const std::size_t n = outs_.size();
        for (std::size_t k = 0;; k = (k + 1) % n) {
            std::optional<T> token = in_.read();
            if (!token) return;
            if (!outs_[k]->write(std::move(*token))) return;
        }
    }

private:
    InPort<T> in_{*this, "in"};
    std::vector<std::unique_ptr<OutPort<T>>> outs_;
};

template <typename T>
class Collector final : public Process {
public:
    explicit Collector(int n) {
        for (int i = 0; i < n; ++i) {
            ins_.push_back(std::make_unique<InPort<T>>(*this, "in" + std::to_string(i)));
        }
    }

    void run() override {
        const std::size_t n = ins_.size();
        for (std::size_t k = 0;; k = (k + 1) % n) {
            std::optional<T> token = ins_[k]->read();
            if (!token) {
                if (ins_[k]->status() == ChannelStatus::EndOfStream) checkOthersEnded(k);
                return;
            }
            if (!out_.write(std::move(*token))) return;
        }
    }

private:
    // A replica that emitted more tokens than it took would silently reorder
    // the stream; make the broken contract loud instead.
    void checkOthersEnded(std::size_t ended) {
        for (std::size_t i = 0; i < ins_.size(); ++i) {
            if (i == ended) continue;
            if (ins_[i]->read()) {
                throw std::runtime_error(
                    "replica output " + ins_[i]->fullName() + " has a token after " +
                    ins_[ended]->fullName() +
                    " ended: each replica must emit exactly one token per port per input token");
            }
        }
    }

    std::vector<std::unique_ptr<InPort<T>>> ins_;
    OutPort<T> out_{*this, "out"};
};

template <typename T>
std::unique_ptr<Process> InPort<T>::makeDistributor(int n) const {
    return std::make_unique<Distributor<T>>(n);
}

template <typename T>
std::unique_ptr<Process> OutPort<T>::makeCollector(int n) const {
    return std::make_unique<Collector<T>>(n);
}

}  // namespace kpn
