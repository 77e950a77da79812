#include "sysfs_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "kpn/mapping.h"

namespace slamd {

bool fileExists(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0;
}

kpn::Result<std::string> readText(const std::string& path) {
    std::ifstream in(path);
    if (!in) return kpn::Error(path + ": cannot read: " + std::strerror(errno));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.pop_back();
    return s;
}

kpn::Result<long> readLong(const std::string& path) {
    auto text = readText(path);
    if (!text) return text.error();
    const std::string& s = *text;
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || errno != 0 || end == s.c_str() || *end != '\0')
        return kpn::Error(path + ": expected an integer, got '" + s.substr(0, 40) + "'");
    return v;
}

kpn::Status writeText(const std::string& path, const std::string& value) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) return kpn::Error(path + ": cannot open for writing: " + std::strerror(errno));
    const ssize_t n = ::write(fd, value.data(), value.size());
    const int err = errno;
    ::close(fd);
    if (n < 0) return kpn::Error(path + ": write of '" + value + "' refused: " + std::strerror(err));
    if (static_cast<std::size_t>(n) != value.size())
        return kpn::Error(path + ": short write of '" + value + "'");
    return {};
}

kpn::Result<std::vector<int>> parseCpuList(const std::string& text, const std::string& what) {
    std::set<int> cpus;
    std::stringstream ss(text);
    std::string part;
    auto bad = [&]() { return kpn::Error(what + ": expected a CPU list like '0-3,6', got '" + text + "'"); };
    while (std::getline(ss, part, ',')) {
        if (part.empty()) continue;
        const auto dash = part.find('-');
        try {
            std::size_t used = 0;
            if (dash == std::string::npos) {
                const int c = std::stoi(part, &used);
                if (used != part.size() || c < 0) return bad();
                cpus.insert(c);
            } else {
                std::size_t u1 = 0, u2 = 0;
                const std::string a = part.substr(0, dash), b = part.substr(dash + 1);
                const int lo = std::stoi(a, &u1), hi = std::stoi(b, &u2);
                if (u1 != a.size() || u2 != b.size() || lo < 0 || hi < lo || hi > 4095) return bad();
                for (int c = lo; c <= hi; ++c) cpus.insert(c);
            }
        } catch (const std::exception&) {
            return bad();
        }
    }
    return std::vector<int>(cpus.begin(), cpus.end());
}

std::string formatCpuList(const std::vector<int>& in) {
    std::vector<int> cpus(in);
    std::sort(cpus.begin(), cpus.end());
    cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
    // kpn's writes the ranges; an empty set is "" in a cpuset file, not "none".
    return cpus.empty() ? std::string() : kpn::formatCpuList(cpus);
}

}  // namespace slamd
