// SPDX-License-Identifier: MIT
#include "zopp/batch/manifest.hpp"

#include <algorithm>
#include <set>

#include "zopp/io/convert/convert.hpp"
#include "zopp/io/error.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/pipeline/config.hpp"

namespace zopp::batch {
namespace {

namespace fs = std::filesystem;
using io::Json;

void check_keys(const io::JsonField& field, const std::set<std::string>& allowed) {
    if (!field.json().is_object()) field.fail("expected a map");
    for (const auto& [key, value] : field.json().items()) {
        if (allowed.contains(key)) continue;
        std::string names;
        for (const std::string& name : allowed)
            names += (names.empty() ? "" : ", ") + name;
        field.fail("unknown key '" + key + "' (keys: " + names + ")");
    }
}

fs::path resolve(const fs::path& base, const std::string& text) {
    const fs::path path(text);
    return (path.is_absolute() ? path : base / path).lexically_normal();
}

// The name of a folder or input file: its last component without a dataset extension.
std::string default_name(const fs::path& path) {
    fs::path p = path;
    if (!p.has_filename()) p = p.parent_path();
    return p.has_extension() && !fs::is_directory(p) ? p.stem().string() : p.filename().string();
}

// A convert entry: one job, or (with folder) one job per matching entry of the folder.
std::vector<BatchJob> convert_jobs(const io::JsonField& convert,
                                   const fs::path& base,
                                   const std::optional<std::string>& name) {
    check_keys(convert, {"from", "input", "folder", "suffix"});
    const std::string dataset = convert["from"].nonempty_string();
    const auto& known = io::convertible_datasets();
    if (std::find(known.begin(), known.end(), dataset) == known.end())
        convert["from"].fail("unknown dataset '" + dataset + "'");
    // kitti writes one sequence per frame or per drive into OUT/<id>/: not one job's sequence.
    if (dataset == "kitti")
        convert["from"].fail("kitti converts to several sequences: convert it first and list them");
    const auto input = convert.optional("input");
    const auto folder = convert.optional("folder");
    if (input.has_value() == folder.has_value())
        convert.fail(
            "give exactly one of 'input' (one file or folder) and 'folder' (one job per entry)");
    std::vector<BatchJob> jobs;
    if (input) {
        const fs::path path = resolve(base, input->nonempty_string());
        if (!fs::exists(path)) input->fail("no such file or folder: " + path.string());
        jobs.push_back({name.value_or(default_name(path)), {}, ConvertSource{dataset, path}});
        return jobs;
    }
    if (name) convert.fail("'name' cannot name the many jobs of a 'folder'");
    const fs::path dir = resolve(base, folder->nonempty_string());
    if (!fs::is_directory(dir)) folder->fail("not a folder: " + dir.string());
    const std::string suffix = convert.optional("suffix") ? convert["suffix"].string() : "";
    std::vector<fs::path> entries;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
        const std::string file = entry.path().filename().string();
        if (file.size() >= suffix.size() && file.ends_with(suffix) && file[0] != '.')
            entries.push_back(entry.path());
    }
    std::sort(entries.begin(), entries.end());  // directory order is not reproducible
    if (entries.empty())
        folder->fail("no entry of " + dir.string() + " ends with '" + suffix + "'");
    for (const fs::path& path : entries)
        jobs.push_back({default_name(path), {}, ConvertSource{dataset, path}});
    return jobs;
}

std::vector<BatchJob> entry_jobs(const io::JsonField& entry, const fs::path& base) {
    if (entry.json().is_string()) {
        const fs::path path = resolve(base, entry.nonempty_string());
        return {{default_name(path), path, std::nullopt}};
    }
    check_keys(entry, {"path", "name", "convert"});
    std::optional<std::string> name;
    if (entry.optional("name")) name = entry["name"].nonempty_string();
    const auto path = entry.optional("path");
    const auto convert = entry.optional("convert");
    if (path.has_value() == convert.has_value())
        entry.fail("give exactly one of 'path' (a sequence folder) and 'convert'");
    if (convert) return convert_jobs(*convert, base, name);
    const fs::path folder = resolve(base, path->nonempty_string());
    return {{name.value_or(default_name(folder)), folder, std::nullopt}};
}

}  // namespace

std::string job_name_problem(const std::string& name) {
    if (name.empty() || name == "." || name == "..") return "is not a file name";
    for (const char c : name) {
        if (c == '/') return "contains '/'";
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            return "contains a control character";
    }
    if (name.size() > 200) return "is longer than 200 characters";
    return {};
}

Manifest read_manifest(const fs::path& file) {
    Manifest manifest;
    manifest.file = fs::absolute(file).lexically_normal();
    const Json document = pipeline::load_config_file(manifest.file);
    const io::JsonField root = io::root_field(manifest.file, document);
    check_keys(root, {"format", "config", "set", "sequences"});
    if (root["format"].string() != kManifestFormat)
        root["format"].fail(std::string("expected \"") + kManifestFormat + "\"");
    const fs::path base = manifest.file.parent_path();
    if (root.optional("config")) {
        manifest.config = resolve(base, root["config"].nonempty_string());
        if (!fs::is_regular_file(manifest.config))
            root["config"].fail("no such file: " + manifest.config.string());
    }
    if (const auto set = root.optional("set")) {
        for (std::size_t i = 0; i < set->array_size(); ++i)
            manifest.overrides.push_back(set->at(i).nonempty_string());
    }
    const io::JsonField sequences = root["sequences"];
    std::set<std::string> names;
    for (std::size_t i = 0; i < sequences.array_size(); ++i) {
        for (BatchJob& job : entry_jobs(sequences.at(i), base)) {
            const std::string problem = job_name_problem(job.name);
            if (!problem.empty()) sequences.at(i).fail("name '" + job.name + "' " + problem);
            if (!names.insert(job.name).second)
                sequences.at(i).fail("name '" + job.name + "' is used twice: give each a 'name'");
            manifest.jobs.push_back(std::move(job));
        }
    }
    if (manifest.jobs.empty()) sequences.fail("no sequences");
    return manifest;
}

fs::path job_sequence(const BatchJob& job, const fs::path& out) {
    return job.convert ? out / "sequences" / job.name : job.sequence;
}

fs::path job_run(const BatchJob& job, const fs::path& out) {
    return out / "runs" / job.name;
}

}  // namespace zopp::batch
