#pragma once
// Who may change things over the control socket: root, the daemon's own user
// and members of the configured group (`slam`). The peer is identified by
// SO_PEERCRED, which the kernel fills in at connect() time and a client
// cannot forge; group membership includes supplementary groups
// (getgrouplist). Anyone who can connect may read status. Thread-compatible.

#include <sys/types.h>

#include <set>
#include <string>

#include "kpn/result.h"

namespace slamd {

struct PeerCredentials {
    pid_t pid = 0;
    uid_t uid = 0;
    gid_t gid = 0;
};

kpn::Result<PeerCredentials> peerCredentials(int fd);

struct AccessPolicy {
    std::set<uid_t> uids;
    std::set<gid_t> gids;

    // root, getuid() and, when it exists, `group`.
    static AccessPolicy standard(const std::string& group);
    bool permitsControl(const PeerCredentials& peer) const;
};

}  // namespace slamd
