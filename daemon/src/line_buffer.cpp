#include "line_buffer.h"

namespace slamd {

std::vector<LineBuffer::Item> LineBuffer::feed(const char* data, std::size_t n) {
    std::vector<Item> out;
    for (std::size_t i = 0; i < n; ++i) {
        const char c = data[i];
        if (c == '\n') {
            if (!discarding_) {
                if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
                out.push_back({std::move(buf_), false});
            }
            buf_.clear();
            discarding_ = false;
            continue;
        }
        if (discarding_) continue;
        if (buf_.size() >= max_) {
            out.push_back({{}, true});
            buf_.clear();
            discarding_ = true;
            continue;
        }
        buf_.push_back(c);
    }
    return out;
}

}  // namespace slamd
