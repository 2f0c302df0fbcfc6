// SPDX-License-Identifier: MIT
// A small CSV table (the Argoverse 2 derived tables, the generic importer's poses.csv): a header
// row, comma-separated cells without quoting, cells looked up by column name; every complaint
// names the file and the row (counted from 1, the header being row 1).
#pragma once

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io {

// A CSV table with a header row; cells looked up by column name.
class CsvTable {
  public:
    explicit CsvTable(std::filesystem::path path) : path_(std::move(path)) {
        std::istringstream text(read_file_text(path_));
        std::string line;
        if (!std::getline(text, line)) throw InputError(path_, "empty table");
        header_ = split(line);
        while (std::getline(text, line)) {
            if (line.empty() || line == "\r") continue;
            rows_.push_back(split(line));
            if (rows_.back().size() != header_.size()) {
                fail(rows_.size() - 1, "has " + std::to_string(rows_.back().size()) +
                                           " cells, the header " + std::to_string(header_.size()));
            }
        }
    }
    [[nodiscard]] std::size_t size() const { return rows_.size(); }
    [[nodiscard]] std::size_t column(const std::string& name) const {
        const auto it = std::find(header_.begin(), header_.end(), name);
        if (it == header_.end()) throw InputError(path_, "no column \"" + name + "\"");
        return static_cast<std::size_t>(it - header_.begin());
    }
    [[nodiscard]] const std::string& text(std::size_t row, std::size_t col) const {
        return rows_[row][col];
    }
    [[nodiscard]] double number(std::size_t row, std::size_t col) const {
        const std::string& cell = rows_[row][col];
        char* end = nullptr;
        const double value = std::strtod(cell.c_str(), &end);
        if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(value)) {
            fail(row, "column " + header_[col] + ": \"" + cell + "\" is not a number");
        }
        return value;
    }
    [[nodiscard]] std::int64_t integer(std::size_t row, std::size_t col) const {
        const std::string& cell = rows_[row][col];
        char* end = nullptr;
        errno = 0;
        const long long value = std::strtoll(cell.c_str(), &end, 10);
        if (cell.empty() || end != cell.c_str() + cell.size()) {
            fail(row, "column " + header_[col] + ": \"" + cell + "\" is not an integer");
        }
        // strtoll saturates at the int64 limits: a caller's arithmetic on them would overflow.
        if (errno == ERANGE) {
            fail(row, "column " + header_[col] + ": \"" + cell + "\" is out of the int64 range");
        }
        return value;
    }
    [[noreturn]] void fail(std::size_t row, const std::string& problem) const {
        throw InputError(path_, "row " + std::to_string(row + 2) + ": " + problem);
    }
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  private:
    static std::vector<std::string> split(std::string line) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::vector<std::string> cells;
        std::size_t start = 0;
        while (true) {
            const std::size_t comma = line.find(',', start);
            cells.push_back(line.substr(start, comma - start));
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        return cells;
    }
    std::filesystem::path path_;
    std::vector<std::string> header_;
    std::vector<std::vector<std::string>> rows_;
};

}  // namespace zopp::io
