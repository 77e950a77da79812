#include "ini_file.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace slamd {

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

bool validName(const std::string& s) {
    if (s.empty()) return false;
    for (char c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
    return true;
}

}  // namespace

kpn::Result<IniFile> IniFile::load(const std::string& path) {
    std::ifstream in(path);
    if (!in) return kpn::Error(path + ": cannot read configuration file");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse(ss.str(), path);
}

kpn::Result<IniFile> IniFile::parse(const std::string& text, const std::string& name) {
    IniFile ini;
    ini.name_ = name;
    std::istringstream in(text);
    std::string raw, section;
    int line = 0;
    while (std::getline(in, raw)) {
        ++line;
        const std::string s = trim(raw);
        if (s.empty() || s[0] == '#' || s[0] == ';') continue;
        const std::string at = name + ":" + std::to_string(line);
        if (s.front() == '[') {
            if (s.back() != ']' || !validName(trim(s.substr(1, s.size() - 2))))
                return kpn::Error(at + ": expected '[section]', got '" + s + "'");
            section = trim(s.substr(1, s.size() - 2));
            ini.values_[section];
            continue;
        }
        const auto eq = s.find('=');
        if (eq == std::string::npos) return kpn::Error(at + ": expected 'key = value', got '" + s + "'");
        const std::string key = trim(s.substr(0, eq));
        if (section.empty()) return kpn::Error(at + ": key '" + key + "' outside of any [section]");
        if (!validName(key)) return kpn::Error(at + ": bad key name '" + key + "'");
        auto& sec = ini.values_[section];
        if (sec.count(key)) return kpn::Error(at + ": key '" + section + "." + key + "' given twice");
        sec[key] = {trim(s.substr(eq + 1)), line};
    }
    return ini;
}

kpn::Status IniFile::set(const std::string& assignment) {
    const auto dot = assignment.find('.');
    const auto eq = assignment.find('=');
    if (dot == std::string::npos || eq == std::string::npos || dot > eq)
        return kpn::Error("command line: expected section.key=value, got '" + assignment + "'");
    const std::string section = assignment.substr(0, dot), key = assignment.substr(dot + 1, eq - dot - 1);
    if (!validName(section) || !validName(key)) return kpn::Error("command line: bad key '" + assignment + "'");
    values_[section][key] = {assignment.substr(eq + 1), 0};
    return {};
}

const IniFile::Entry* IniFile::find(const std::string& section, const std::string& key) {
    auto s = values_.find(section);
    if (s == values_.end()) return nullptr;
    auto k = s->second.find(key);
    if (k == s->second.end()) return nullptr;
    used_.insert(section + "." + key);
    return &k->second;
}

std::string IniFile::where(const std::string& section, const std::string& key, const Entry& e) const {
    return (e.line > 0 ? name_ + ":" + std::to_string(e.line) : std::string("command line")) + ": key '" + section +
           "." + key + "'";
}

kpn::Status IniFile::getString(const std::string& section, const std::string& key, std::string& out) {
    if (const Entry* e = find(section, key)) out = e->value;
    return {};
}

kpn::Status IniFile::getDouble(const std::string& section, const std::string& key, double& out, double min,
                               double max) {
    const Entry* e = find(section, key);
    if (!e) return {};
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(e->value.c_str(), &end);
    if (e->value.empty() || errno != 0 || *end != '\0' || !(v >= min && v <= max)) {
        std::ostringstream os;
        os << where(section, key, *e) << ": expected a number in [" << min << ", " << max << "], got '" << e->value
           << "'";
        return kpn::Error(os.str());
    }
    out = v;
    return {};
}

kpn::Status IniFile::getInt(const std::string& section, const std::string& key, int& out, int min, int max) {
    const Entry* e = find(section, key);
    if (!e) return {};
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(e->value.c_str(), &end, 0);
    if (e->value.empty() || errno != 0 || *end != '\0' || v < min || v > max)
        return kpn::Error(where(section, key, *e) + ": expected an integer in [" + std::to_string(min) + ", " +
                          std::to_string(max) + "], got '" + e->value + "'");
    out = static_cast<int>(v);
    return {};
}

kpn::Status IniFile::getBool(const std::string& section, const std::string& key, bool& out) {
    const Entry* e = find(section, key);
    if (!e) return {};
    if (e->value == "true" || e->value == "yes" || e->value == "1") {
        out = true;
    } else if (e->value == "false" || e->value == "no" || e->value == "0") {
        out = false;
    } else {
        return kpn::Error(where(section, key, *e) + ": expected true or false, got '" + e->value + "'");
    }
    return {};
}

kpn::Status IniFile::getList(const std::string& section, const std::string& key, std::vector<std::string>& out) {
    const Entry* e = find(section, key);
    if (!e) return {};
    std::vector<std::string> items;
    std::istringstream ss(e->value);
    std::string item;
    while (std::getline(ss, item, ',')) {
        item = trim(item);
        if (item.empty()) return kpn::Error(where(section, key, *e) + ": empty item in list '" + e->value + "'");
        items.push_back(item);
    }
    if (items.empty()) return kpn::Error(where(section, key, *e) + ": expected a comma-separated list");
    out = items;
    return {};
}

kpn::Status IniFile::getChoice(const std::string& section, const std::string& key, std::string& out,
                               const std::vector<std::string>& choices) {
    const Entry* e = find(section, key);
    if (!e) return {};
    for (const auto& c : choices)
        if (e->value == c) {
            out = c;
            return {};
        }
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    return kpn::Error(where(section, key, *e) + ": expected one of " + list + ", got '" + e->value + "'");
}

kpn::Status IniFile::checkAllUsed() const {
    for (const auto& [section, keys] : values_)
        for (const auto& [key, e] : keys)
            if (!used_.count(section + "." + key))
                return kpn::Error(where(section, key, e) + ": unknown key");
    return {};
}

}  // namespace slamd
