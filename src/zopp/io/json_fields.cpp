// SPDX-License-Identifier: MIT
#include "zopp/io/json_fields.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/SVD>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::io {
namespace {

// nlohmann's messages start with "[json.exception.parse_error.101] ": keep the human part.
std::string strip_exception_id(const std::string& message) {
    const std::size_t close = message.find("] ");
    return message.starts_with("[json.exception.") && close != std::string::npos
               ? message.substr(close + 2)
               : message;
}

std::string type_name(const Json& node) {
    return node.type_name();
}

std::string join_where(const std::string& where, std::string_view key) {
    return where.empty() ? std::string(key) : where + "." + std::string(key);
}

}  // namespace

Json load_json_file(const std::filesystem::path& path, std::string_view expected_format) {
    const std::string text = read_file_text(path);
    Json document;
    try {
        document = Json::parse(text);
    } catch (const Json::parse_error& error) {
        throw InputError(path, "not valid JSON: " + strip_exception_id(error.what()));
    } catch (const Json::exception& error) {
        // A number out of double's range (1e999) is nlohmann's out_of_range, not a parse_error:
        // without this it reached the user with no file name.
        throw InputError(path, "not valid JSON: " + strip_exception_id(error.what()));
    }
    if (!expected_format.empty()) {
        if (!document.is_object()) throw InputError(path, "expected a JSON object");
        const auto format = document.find("format");
        if (format == document.end()) {
            throw InputError(path,
                             "format: missing (expected \"" + std::string(expected_format) + "\")");
        }
        if (!format->is_string() || format->get<std::string>() != expected_format) {
            throw InputError(path, "format: expected \"" + std::string(expected_format) +
                                       "\", got " + format->dump());
        }
    }
    return document;
}

