// The control socket over a real Unix socket in a temp dir: every command,
// malformed and oversized requests, permission checks, 50 clients at once,
// an inherited (socket-activated) listener, blocking as systemd passes it,
// and a map save whose reply comes later while other requests are answered.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "control_server.h"
#include "ctl_client.h"
#include "pose_feed.h"
#include "temp_dir.h"

namespace slamd {
namespace {

using nlohmann::json;
using test::TempDir;

class FakeApi : public ControlApi {
public:
    json status() override { return {{"state", "running"}, {"fps", 12.5}, {"frames", {{"processed", ++statusCalls}}}}; }
    json profile() override { return {{"active", active}, {"mode", manual ? "manual" : "auto"}}; }
    kpn::Result<json> setProfile(const std::string& name, const std::string& who) override {
        if (name != "A" && name != "B" && name != "C") return kpn::Error("no profile named '" + name + "'");
        active = name;
        manual = true;
        lastWho = who;
        return profile();
    }
    kpn::Result<json> setAutomatic(const std::string&) override {
        manual = false;
        return profile();
    }
    json flightTime() override { return {{"required_flight_time_s", flight}}; }
    kpn::Result<json> setFlightTime(double s, const std::string&) override {
        flight = s;
        return flightTime();
    }
    // Answers at once, or (holdSaves) only when the test finishes it, from
    // the test's thread, as a save thread would.
    void saveMap(const std::string& path, const std::string&, Done done) override {
        std::lock_guard<std::mutex> lock(savesMutex);
        savedMap = path;
        if (!holdSaves) return done(json{{"path", "/state/" + path}});
        held.emplace_back(path, std::move(done));
    }
    size_t heldSaves() {
        std::lock_guard<std::mutex> lock(savesMutex);
        return held.size();
    }
    // The oldest held save ends, written or failed.
    void finishSave(const std::string& error = "") {
        std::pair<std::string, Done> s;
        {
            std::lock_guard<std::mutex> lock(savesMutex);
            s = std::move(held.front());
            held.erase(held.begin());
        }
        if (error.empty())
            s.second(json{{"path", "/state/" + s.first}});
        else
            s.second(kpn::Error(error));
    }
    kpn::Result<json> setMapMode(const std::string& m, const std::string&) override {
        mapMode = m;
        return json{{"mode", m}};
    }

    std::atomic<int> statusCalls{0};
    std::string active = "A";
    bool manual = false;
    double flight = 1140;
    std::string savedMap, lastWho, mapMode = "build";
    std::mutex savesMutex;
    std::atomic<bool> holdSaves{false};
    std::vector<std::pair<std::string, Done>> held;
};

// Runs an EventLoop with a ControlServer on its own thread.
class Harness {
public:
    Harness(AccessPolicy policy, ControlServerConfig cfg, int inheritedFd = -1)
        : dispatcher_(api, std::move(policy)), server_(loop_, dispatcher_, cfg), stopFd_(::eventfd(0, EFD_CLOEXEC)) {
        path = cfg.path;
        auto st = server_.start(inheritedFd);
        EXPECT_TRUE(st) << (st ? "" : st.error().message);
        (void)loop_.add(stopFd_, EPOLLIN, [this](uint32_t) { loop_.quit(); });
        // As slamd's runner: the backend's poses reach the streaming clients.
        (void)loop_.add(poses.eventFd(), EPOLLIN, [this](uint32_t) {
            std::vector<json> events;
            for (const PoseEvent& e : poses.drain()) events.push_back(toJson(e));
            server_.publishPoses(events);
        });
        thread_ = std::thread([this] { (void)loop_.run(); });
    }
    ~Harness() {
        const uint64_t one = 1;
        (void)!::write(stopFd_, &one, sizeof one);
        thread_.join();
        server_.stop();
        ::close(stopFd_);
    }
    bool activated() const { return server_.activated(); }

