// SPDX-License-Identifier: MIT
#include "zopp/pipeline/config.hpp"

#include <algorithm>
#include <charconv>
#include <functional>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "zopp/io/atomic_file.hpp"
#include "zopp/io/error.hpp"

namespace zopp::pipeline {
namespace {

// YAML 1.2 core schema for plain scalars: integers, floats, booleans, null, else a string.
Json scalar_to_json(const YAML::Node& node) {
    const std::string& text = node.Scalar();
    if (node.Tag() == "!") return text;  // quoted: always a string
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
    if (text == "null" || text == "~" || text.empty()) return nullptr;
    std::int64_t integer = 0;
    auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), integer);
    if (error == std::errc() && end == text.data() + text.size()) return integer;
    double real = 0.0;
    auto [real_end, real_error] = std::from_chars(text.data(), text.data() + text.size(), real);
    if (real_error == std::errc() && real_end == text.data() + text.size()) return real;
    return text;
}

bool is_utf8(const std::string& text) {
    try {
        (void)Json(text).dump();
        return true;
    } catch (const Json::type_error&) {
        return false;
    }
}

// A config is a few hundred values. The limits refuse what is not one before it costs memory:
// YAML aliases are shared nodes, so "b: [*a, *a, ...]" nested a few times expands to billions of
// values (the "billion laughs"), and deep nesting would exhaust the stack.
constexpr std::size_t kMaxConfigValues = 100'000;
constexpr int kMaxConfigDepth = 32;

// YAML to JSON, refusing duplicate keys (YAML forbids them; yaml-cpp keeps the last, so a
// repeated section would silently drop the settings of the first).
struct YamlConverter {
    const std::filesystem::path& source;
    std::size_t values = 0;

    [[noreturn]] void fail(const YAML::Node& node, const std::string& problem) const {
        throw io::InputError(source,
                             "line " + std::to_string(node.Mark().line + 1) + ": " + problem);
    }

    Json convert(const YAML::Node& node, int depth) {
        if (++values > kMaxConfigValues) {
            fail(node, "more than " + std::to_string(kMaxConfigValues) +
                           " values (an alias expanding without end?)");
        }
        if (depth > kMaxConfigDepth) {
            fail(node, "nested deeper than " + std::to_string(kMaxConfigDepth) + " levels");
        }
        switch (node.Type()) {
            case YAML::NodeType::Map: {
                Json object = Json::object();
                for (const auto& entry : node) {
                    if (!entry.first.IsScalar()) fail(entry.first, "a key must be a plain name");
                    const std::string& key = entry.first.Scalar();
                    if (!is_utf8(key)) fail(entry.first, "a key is not valid UTF-8");
                    if (object.contains(key)) fail(entry.first, "duplicate key '" + key + "'");
                    object[key] = convert(entry.second, depth + 1);
                }
                return object;
            }
            case YAML::NodeType::Sequence: {
                Json array = Json::array();
                for (const auto& element : node)
                    array.push_back(convert(element, depth + 1));
                return array;
            }
            case YAML::NodeType::Scalar: {
                // Text must be UTF-8: nlohmann::json refuses to write anything else, so a stray
                // byte failed later, in an error message or in run.json (found by fuzz_config_*).
                Json value = scalar_to_json(node);
                if (value.is_string() && !is_utf8(value.get_ref<const std::string&>())) {
                    fail(node, "text is not valid UTF-8");
                }
                return value;
            }
            default:
                return nullptr;
        }
    }
};

Json yaml_to_json(const YAML::Node& node, const std::filesystem::path& source) {
    YamlConverter converter{source};
    return converter.convert(node, 0);
}

std::string join(const std::vector<std::string>& path) {
    std::string text;
    for (const std::string& part : path)
        text += (text.empty() ? "" : ".") + part;
    return text;
}

// The closest existing key, to suggest on a typo (edit distance at most 3).
std::string suggestion(const Json& object, const std::string& key) {
    std::string best;
    std::size_t best_distance = 4;
    for (const auto& [candidate, value] : object.items()) {
        std::vector<std::size_t> row(candidate.size() + 1);
        for (std::size_t j = 0; j <= candidate.size(); ++j)
            row[j] = j;
        for (std::size_t i = 1; i <= key.size(); ++i) {
            std::size_t diagonal = row[0];
            row[0] = i;
            for (std::size_t j = 1; j <= candidate.size(); ++j) {
                const std::size_t up = row[j];
                row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                                   diagonal + (key[i - 1] == candidate[j - 1] ? 0U : 1U)});
                diagonal = up;
            }
        }
        if (row[candidate.size()] < best_distance) {
            best_distance = row[candidate.size()];
            best = candidate;
        }
    }
    return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