namespace {

constexpr std::size_t kLineWidth = 100;

// One-line form with a space after ',' and ':' (nlohmann's compact form has none).
void append_compact(const Json& value, std::string& out) {
    if (value.is_object()) {
        out += '{';
        bool first = true;
        for (const auto& [key, item] : value.items()) {
            if (!first) out += ", ";
            first = false;
            out += Json(key).dump();
            out += ": ";
            append_compact(item, out);
        }
        out += '}';
    } else if (value.is_array()) {
        out += '[';
        for (std::size_t i = 0; i < value.size(); ++i) {
            if (i > 0) out += ", ";
            append_compact(value[i], out);
        }
        out += ']';
    } else {
        out += value.dump();
    }
}

// prefix: the columns already taken on this line by the key ("name": ).
void append_pretty(const Json& value, std::size_t indent, std::size_t prefix, std::string& out) {
    std::string compact;
    append_compact(value, compact);
    // + 1 for the comma that may follow.
    if (!value.is_structured() || value.empty() ||
        indent + prefix + compact.size() + 1 <= kLineWidth) {
        out += compact;
        return;
    }
    const std::string pad(indent + 2, ' ');
    const bool object = value.is_object();
    out += object ? "{\n" : "[\n";
    std::size_t i = 0;
    for (const auto& [key, item] : value.items()) {
        out += pad;
        const std::string key_text = object ? Json(key).dump() + ": " : "";
        out += key_text;
        append_pretty(item, indent + 2, key_text.size(), out);
        out += ++i < value.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ');
    out += object ? '}' : ']';
}

}  // namespace

std::string dump_json(const Json& document) {
    std::string out;
    append_pretty(document, 0, 0, out);
    return out + "\n";
}

void write_json_atomic(const std::filesystem::path& path, const Json& document) {
    write_text_atomic(path, dump_json(document));
}

std::string number_text(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.10g", value);
    return buffer;
}

Json matrix_to_json(const Eigen::Matrix4d& matrix) {
    Json rows = Json::array();
    for (int r = 0; r < 4; ++r) {
        rows.push_back({matrix(r, 0), matrix(r, 1), matrix(r, 2), matrix(r, 3)});
    }
    return rows;
}

void JsonField::fail(const std::string& problem) const {
    throw InputError(file_, where_.empty() ? problem : where_ + ": " + problem);
}

void JsonField::expect_object() const {
    if (!node_->is_object()) fail("expected an object, got " + type_name(*node_));
}

JsonField JsonField::operator[](std::string_view key) const {
    expect_object();
    const auto it = node_->find(key);
    if (it == node_->end()) {
        throw InputError(file_, join_where(where_, key) + ": missing");
    }
    return {file_, *it, join_where(where_, key)};
}

std::optional<JsonField> JsonField::optional(std::string_view key) const {
    expect_object();
    const auto it = node_->find(key);
    if (it == node_->end() || it->is_null()) return std::nullopt;
    return JsonField(file_, *it, join_where(where_, key));
}

JsonField JsonField::at(std::size_t index) const {
    if (index >= array_size()) fail("index " + std::to_string(index) + " out of range");
    return {file_, (*node_)[index], where_ + "[" + std::to_string(index) + "]"};
}

std::size_t JsonField::array_size() const {
    if (!node_->is_array()) fail("expected a list, got " + type_name(*node_));
    return node_->size();
}

double JsonField::number() const {
    if (!node_->is_number()) fail("expected a number, got " + type_name(*node_));
    const double value = node_->get<double>();
    if (!std::isfinite(value)) fail("expected a finite number");
    return value;
}

double JsonField::number_at_least(double minimum, bool strict) const {
    const double value = number();
    if (strict ? !(value > minimum) : !(value >= minimum)) {
        fail("expected a number " + std::string(strict ? "> " : ">= ") + number_text(minimum) +
             ", got " + node_->dump());
    }
    return value;
}

std::uint64_t JsonField::unsigned_integer(std::uint64_t maximum) const {
    if (!node_->is_number_integer() ||
        (!node_->is_number_unsigned() && node_->get<std::int64_t>() < 0)) {
        fail("expected a non-negative integer, got " + node_->dump());
    }
    const auto value = node_->get<std::uint64_t>();
    if (value > maximum) {
        fail("expected an integer <= " + std::to_string(maximum) + ", got " + node_->dump());
    }
    return value;
}

std::string JsonField::string() const {
    if (!node_->is_string()) fail("expected a string, got " + type_name(*node_));
    return node_->get<std::string>();
}

std::string JsonField::nonempty_string() const {
    std::string value = string();
    if (value.empty()) fail("expected a non-empty string");
    return value;
}

bool JsonField::boolean() const {
    if (!node_->is_boolean()) fail("expected true or false, got " + type_name(*node_));
    return node_->get<bool>();
}

std::vector<double> JsonField::numbers(std::size_t expected_count) const {
    const std::size_t n = array_size();
    if (n != expected_count) {
        fail("expected " + std::to_string(expected_count) + " numbers, got " + std::to_string(n));
    }
    std::vector<double> values(n);
    for (std::size_t i = 0; i < n; ++i)
        values[i] = at(i).number();
    return values;
}

Eigen::Matrix4d JsonField::matrix4() const {
    if (array_size() != 4)
        fail("expected a 4x4 matrix (4 rows), got " + std::to_string(array_size()) + " rows");
    Eigen::Matrix4d matrix;
    for (std::size_t r = 0; r < 4; ++r) {
        const std::vector<double> row = at(r).numbers(4);
        for (std::size_t c = 0; c < 4; ++c) {
            matrix(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
        }
    }
    return matrix;
}

core::SE3 JsonField::transform() const {
    const Eigen::Matrix4d matrix = matrix4();
    const core::RigidCheck check = core::check_rigid(matrix);
    if (!check.ok) {
        if (check.bottom_row_error > 1e-6) fail("not a rigid transform: last row is not 0 0 0 1");
        if (check.determinant < 0.0)
            fail("not a rigid transform: rotation is a reflection (det < 0)");
        fail("not a rigid transform: rotation is not orthonormal (|R^T R - I| = " +
             number_text(check.orthogonality_error) + ")");
    }
    return core::SE3::from_matrix(matrix);
}

core::SE3 JsonField::transform_snapped(double tolerance) const {
    const Eigen::Matrix4d matrix = matrix4();
    const core::RigidCheck check = core::check_rigid(matrix, tolerance);
    if (!check.ok) {
        if (check.bottom_row_error > tolerance) {
            fail("not a rigid transform: last row is not 0 0 0 1");
        }
        if (check.determinant < 0.0) {
            fail("not a rigid transform: rotation is a reflection (det < 0)");
        }
        fail("not a rigid transform: rotation is not orthonormal (|R^T R - I| = " +
             number_text(check.orthogonality_error) + ", more than " + number_text(tolerance) +
             ")");
    }
    // The nearest rotation (polar decomposition by SVD), so that what is written is rigid to
    // round-off whatever the input's precision.
    const Eigen::Matrix3d m = matrix.topLeftCorner<3, 3>();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return {svd.matrixU() * svd.matrixV().transpose(), matrix.topRightCorner<3, 1>()};
}

}  // namespace zopp::io
