#include "text_table.h"

#include <charconv>
#include <cmath>
#include <fstream>

namespace slam::detail {

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> splitComma(const std::string& line) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
        const size_t comma = line.find(',', start);
        out.push_back(trim(line.substr(start, comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

std::vector<std::string> splitBlanks(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : line) {
        if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
            if (!cur.empty()) out.push_back(std::move(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    if (!cur.empty()) out.push_back(std::move(cur));
    return out;
}

}  // namespace

kpn::Result<TextTable> TextTable::read(const std::string& path, Separator separator) {
    std::ifstream in(path);
    if (!in) return kpn::Error(path + ": cannot open for reading");
    TextTable table;
    table.path_ = path;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        Row row;
        row.line = number;
        row.fields = separator == Separator::Comma ? splitComma(t) : splitBlanks(t);
        table.rows_.push_back(std::move(row));
    }
    if (in.bad()) return kpn::Error(path + ": read error");
    return table;
}

std::string TextTable::where(size_t row) const {
    return path_ + ":" + std::to_string(rows_[row].line);
}

kpn::Error TextTable::error(size_t row, const std::string& what) const {
    return kpn::Error(where(row) + ": " + what);
}

kpn::Status TextTable::expectFields(size_t row, size_t count, bool atLeast) const {
    const size_t n = rows_[row].fields.size();
    if (n == count || (atLeast && n > count)) return kpn::Status::success();
    return error(row, "expected " + std::string(atLeast ? "at least " : "") +
                          std::to_string(count) + " fields, found " + std::to_string(n));
}

kpn::Status TextTable::expectColumn(size_t row, size_t column) const {
    const size_t n = rows_[row].fields.size();
    if (column < n) return kpn::Status::success();
    return error(row, "field " + std::to_string(column + 1) + ": missing (the row has " +
                          std::to_string(n) + " fields)");
}

kpn::Result<double> TextTable::number(size_t row, size_t column) const {
    if (auto st = expectColumn(row, column); !st) return st.error();
    const std::string& f = rows_[row].fields[column];
    double v = 0.0;
    const char* end = f.data() + f.size();
    // from_chars rejects a leading '+', which printf-style writers may emit.
    const char* begin = (!f.empty() && f[0] == '+') ? f.data() + 1 : f.data();
    auto [ptr, ec] = std::from_chars(begin, end, v);
    if (f.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
        return error(
            row, "field " + std::to_string(column + 1) + ": expected a number, found '" + f + "'");
    return v;
}

kpn::Result<int64_t> TextTable::integer(size_t row, size_t column) const {
    if (auto st = expectColumn(row, column); !st) return st.error();
    const std::string& f = rows_[row].fields[column];
    int64_t v = 0;
    const char* end = f.data() + f.size();
    auto [ptr, ec] = std::from_chars(f.data(), end, v);
    if (f.empty() || ec != std::errc() || ptr != end)
        return error(row, "field " + std::to_string(column + 1) + ": expected an integer, found '" +
                              f + "'");
    return v;
}

}  // namespace slam::detail
