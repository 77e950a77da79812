#pragma once
// A strict INI reader for slamd.conf: "[section]", "key = value", comments
// with '#' or ';' on their own line. Values are read through typed getters
// that check ranges; every key that no getter asked for is reported by
// unusedKeys(), so a misspelt key is an error rather than silently ignored.
// Errors name the file, line and key. Thread-compatible.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "kpn/result.h"

namespace slamd {

class IniFile {
public:
    static kpn::Result<IniFile> load(const std::string& path);
    static kpn::Result<IniFile> parse(const std::string& text, const std::string& name);

    // Overrides (from the command line): "section.key=value".
    kpn::Status set(const std::string& assignment);

    kpn::Status getString(const std::string& section, const std::string& key, std::string& out);
    kpn::Status getDouble(const std::string& section, const std::string& key, double& out, double min, double max);
    kpn::Status getInt(const std::string& section, const std::string& key, int& out, int min, int max);
    kpn::Status getBool(const std::string& section, const std::string& key, bool& out);
    // Comma-separated list, items trimmed.
    kpn::Status getList(const std::string& section, const std::string& key, std::vector<std::string>& out);
    // One of `choices`.
    kpn::Status getChoice(const std::string& section, const std::string& key, std::string& out,
                          const std::vector<std::string>& choices);

    // Error for the first key no getter consumed, success when none.
    kpn::Status checkAllUsed() const;
    const std::string& name() const { return name_; }

private:
    struct Entry {
        std::string value;
        int line = 0;  // 0: command line
    };
    const Entry* find(const std::string& section, const std::string& key);
    std::string where(const std::string& section, const std::string& key, const Entry& e) const;

    std::string name_;
    std::map<std::string, std::map<std::string, Entry>> values_;
    std::set<std::string> used_;
};

}  // namespace slamd
