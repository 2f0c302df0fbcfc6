// SPDX-License-Identifier: MIT
// Follows a batch as its jobs run, for either executor: rereads the jobs' records, rewrites
// OUT/status.json when something changed, and draws the progress line (done / failed / running,
// ETA) on a terminal, or prints it on each change otherwise.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "zopp/batch/manifest.hpp"
#include "zopp/batch/status.hpp"

namespace zopp::batch {

class BatchTracker {
  public:
    BatchTracker(const Manifest& manifest, std::filesystem::path out, bool terminal);
    /// Rereads the records; returns them.
    const std::vector<NamedStatus>& update();
    /// Ends the progress line and writes the final status.json.
    void finish();
    [[nodiscard]] const std::vector<NamedStatus>& statuses() const { return statuses_; }

  private:
    const Manifest& manifest_;
    std::filesystem::path out_;
    bool terminal_;
    std::vector<NamedStatus> statuses_;
    std::string last_line_;
    std::string last_json_;
    std::size_t finished_at_start_ = 0;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace zopp::batch
