#pragma once
// The Unix stream socket for status and control: one JSON object per line
// each way (docs/protocol.md). Non-blocking, every client on the daemon's
// one EventLoop; a client that sends garbage gets an error reply, one that
// stops reading while watching is disconnected once 1 MiB is queued for it.
// The listening socket is either bound here or inherited from systemd
// (socket activation). A reply that comes later (`map save`) goes to the
// client that asked, if it is still connected, when the work is done; the
// client's other requests are answered meanwhile. Bound to the event-loop
// thread.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "command_dispatcher.h"
#include "event_loop.h"
#include "line_buffer.h"

namespace slamd {

struct ControlServerConfig {
    std::string path;      // used when no listening fd is passed in
    int socketMode = 0666;
    int maxClients = 128;
    std::size_t maxLine = 64 * 1024;
    std::size_t maxQueued = 1024 * 1024;
};

class ControlServer {
public:
    // Both borrowed.
    ControlServer(EventLoop& loop, CommandDispatcher& dispatcher, const ControlServerConfig& config);
    ~ControlServer();
    ControlServer(const ControlServer&) = delete;
    ControlServer& operator=(const ControlServer&) = delete;

    // listenFd >= 0: an inherited, already listening socket (sd_listen_fds).
    kpn::Status start(int listenFd = -1);
    void stop();

    std::size_t clients() const { return clients_.size(); }
    // Sends each result as {"event":<event>,"seq":n,"result":...} to every
    // client streaming poses (the `poses` command), seq counting per client.
    void publishPoses(const std::vector<nlohmann::json>& results);
    bool activated() const { return activated_; }

private:
    struct Client {
        int fd = -1;
        uint64_t serial = 0;  // unique for the server's life (an fd is reused)
        PeerCredentials peer;
        LineBuffer in{64 * 1024};
        std::string out;
        std::unique_ptr<PeriodicTimer> watch;
        uint64_t watchSeq = 0;
        bool poses = false;
        uint64_t posesSeq = 0;
        bool closing = false;  // the client sent EOF: answer, then drop it
        int pending = 0;       // replies still to come (sendLater)
    };

    void onAccept();
    void onClient(int fd, uint32_t events);
    void handleLine(Client& c, const LineBuffer::Item& item);
    void send(Client& c, const nlohmann::json& msg);
    void flush(Client& c);
    void drop(int fd);
    void sendLater(uint64_t serial, const nlohmann::json& msg);

    EventLoop& loop_;
    CommandDispatcher& dispatcher_;
    ControlServerConfig config_;
    int listenFd_ = -1;
    bool activated_ = false;
    bool ownsPath_ = false;
    std::map<int, std::unique_ptr<Client>> clients_;
    uint64_t nextSerial_ = 1;
};

}  // namespace slamd