    FakeApi api;
    PoseFeed poses;  // what a backend pushes into, from any thread
    std::string path;

private:
    EventLoop loop_;
    CommandDispatcher dispatcher_;
    ControlServer server_;
    int stopFd_;
    std::thread thread_;
};

AccessPolicy allowSelf() { return AccessPolicy{{::getuid()}, {}}; }
// Nobody this test runs as: control commands must be refused.
AccessPolicy allowNobody() { return AccessPolicy{{4242}, {4243}}; }

ControlServerConfig serverConfig(const TempDir& t) {
    ControlServerConfig c;
    c.path = t / "slamd.sock";
    return c;
}

json ask(CtlClient& c, const json& req) {
    EXPECT_TRUE(c.send(req));
    auto r = c.readReply(5000);
    EXPECT_TRUE(r) << (r ? "" : r.error().message);
    return r ? *r : json();
}

// Work posted from another thread runs on the loop's thread, in order; a
// loop that cannot take posted work (no descriptor left for its eventfd)
// says so when run instead of leaving map-save replies unsent.
TEST(EventLoop, PostedWorkRunsOnTheLoopInOrderAndALoopWithoutItSaysWhy) {
    EventLoop loop;
    std::vector<int> ran;
    std::thread::id ranOn;
    std::thread poster([&] {
        for (int k = 0; k < 3; ++k) loop.post([&, k] {
            ran.push_back(k);
            ranOn = std::this_thread::get_id();
        });
    });
    poster.join();
    ASSERT_TRUE(loop.runOnce(1000));
    EXPECT_EQ(ran, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(ranOn, std::this_thread::get_id());

    // Room for exactly one more descriptor: the epoll set takes it.
    const int probe = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    ASSERT_GE(probe, 0);
    ::close(probe);
    rlimit old{};
    ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &old), 0);
    rlimit tight = old;
    tight.rlim_cur = static_cast<rlim_t>(probe + 1);
    ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &tight), 0);
    auto starved = std::make_unique<EventLoop>();
    ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &old), 0);
    const kpn::Status st = starved->runOnce(0);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("eventfd for work posted to the event loop"), std::string::npos)
        << st.error().message;
}

TEST(ControlSocket, EveryCommand) {
    TempDir t;
    Harness h(allowSelf(), serverConfig(t));
    CtlClient c;
    ASSERT_TRUE(c.connect(h.path));

    json r = ask(c, {{"cmd", "status"}, {"id", 7}});
    EXPECT_EQ(r["ok"], true);
    EXPECT_EQ(r["id"], 7);
    EXPECT_EQ(r["result"]["state"], "running");

    r = ask(c, {{"cmd", "profile"}, {"action", "get"}});
    EXPECT_EQ(r["result"]["active"], "A");
    r = ask(c, {{"cmd", "profile"}, {"action", "set"}, {"name", "C"}});
    EXPECT_EQ(r["ok"], true);
    EXPECT_EQ(r["result"]["active"], "C");
    EXPECT_EQ(r["result"]["mode"], "manual");
    EXPECT_NE(h.api.lastWho.find("uid " + std::to_string(::getuid())), std::string::npos);
    r = ask(c, {{"cmd", "profile"}, {"action", "set"}, {"name", "Q"}});
    EXPECT_EQ(r["ok"], false);
    EXPECT_EQ(r["error"]["code"], "failed");
    EXPECT_EQ(r["error"]["message"], "no profile named 'Q'");
    r = ask(c, {{"cmd", "profile"}, {"action", "auto"}});
    EXPECT_EQ(r["result"]["mode"], "auto");

    r = ask(c, {{"cmd", "flight_time"}, {"action", "set"}, {"seconds", 900}});
    EXPECT_EQ(r["result"]["required_flight_time_s"], 900.0);
    r = ask(c, {{"cmd", "flight_time"}});
    EXPECT_EQ(r["result"]["required_flight_time_s"], 900.0);

    r = ask(c, {{"cmd", "map"}, {"action", "save"}, {"path", "maps/m1.kmap"}});
    EXPECT_EQ(r["result"]["path"], "/state/maps/m1.kmap");
    EXPECT_EQ(h.api.savedMap, "maps/m1.kmap");
    r = ask(c, {{"cmd", "map"}, {"action", "localise"}});
    EXPECT_EQ(r["result"]["mode"], "localise");
    EXPECT_EQ(h.api.mapMode, "localise");
    r = ask(c, {{"cmd", "map"}, {"action", "build"}});
    EXPECT_EQ(h.api.mapMode, "build");

    r = ask(c, {{"cmd", "watch"}, {"rate_hz", 20}});
    EXPECT_EQ(r["result"]["watching"], true);
    for (int k = 1; k <= 3; ++k) {
        auto ev = c.readReply(5000);
        ASSERT_TRUE(ev) << ev.error().message;
        EXPECT_EQ((*ev)["event"], "status");
        EXPECT_EQ((*ev)["seq"], k);
        EXPECT_EQ((*ev)["result"]["state"], "running");
    }
    ASSERT_TRUE(c.send({{"cmd", "unwatch"}, {"id", "u"}}));
    // Events already in flight may precede the unwatch reply.
    for (int i = 0; i < 10; ++i) {
        auto m = c.readReply(5000);
        ASSERT_TRUE(m);
        if (m->contains("id")) {
            EXPECT_EQ((*m)["result"]["watching"], false);
            break;
        }
    }
    r = ask(c, {{"cmd", "status"}, {"id", "after"}});
    EXPECT_EQ(r["id"], "after");
}

