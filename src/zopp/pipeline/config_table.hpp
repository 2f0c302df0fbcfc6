// SPDX-License-Identifier: MIT
// One idiom for a stage's config section: a table that names each key once, next to its field
// and its meaning,
//
//   template <typename Visit> void for_each_key(XConfig& c, Visit&& visit) {
//       visit("voxel_m", c.voxel_m, "output voxel edge");
//       visit("method", c.method, kMethodNames, "paper or 3d");  // an enum: its names
//   }
//
// from which everything else is generated: the section as JSON (its defaults are the struct's),
// the struct from JSON (a missing key keeps its default; a wrong type or an unknown name is an
// error naming "section.key"), and the Markdown table of the docs (a test compares it with the
// stage's doc). Fields are bool, int, std::size_t (a count), double, std::string, a path, an
// enum with a name table, or an angle kept in radians and written in degrees (Degrees). Synth
// scenarios (pipeline/synth_scenario.cpp) use the same tables, one per section.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>

#include "zopp/io/error.hpp"

namespace zopp::pipeline {

/// An enum's values and their names in the config.
template <typename E, std::size_t N>
using EnumNames = std::array<std::pair<const char*, E>, N>;

/// A field kept in radians and configured in degrees: visit("step_deg", Degrees{c.step_rad}, ..).
struct Degrees {
    double& rad;
};

namespace config_table_detail {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

template <typename E, std::size_t N>
const char* name_of(E value, const EnumNames<E, N>& names) {
    for (const auto& [name, v] : names)
        if (v == value) return name;
    return names.front().first;
}

template <typename E, std::size_t N>
std::string list_of(const EnumNames<E, N>& names) {
    std::string out;
    for (const auto& [name, v] : names)
        out += (out.empty() ? "" : ", ") + std::string(name);
    return out;
}

inline io::InputError error(const std::filesystem::path& source,
                            std::string_view section,
                            const char* key,
                            const std::string& what) {
    // The top level of a file (section "") names the key alone.
    const std::string where = section.empty() ? std::string(key) : std::string(section) + "." + key;
    return io::InputError(source, where + ": " + what);
}

// An int field from an integer value, refused outside int's range (rather than wrapped).
inline int int_value(const nlohmann::json& v,
                     const std::filesystem::path& source,
                     std::string_view section,
                     const char* key) {
    const bool fits =
        v.is_number_unsigned()
            ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())
            : v.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                  v.get<std::int64_t>() <= std::numeric_limits<int>::max();
    if (!fits) throw error(source, section, key, "integer out of range");
    return static_cast<int>(v.get<std::int64_t>());
}

struct ToJson {
    nlohmann::json& section;
    template <typename T>
    void operator()(const char* key, const T& value, const char* /*meaning*/) {
        section[key] = value;
    }
    void operator()(const char* key, const std::filesystem::path& value, const char*) {
        section[key] = value.string();
    }
    template <typename E, std::size_t N>
    void operator()(const char* key, const E& value, const EnumNames<E, N>& names, const char*) {
        section[key] = name_of(value, names);
    }
    void operator()(const char* key, Degrees value, const char*) {
        section[key] = value.rad * kDegPerRad;
    }
};

struct FromJson {
    const nlohmann::json& section;
    std::string_view name;
    std::filesystem::path source = "config";  ///< the file errors name
    template <typename T>
    void operator()(const char* key, T& value, const char* /*meaning*/) {
        if (!section.contains(key)) return;  // the default
        const nlohmann::json& v = section.at(key);
        if constexpr (std::is_same_v<T, bool>) {
            if (!v.is_boolean()) throw error(source, name, key, "expected true or false");
        } else if constexpr (std::is_same_v<T, int>) {
            if (!v.is_number_integer()) throw error(source, name, key, "expected an integer");
            value = int_value(v, source, name, key);
            return;
        } else if constexpr (std::is_same_v<T, std::size_t>) {
            // A count: a non-negative integer (a negative one is refused, not wrapped).
            if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<std::int64_t>() < 0))
                throw error(source, name, key, "expected a non-negative integer");
            value = v.get<std::size_t>();
            return;
        } else if constexpr (std::is_same_v<T, std::string>) {
            if (!v.is_string()) throw error(source, name, key, "expected a string");
        } else if constexpr (std::is_same_v<T, std::filesystem::path>) {
            if (!v.is_string()) throw error(source, name, key, "expected a path");
            value = v.get<std::string>();
            return;
        } else {
            static_assert(std::is_same_v<T, double>,
                          "config fields: bool, int, size_t, double, string, path");
            if (!v.is_number()) throw error(source, name, key, "expected a number");
        }
        value = v.get<T>();
    }
    template <typename E, std::size_t N>
    void operator()(const char* key, E& value, const EnumNames<E, N>& names, const char*) {
        if (!section.contains(key)) return;
        const nlohmann::json& v = section.at(key);
        const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
        for (const auto& [n, e] : names) {
            if (text == n) {
                value = e;
                return;
            }
        }
        throw error(source, name, key, "unknown value '" + text + "' (" + list_of(names) + ")");
    }
    void operator()(const char* key, Degrees value, const char* meaning) {
        if (!section.contains(key)) return;  // the default, exactly
        double deg = 0.0;
        (*this)(key, deg, meaning);
        value.rad = deg / kDegPerRad;
    }
};

