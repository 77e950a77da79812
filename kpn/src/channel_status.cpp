#include "kpn/channel_status.h"

namespace kpn {

const char* toString(ChannelStatus status) {
    switch (status) {
        case ChannelStatus::Ok:
            return "ok";
        case ChannelStatus::EndOfStream:
            return "end of stream";
        case ChannelStatus::Cancelled:
            return "cancelled";
        case ChannelStatus::ReaderGone:
            return "reader gone";
    }
    return "?";
}

}  // namespace kpn
