#pragma once
// Writing a file that has to survive a power cut (a drone's battery pulled
// after landing) in one piece: the bytes go to <path>.tmp, which is fsynced
// and renamed over <path>, and then the folder is fsynced. At every instant
// <path> is the previous complete file or the new complete one, never a
// torn one. Errors name the file and the failed step; a failure leaves no
// .tmp behind and <path> as it was. Two writers of one path at once would
// share the .tmp: callers that can overlap serialise their writes.

#include <string>
#include <string_view>

#include "kpn/result.h"

namespace slam {

kpn::Status writeFileDurably(const std::string& path, std::string_view bytes);

}  // namespace slam
