#pragma once
// Numeric text tables (CSV files, TUM and KITTI text files) read once into
// fields with their line numbers, so every parse error can name file:line.
// Lines that are blank or start with '#' are skipped. Thread-compatible.

#include <cstdint>
#include <string>
#include <vector>

#include "kpn/result.h"

namespace slam::detail {

class TextTable {
public:
    enum class Separator {
        Comma,       // fields split at ',' (spaces around them trimmed)
        Whitespace,  // fields split at runs of blanks; ',' counts as a blank
    };

    static kpn::Result<TextTable> read(const std::string& path, Separator separator);

    const std::string& path() const { return path_; }
    size_t rows() const { return rows_.size(); }
    size_t fieldCount(size_t row) const { return rows_[row].fields.size(); }
    // The field as written; an empty string when the row has no such column.
    const std::string& field(size_t row, size_t column) const {
        static const std::string kNone;
        return column < rows_[row].fields.size() ? rows_[row].fields[column] : kNone;
    }
    int lineNumber(size_t row) const { return rows_[row].line; }

    // "path:line" of a row, the prefix of every error about it.
    std::string where(size_t row) const;
    kpn::Error error(size_t row, const std::string& what) const;

    // Succeeds if the row has exactly `count` fields (or at least, if atLeast).
    kpn::Status expectFields(size_t row, size_t count, bool atLeast = false) const;

    // A finite decimal number / an integer; the error names the column, also
    // when the row has no such column.
    kpn::Result<double> number(size_t row, size_t column) const;
    kpn::Result<int64_t> integer(size_t row, size_t column) const;

private:
    kpn::Status expectColumn(size_t row, size_t column) const;

    struct Row {
        int line = 0;
        std::vector<std::string> fields;
    };
    std::string path_;
    std::vector<Row> rows_;
};

}  // namespace slam::detail
