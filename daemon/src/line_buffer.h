#pragma once
// Splits a byte stream into lines of at most `maxLine` bytes. A longer line
// is reported once as oversized and its bytes are discarded up to the next
// newline, so one bad request neither grows memory nor desynchronises the
// stream. Thread-compatible.

#include <cstddef>
#include <string>
#include <vector>

namespace slamd {

class LineBuffer {
public:
    struct Item {
        std::string line;
        bool oversized = false;  // `line` is empty then
    };

    explicit LineBuffer(std::size_t maxLine) : max_(maxLine) {}
    std::vector<Item> feed(const char* data, std::size_t n);

private:
    std::size_t max_;
    std::string buf_;
    bool discarding_ = false;
};

}  // namespace slamd
