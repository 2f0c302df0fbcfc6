// SPDX-License-Identifier: MIT
#include "zopp/batch/batch_record.hpp"

#include "zopp/io/error.hpp"
#include "zopp/io/json_fields.hpp"

namespace zopp::batch {
namespace {

using io::Json;
constexpr const char* kRecordFormat = "zopp-batch-record/1";

std::filesystem::path record_file(const std::filesystem::path& out) {
    return out / "batch.json";
}

}  // namespace

void write_batch_record(const std::filesystem::path& out, const Manifest& manifest) {
    Json jobs = Json::array();
    for (const BatchJob& job : manifest.jobs) {
        Json j = {{"name", job.name}, {"sequence", job.sequence.string()}};
        if (job.convert)
            j["convert"] = {{"from", job.convert->dataset}, {"input", job.convert->input.string()}};
        jobs.push_back(j);
    }
    io::write_json_atomic(record_file(out), {{"format", kRecordFormat},
                                             {"manifest", manifest.file.string()},
                                             {"config", manifest.config.string()},
                                             {"set", manifest.overrides},
                                             {"jobs", jobs}});
}

Manifest read_batch_record(const std::filesystem::path& out) {
    const std::filesystem::path file = record_file(out);
    if (!std::filesystem::exists(file))
        throw io::InputError(
            out, "not a batch folder (no batch.json): run zopp batch MANIFEST --out it first");
    const Json document = io::load_json_file(file, kRecordFormat);
    const io::JsonField root = io::root_field(file, document);
    Manifest manifest;
    manifest.file = root["manifest"].string();
    manifest.config = root["config"].string();
    const io::JsonField set = root["set"];
    for (std::size_t i = 0; i < set.array_size(); ++i)
        manifest.overrides.push_back(set.at(i).string());
    const io::JsonField jobs = root["jobs"];
    for (std::size_t i = 0; i < jobs.array_size(); ++i) {
        const io::JsonField j = jobs.at(i);
        BatchJob job{j["name"].nonempty_string(), j["sequence"].string(), std::nullopt};
        if (const auto convert = j.optional("convert"))
            job.convert = ConvertSource{(*convert)["from"].string(), (*convert)["input"].string()};
        manifest.jobs.push_back(std::move(job));
    }
    return manifest;
}

const BatchJob& find_job(const Manifest& manifest,
                         const std::filesystem::path& out,
                         const std::string& name) {
    for (const BatchJob& job : manifest.jobs)
        if (job.name == name) return job;
    throw io::InputError(record_file(out), "no job named '" + name + "'");
}

}  // namespace zopp::batch
