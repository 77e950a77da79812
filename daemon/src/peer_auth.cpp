#include "peer_auth.h"

#include <grp.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "kpn/log.h"

namespace slamd {

kpn::Result<PeerCredentials> peerCredentials(int fd) {
    ucred cred{};
    socklen_t len = sizeof cred;
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) < 0)
        return kpn::Error(std::string("SO_PEERCRED: ") + std::strerror(errno));
    return PeerCredentials{cred.pid, cred.uid, cred.gid};
}

AccessPolicy AccessPolicy::standard(const std::string& group) {
    AccessPolicy p;
    p.uids = {0, ::getuid()};
    if (!group.empty()) {
        std::vector<char> buf(16384);
        struct group grp {};
        struct group* found = nullptr;
        if (::getgrnam_r(group.c_str(), &grp, buf.data(), buf.size(), &found) == 0 && found)
            p.gids.insert(found->gr_gid);
        else
            KPN_LOG_INFO("control") << "group '" << group << "' does not exist; control only for root and uid "
                                    << ::getuid();
    }
    return p;
}

bool AccessPolicy::permitsControl(const PeerCredentials& peer) const {
    if (uids.count(peer.uid)) return true;
    if (gids.empty()) return false;
    if (gids.count(peer.gid)) return true;
    std::vector<char> buf(16384);
    passwd pw{};
    passwd* found = nullptr;
    if (::getpwuid_r(peer.uid, &pw, buf.data(), buf.size(), &found) != 0 || !found) return false;
    int n = 64;
    std::vector<gid_t> groups(static_cast<std::size_t>(n));
    if (::getgrouplist(found->pw_name, found->pw_gid, groups.data(), &n) < 0) {
        groups.resize(static_cast<std::size_t>(n));
        if (::getgrouplist(found->pw_name, found->pw_gid, groups.data(), &n) < 0) return false;
    }
    groups.resize(static_cast<std::size_t>(n));
    for (gid_t g : groups)
        if (gids.count(g)) return true;
    return false;
}

}  // namespace slamd