// `poses` streams every frame's pose event, in order, to the clients that

// Waits until the fake holds `n` saves (the server dispatches on its own
// thread).
bool waitForHeld(FakeApi& api, size_t n) {
    for (int i = 0; i < 500 && api.heldSaves() < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return api.heldSaves() == n;
}

// A map save takes as long as the disk: its reply comes when it is written,
// and meanwhile the same client and others are answered (the event loop also
// serves the governor and the watchdog). A failed save says why; a client
// that half-closed after asking still gets its reply; one that went away is
// skipped.
TEST(ControlSocket, AMapSaveRepliesWhenWrittenWhileOtherRequestsAreAnswered) {
    TempDir t;
    Harness h(allowSelf(), serverConfig(t));
    h.api.holdSaves = true;
    CtlClient a, b;
    ASSERT_TRUE(a.connect(h.path));
    ASSERT_TRUE(b.connect(h.path));
    ASSERT_TRUE(a.send({{"cmd", "map"}, {"action", "save"}, {"path", "maps/m1.kmap"}, {"id", "save"}}));
    ASSERT_TRUE(waitForHeld(h.api, 1));
    // While it writes: the asking client and another one are answered.
    EXPECT_EQ(ask(a, {{"cmd", "status"}, {"id", 1}})["id"], 1);
    EXPECT_EQ(ask(b, {{"cmd", "profile"}})["result"]["active"], "A");
    h.api.finishSave();
    json r = ask(b, {{"cmd", "status"}});  // b gets nothing of a's
    EXPECT_FALSE(r.contains("id"));
    auto done = a.readReply(5000);
    ASSERT_TRUE(done) << done.error().message;
    EXPECT_EQ((*done)["id"], "save");
    EXPECT_EQ((*done)["ok"], true);
    EXPECT_EQ((*done)["result"]["path"], "/state/maps/m1.kmap");

    // A failed save.
    ASSERT_TRUE(a.send({{"cmd", "map"}, {"action", "save"}, {"path", "full.kmap"}, {"id", 2}}));
    ASSERT_TRUE(waitForHeld(h.api, 1));
    h.api.finishSave("/state/full.kmap.tmp: write failed: No space left on device");
    done = a.readReply(5000);
    ASSERT_TRUE(done) << done.error().message;
    EXPECT_EQ((*done)["id"], 2);
    EXPECT_EQ((*done)["ok"], false);
    EXPECT_EQ((*done)["error"]["code"], "failed");
    EXPECT_EQ((*done)["error"]["message"], "/state/full.kmap.tmp: write failed: No space left on device");

    // A client that sends its request and then EOF (echo ... | socat) still
    // reads the reply, then the server closes the connection.
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, h.path.c_str(), sizeof addr.sun_path - 1);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    const std::string line = R"({"cmd":"map","action":"save","path":"eof.kmap"})" "\n";
    ASSERT_EQ(::send(fd, line.data(), line.size(), MSG_NOSIGNAL), static_cast<ssize_t>(line.size()));
    ::shutdown(fd, SHUT_WR);
    ASSERT_TRUE(waitForHeld(h.api, 1));
    EXPECT_EQ(ask(b, {{"cmd", "status"}})["ok"], true);  // the loop goes on meanwhile
    h.api.finishSave();
    std::string got;
    char buf[512];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) got.append(buf, static_cast<size_t>(n));
    ::close(fd);  // recv returned 0: the server closed after replying
    EXPECT_EQ(json::parse(got)["result"]["path"], "/state/eof.kmap") << got;

    // A client gone before its reply: nothing to send it, nothing breaks.
    {
        CtlClient gone;
        ASSERT_TRUE(gone.connect(h.path));
        ASSERT_TRUE(gone.send({{"cmd", "map"}, {"action", "save"}, {"path", "gone.kmap"}}));
        ASSERT_TRUE(waitForHeld(h.api, 1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the server sees it go
    h.api.finishSave();
    EXPECT_EQ(ask(a, {{"cmd", "status"}, {"id", "last"}})["id"], "last");
    EXPECT_EQ(ask(b, {{"cmd", "status"}})["ok"], true);
}

// asked, until they stop it; others get none.
TEST(ControlSocket, PoseStreamReachesOnlyItsSubscribersInFrameOrder) {
    TempDir t;
    Harness h(allowNobody(), serverConfig(t));  // reading needs no permission
    CtlClient sub, other;
    ASSERT_TRUE(sub.connect(h.path));
    ASSERT_TRUE(other.connect(h.path));
    json r = ask(sub, {{"cmd", "poses"}, {"id", 1}});
    EXPECT_EQ(r["ok"], true) << r.dump();
    EXPECT_EQ(r["result"]["streaming"], true);
    for (uint64_t k = 0; k < 5; ++k) {
        PoseEvent e{100 + k, 1000.0 + 0.05 * static_cast<double>(k), "tracking", slam::SE3(), 0};
        e.Twc->translation() = Eigen::Vector3d(0.1 * static_cast<double>(k), 0, 0);
        if (k == 3) e = {103, 1000.15, "lost", std::nullopt, 1};
        h.poses.push(e);
    }
    for (uint64_t k = 0; k < 5; ++k) {
        auto ev = sub.readReply(5000);
        ASSERT_TRUE(ev) << ev.error().message;
        EXPECT_EQ((*ev)["event"], "pose");
        EXPECT_EQ((*ev)["seq"], k + 1);
        const json& p = (*ev)["result"];
        EXPECT_EQ(p["frame_id"], 100 + k);
        if (k == 3) {
            EXPECT_EQ(p["tracking"], "lost");
            EXPECT_TRUE(p["pose"].is_null());
            EXPECT_EQ(p["reset_counter"], 1);
        } else {
            EXPECT_DOUBLE_EQ(p["timestamp"].get<double>(), 1000.0 + 0.05 * static_cast<double>(k));
            EXPECT_DOUBLE_EQ(p["pose"]["t"][0].get<double>(), 0.1 * static_cast<double>(k));
            EXPECT_EQ(p["pose"]["q_wxyz"][0], 1.0);
        }
    }
    // The other client saw none: its next message is the reply to its request.
    r = ask(other, {{"cmd", "status"}, {"id", "other"}});
    EXPECT_EQ(r["id"], "other") << r.dump();
    r = ask(sub, {{"cmd", "poses"}, {"action", "stop"}, {"id", 2}});
    EXPECT_EQ(r["result"]["streaming"], false) << r.dump();
    h.poses.push({105, 1000.25, "tracking", slam::SE3(), 1});
    r = ask(sub, {{"cmd", "status"}, {"id", "after"}});
    EXPECT_EQ(r["id"], "after") << r.dump();
    r = ask(sub, {{"cmd", "poses"}, {"action", "pause"}});
    EXPECT_EQ(r["error"]["code"], "bad_request") << r.dump();
}

TEST(ControlSocket, MalformedRequestsGetErrorRepliesAndTheConnectionSurvives) {
    TempDir t;
    Harness h(allowSelf(), serverConfig(t));
    CtlClient c;
    ASSERT_TRUE(c.connect(h.path));
    struct Case {
        std::string line, code;
    } cases[] = {
        {"{not json", "bad_json"},
        {"[1,2,3]", "bad_request"},
        {"{\"action\":\"get\"}", "bad_request"},
        {"{\"cmd\":42}", "bad_request"},
        {"{\"cmd\":\"fly\"}", "unknown_command"},
        {"{\"cmd\":\"flight_time\",\"action\":\"set\",\"seconds\":\"ten\"}", "bad_request"},
        {"{\"cmd\":\"profile\",\"action\":\"set\"}", "bad_request"},
        {"{\"cmd\":\"profile\",\"action\":\"explode\"}", "bad_request"},
        {"{\"cmd\":\"watch\",\"rate_hz\":1000}", "bad_request"},
        {"{\"cmd\":\"map\",\"action\":\"load\",\"path\":\"x\"}", "bad_request"},
        {std::string("{\"cmd\":\"st\xff\xfe\"}"), "bad_json"},
        // A number beyond double's range is a parse failure of its own kind
        // in nlohmann::json (out_of_range, not parse_error): found by
        // tests/fuzz/fuzz_control_request, it used to escape and end slamd.
        {"{\"cmd\":\"status\",\"id\":4e3333}", "bad_json"},
    };
    for (const auto& k : cases) {
        ASSERT_TRUE(c.sendRaw(k.line + "\n"));
        auto r = c.readReply(5000);
        ASSERT_TRUE(r) << k.line;
        EXPECT_EQ((*r)["ok"], false) << k.line;
        EXPECT_EQ((*r)["error"]["code"], k.code) << k.line << " -> " << r->dump();
    }
    EXPECT_EQ(ask(c, {{"cmd", "status"}})["ok"], true);
}

TEST(ControlSocket, OversizedLineIsRefusedWithoutDisturbingTheDaemon) {
    TempDir t;
    Harness h(allowSelf(), serverConfig(t));
    CtlClient c;
    ASSERT_TRUE(c.connect(h.path));
    std::string huge = "{\"cmd\":\"status\",\"pad\":\"" + std::string(200 * 1024, 'x') + "\"}\n";
    ASSERT_TRUE(c.sendRaw(huge));
    auto r = c.readReply(5000);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ((*r)["error"]["code"], "line_too_long");
    // Exactly one error for one long line, then normal service on the same connection.
    json ok = ask(c, {{"cmd", "status"}, {"id", 1}});
    EXPECT_EQ(ok["id"], 1);
    EXPECT_EQ(ok["ok"], true);
    // And for everyone else.
    CtlClient other;
    ASSERT_TRUE(other.connect(h.path));
    EXPECT_EQ(ask(other, {{"cmd", "status"}})["ok"], true);
}

TEST(ControlSocket, ControlCommandsNeedAPermittedPeer) {
    TempDir t;
    Harness h(allowNobody(), serverConfig(t));
    CtlClient c;
    ASSERT_TRUE(c.connect(h.path));
    for (const json& req : {json{{"cmd", "profile"}, {"action", "set"}, {"name", "C"}},
                            json{{"cmd", "profile"}, {"action", "auto"}},
                            json{{"cmd", "flight_time"}, {"action", "set"}, {"seconds", 10}},
                            json{{"cmd", "map"}, {"action", "save"}, {"path", "m"}},
                            json{{"cmd", "map"}, {"action", "localise"}}}) {
        json r = ask(c, req);
        EXPECT_EQ(r["ok"], false) << req.dump();
        EXPECT_EQ(r["error"]["code"], "permission_denied") << req.dump();
        EXPECT_NE(r["error"]["message"].get<std::string>().find("uid " + std::to_string(::getuid())), std::string::npos);
    }
    EXPECT_EQ(h.api.active, "A");
    EXPECT_DOUBLE_EQ(h.api.flight, 1140);
    EXPECT_TRUE(h.api.savedMap.empty());
    EXPECT_EQ(h.api.mapMode, "build");
    // Reading is open to everyone who can connect.
    EXPECT_EQ(ask(c, {{"cmd", "status"}})["ok"], true);
    EXPECT_EQ(ask(c, {{"cmd", "profile"}, {"action", "get"}})["ok"], true);
}

TEST(ControlSocket, GroupMembershipGrantsControl) {
    // The test's own primary group stands in for `slam`.
    AccessPolicy p{{4242}, {::getgid()}};
    EXPECT_TRUE(p.permitsControl({1, 4242 + 1, ::getgid()}));
    EXPECT_FALSE(p.permitsControl({1, 4244, 4245}));
    EXPECT_TRUE(AccessPolicy::standard("").permitsControl({1, 0, 0}));  // root always
}

TEST(ControlSocket, FiftyConcurrentClients) {
    TempDir t;
    Harness h(allowSelf(), serverConfig(t));
    constexpr int kClients = 50, kRounds = 20;
    std::vector<std::unique_ptr<CtlClient>> clients;
    for (int i = 0; i < kClients; ++i) {
        clients.push_back(std::make_unique<CtlClient>());
        ASSERT_TRUE(clients.back()->connect(h.path));
    }
    std::atomic<int> good{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < kClients; ++i)
        threads.emplace_back([&, i] {
            for (int k = 0; k < kRounds; ++k) {
                const json id = i * 1000 + k;
                if (!clients[static_cast<std::size_t>(i)]->send({{"cmd", k % 2 ? "status" : "profile"}, {"id", id}}))
                    return;
                auto r = clients[static_cast<std::size_t>(i)]->readReply(10000);
                if (r && (*r)["ok"] == true && (*r)["id"] == id) ++good;
            }
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(good.load(), kClients * kRounds);
}

TEST(ControlSocket, TooManyClientsAreToldSo) {
    TempDir t;
    ControlServerConfig cfg = serverConfig(t);
    cfg.maxClients = 2;
    Harness h(allowSelf(), cfg);
    CtlClient a, b, c;
    ASSERT_TRUE(a.connect(h.path));
    ASSERT_TRUE(b.connect(h.path));
    EXPECT_EQ(ask(a, {{"cmd", "status"}})["ok"], true);
    EXPECT_EQ(ask(b, {{"cmd", "status"}})["ok"], true);
    ASSERT_TRUE(c.connect(h.path));
    auto r = c.readReply(5000);
    ASSERT_TRUE(r);
    EXPECT_EQ((*r)["error"]["code"], "busy");
}

TEST(ControlSocket, InheritedListeningSocket) {
    TempDir t;
    const std::string path = t / "activated.sock";
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ASSERT_EQ(::listen(fd, 8), 0);
    ControlServerConfig cfg;
    cfg.path = t / "unused.sock";
    {
        Harness h(allowSelf(), cfg, fd);
        EXPECT_TRUE(h.activated());
        CtlClient c;
        ASSERT_TRUE(c.connect(path));
        EXPECT_EQ(ask(c, {{"cmd", "status"}})["ok"], true);
    }
    EXPECT_FALSE(std::filesystem::exists(cfg.path));
    ::close(fd);
}

// systemd passes a socket unit's listener without O_NONBLOCK (unless the unit
// says NonBlocking=yes). The server accepts until EAGAIN, so on a blocking
// listener the second accept4() used to block the event loop for good after
// the first client: no reply to it, and no later client or signal was ever
// served (the qemu system test: slamctl status timed out, systemctl stop hit
// TimeoutStopSec).
TEST(ControlSocket, InheritedBlockingListenerAsSystemdPassesIt) {
    TempDir t;
    const std::string path = t / "activated.sock";
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);  // blocking, like systemd's
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ASSERT_EQ(::listen(fd, 8), 0);
    ControlServerConfig cfg;
    cfg.path = t / "unused.sock";
    {
        Harness h(allowSelf(), cfg, fd);
        for (int i = 0; i < 3; ++i) {  // one client after another, as slamctl runs
            CtlClient c;
            ASSERT_TRUE(c.connect(path));
            ASSERT_TRUE(c.send({{"cmd", "status"}}));
            auto r = c.readReply(5000);
            EXPECT_TRUE(r) << "client " << i << ": " << (r ? "" : r.error().message);
            if (!r) break;
            EXPECT_EQ((*r)["ok"], true);
        }
        // Should the loop still sit in accept(), wake it so the harness can
        // stop it and the test fails instead of hanging.
        if (HasFailure()) ::shutdown(fd, SHUT_RDWR);
    }
    ::close(fd);
}

}  // namespace
}  // namespace slamd
