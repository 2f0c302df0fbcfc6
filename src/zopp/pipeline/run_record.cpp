// SPDX-License-Identifier: MIT
#include "zopp/pipeline/run_record.hpp"

#include "zopp/io/error.hpp"
#include "zopp/io/json_fields.hpp"
#include "zopp/pipeline/fingerprint.hpp"

namespace zopp::pipeline {

std::optional<RunRecord> read_run_record(const std::filesystem::path& run_dir) {
    const std::filesystem::path path = run_dir / "run.json";
    if (!std::filesystem::exists(path)) return std::nullopt;
    const io::Json document = io::load_json_file(path, kRunFormat);
    const io::JsonField root = io::root_field(path, document);
    RunRecord record;
    record.zopp_version = root["zopp_version"].string();
    const io::JsonField sequence = root["sequence"];
    record.sequence_path = sequence["path"].string();
    record.sequence_name = sequence["name"].string();
    record.sequence_fingerprint = sequence["fingerprint"].string();
    record.config = root["config"].json();
    record.threads = static_cast<int>(root["threads"].unsigned_integer(1 << 16));
    const io::JsonField stages = root["stages"];
    if (!stages.json().is_object()) stages.fail("expected an object of stages");
    for (const auto& [name, value] : stages.json().items()) {
        const io::JsonField stage = stages[name];
        StageRecord stage_record;
        stage_record.fingerprint = stage["fingerprint"].string();
        stage_record.seconds = stage["seconds"].number();
        const io::JsonField counts = stage["counts"];
        if (!counts.json().is_object()) counts.fail("expected an object of counts");
        for (const auto& [count_name, count_value] : counts.json().items()) {
            stage_record.counts[count_name] = counts[count_name].number();
        }
        if (const auto frame_seconds = stage.optional("frame_seconds")) {
            stage_record.frame_seconds = frame_seconds->numbers(frame_seconds->array_size());
        }
        record.stages[name] = stage_record;
    }
    return record;
}

void write_run_record(const std::filesystem::path& run_dir, const RunRecord& record) {
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [name, stage] : record.stages) {
        stages[name] = {{"fingerprint", stage.fingerprint},
                        {"seconds", stage.seconds},
                        {"counts", stage.counts}};
        if (!stage.frame_seconds.empty()) stages[name]["frame_seconds"] = stage.frame_seconds;
    }
    io::write_json_atomic(run_dir / "run.json", {{"format", kRunFormat},
                                                 {"zopp_version", record.zopp_version},
                                                 {"sequence",
                                                  {{"path", record.sequence_path},
                                                   {"name", record.sequence_name},
                                                   {"fingerprint", record.sequence_fingerprint}}},
                                                 {"config", record.config},
                                                 {"threads", record.threads},
                                                 {"stages", stages}});
}

void check_run_matches_sequence(const std::filesystem::path& run_dir, const std::filesystem::path& sequence) {
    const auto record = read_run_record(run_dir);
    if (record && record->sequence_fingerprint != sequence_fingerprint(sequence)) {
        throw io::InputError(run_dir / "run.json", "this run was made from another sequence ('" +
                                                       record->sequence_name + "' at " + record->sequence_path + ")");
    }
}

}  // namespace zopp::pipeline
