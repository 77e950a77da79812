#pragma once
// Writing a file that has to survive a power cut (a drone's battery pulled
// after landing) in one piece: the bytes go to <path>.tmp, which is fsynced
// and renamed over <path>, and then the folder is fsynced. At every instant
// <path> is the previous complete file or the new complete one, never a
// torn one. Errors name the file and the failed step; a failure leaves no
// .tmp behind and <path> as it was. Two writers of one path at once would
// share the .tmp: callers that can overlap serialise their writes.
//
// A large file goes to storage a piece at a time (kDurableChunk bytes, each
// waited out before the next), not all at the final fsync, so that its
// progress can be seen: durableBytesWritten() counts, for the whole
// process, the bytes writeFileDurably has handed to storage and waited out.
// slamd's stop watches it to tell systemd that a long write is still going.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "kpn/result.h"

namespace slam {

kpn::Status writeFileDurably(const std::string& path, std::string_view bytes);

inline constexpr std::size_t kDurableChunk = std::size_t{8} << 20;

// Monotonic; thread-safe. Includes bytes of writes that failed later.
uint64_t durableBytesWritten();

}  // namespace slam