// Converts value to the type of the default it replaces, or explains why it cannot.
Json coerce(const Json& default_value,
            const Json& value,
            const std::string& original_text,
            const std::function<void(const std::string&)>& fail) {
    if (default_value.is_null()) return value;
    if (default_value.is_string()) {
        if (value.is_string()) return value;
        if (!original_text.empty()) return original_text;  // --set name=123 means the text "123"
        fail("expected a string, got " + value.dump());
    }
    if (default_value.is_boolean()) {
        if (value.is_boolean()) return value;
        fail("expected true or false, got " + value.dump());
    }
    if (default_value.is_number_float()) {
        if (value.is_number()) return value.get<double>();
        fail("expected a number, got " + value.dump());
    }
    if (default_value.is_number_integer()) {
        if (value.is_number_integer()) {
            if (default_value.is_number_unsigned() && value.get<std::int64_t>() < 0) {
                fail("expected a non-negative integer, got " + value.dump());
            }
            return value;
        }
        fail("expected an integer, got " + value.dump());
    }
    if (default_value.is_array()) {
        if (!value.is_array()) fail("expected a list, got " + value.dump());
        return value;
    }
    if (default_value.is_object()) {
        if (!value.is_object()) fail("expected a section of keys, got " + value.dump());
        return value;
    }
    return value;
}

// Lays overlay over target (which holds the defaults), key by key.
void merge(Json& target,
           const Json& overlay,
           std::vector<std::string>& path,
           const std::filesystem::path& source) {
    for (const auto& [key, value] : overlay.items()) {
        path.push_back(key);
        auto fail = [&](const std::string& problem) {
            throw io::InputError(source, join(path) + ": " + problem);
        };
        if (!target.is_object() || !target.contains(key)) {
            fail("unknown setting" + (target.is_object() ? suggestion(target, key) : ""));
        }
        Json& slot = target[key];
        if (slot.is_object() && value.is_object() && !slot.empty()) {
            merge(slot, value, path, source);
        } else {
            slot = coerce(slot, value, "", fail);
        }
        path.pop_back();
    }
}

}  // namespace

Override parse_override(const std::string& text) {
    const std::size_t equals = text.find('=');
    if (equals == std::string::npos || equals == 0) {
        throw std::invalid_argument(
            "--set expects key=value (for example lift.kernel_px=15), got '" + text + "'");
    }
    Override result;
    const std::string key = text.substr(0, equals);
    std::size_t start = 0;
    while (start <= key.size()) {
        const std::size_t dot = std::min(key.find('.', start), key.size());
        if (dot == start) throw std::invalid_argument("--set: empty key part in '" + key + "'");
        result.key_path.push_back(key.substr(start, dot - start));
        start = dot + 1;
    }
    result.value_text = text.substr(equals + 1);
    return result;
}

Json load_config_file(const std::filesystem::path& path) {
    return parse_config_text(io::read_file_text(path), path);
}

Json overlay_config(const Json& defaults,
                    const Json& overlay,
                    const std::filesystem::path& source) {
    Json config = defaults;
    std::vector<std::string> path;
    merge(config, overlay, path, source);
    return config;
}

Json parse_config_text(const std::string& text, const std::filesystem::path& path) {
    YAML::Node node;
    try {
        node = YAML::Load(text);
    } catch (const YAML::Exception& error) {
        throw io::InputError(path, "not valid YAML/JSON at line " +
                                       std::to_string(error.mark.line + 1) + ": " + error.msg);
    }
    if (node.IsNull()) return Json::object();
    if (!node.IsMap()) throw io::InputError(path, "expected a map of sections (lift: {...}, ...)");
    return yaml_to_json(node, path);
}

Json resolve_config(const Json& defaults,
                    const std::optional<std::filesystem::path>& file,
                    const std::vector<std::string>& overrides) {
    Json config = defaults;
    std::vector<std::string> path;
    if (file) merge(config, load_config_file(*file), path, *file);
    for (const std::string& text : overrides) {
        const Override override_ = parse_override(text);
        Json value;
        try {
            value = yaml_to_json(YAML::Load(override_.value_text), "--set");
        } catch (const YAML::Exception& error) {
            throw io::InputError("--set", join(override_.key_path) + ": cannot parse value '" +
                                              override_.value_text + "': " + error.msg);
        }
        Json* slot = &config;
        const Json* default_slot = &defaults;
        for (std::size_t i = 0; i < override_.key_path.size(); ++i) {
            const std::string& key = override_.key_path[i];
            // A section whose default is an empty map (prompts: text -> class) is open: --set
            // adds entries, as a config file can (prompts.person=pedestrian).
            const bool open_map = default_slot && default_slot->is_object() &&
                                  default_slot->empty() && slot->is_object() &&
                                  i + 1 == override_.key_path.size();
            if (open_map && !slot->contains(key)) (*slot)[key] = nullptr;
            default_slot = default_slot && default_slot->is_object() && default_slot->contains(key)
                               ? &(*default_slot)[key]
                               : nullptr;
            if (!slot->is_object() || !slot->contains(key)) {
                const std::vector<std::string> prefix(
                    override_.key_path.begin(),
                    override_.key_path.begin() + static_cast<std::ptrdiff_t>(i) + 1);
                throw io::InputError("--set",
                                     join(prefix) + ": unknown setting" +
                                         (slot->is_object() ? suggestion(*slot, key) : ""));
            }
            slot = &(*slot)[key];
        }
        auto fail = [&](const std::string& problem) {
            throw io::InputError("--set", join(override_.key_path) + ": " + problem);
        };
        const std::string original = value.is_string() ? "" : override_.value_text;
        *slot = coerce(*slot, value, original, fail);
    }
    return config;
}

}  // namespace zopp::pipeline