struct ToMarkdown {
    std::string& rows;
    template <typename T>
    void operator()(const char* key, const T& value, const char* meaning) {
        rows += "| `" + std::string(key) + "` | " + nlohmann::json(value).dump() + " | " + meaning +
                " |\n";
    }
    void operator()(const char* key, const std::filesystem::path& value, const char* meaning) {
        (*this)(key, value.string(), meaning);
    }
    template <typename E, std::size_t N>
    void operator()(const char* key,
                    const E& value,
                    const EnumNames<E, N>& names,
                    const char* meaning) {
        (*this)(key, std::string(name_of(value, names)), meaning);
    }
    void operator()(const char* key, Degrees value, const char* meaning) {
        // Rounded for the reader: 15 degrees, not the radians' 14.999999999999998.
        (*this)(key, std::round(value.rad * kDegPerRad * 1e9) / 1e9, meaning);
    }
};

}  // namespace config_table_detail

/// The section as JSON, every key of the table.
template <typename Config, typename Table>
[[nodiscard]] nlohmann::json config_to_json(const Config& config, Table&& table) {
    Config copy = config;
    nlohmann::json section = nlohmann::json::object();
    table(copy, config_table_detail::ToJson{section});
    return section;
}

/// config[name], or an empty object where config has no such key (a section left out keeps
/// every default).
inline nlohmann::json section_of(const nlohmann::json& config, const char* name) {
    return config.is_object() && config.contains(name) ? config.at(name) : nlohmann::json::object();
}

/// Reads the section's keys into config (name: for errors, "name.key: ..."; "" for a file's top
/// level); missing keys keep what config holds. Throws io::InputError naming source on a bad
/// value.
template <typename Config, typename Table>
void read_config_keys(const nlohmann::json& section,
                      std::string_view name,
                      Config& config,
                      Table&& table,
                      const std::filesystem::path& source = "config") {
    if (!section.is_object())
        throw io::InputError(source, std::string(name) + ": expected a section of settings");
    table(config, config_table_detail::FromJson{section, name, source});
}

/// The struct from a section (name: for errors, "name.key: ..."); missing keys keep the
/// struct's default. Throws io::InputError (file "config") on a bad value.
template <typename Config, typename Table>
[[nodiscard]] Config config_from_json(const nlohmann::json& section,
                                      std::string_view name,
                                      Table&& table) {
    Config config;
    read_config_keys(section, name, config, table);
    return config;
}

/// The docs' table of the section: key, default, meaning, one row per key, in table order.
template <typename Config, typename Table>
[[nodiscard]] std::string config_markdown_table(Table&& table) {
    std::string rows = "| key | default | meaning |\n| --- | --- | --- |\n";
    Config defaults;
    table(defaults, config_table_detail::ToMarkdown{rows});
    return rows;
}

}  // namespace zopp::pipeline
