// SPDX-License-Identifier: MIT
#include "zopp/batch/tracker.hpp"

#include <cstdio>

#include "zopp/io/json_fields.hpp"

namespace zopp::batch {
namespace {

// What status.json would say, without the running jobs' changing timings: rewrite on change.
std::string fingerprint(const std::vector<NamedStatus>& statuses) {
    std::string text;
    for (const NamedStatus& s : statuses)
        text += s.name + ':' + state_name(s.status.state) + ':' + s.status.stage + ':' +
                std::to_string(s.status.attempts) + ';';
    return text;
}

}  // namespace

BatchTracker::BatchTracker(const Manifest& manifest, std::filesystem::path out, bool terminal)
    : manifest_(manifest),
      out_(std::move(out)),
      terminal_(terminal),
      start_(std::chrono::steady_clock::now()) {
    update();
    const StateCounts c = count_states(statuses_);
    finished_at_start_ = c.done + c.failed;
}

const std::vector<NamedStatus>& BatchTracker::update() {
    statuses_ = read_statuses(manifest_, out_);
    const std::string now = fingerprint(statuses_);
    if (now != last_json_) {
        write_batch_status(out_, statuses_);
        last_json_ = now;
    }
    const StateCounts c = count_states(statuses_);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = eta_seconds(c, finished_at_start_, elapsed);
    const std::string line = progress_line(c, statuses_.size(), eta);
    if (terminal_) {
        std::fprintf(stderr, "\r%s\x1b[K", line.c_str());
    } else if (line.substr(0, line.find("ETA")) != last_line_.substr(0, last_line_.find("ETA"))) {
        std::fprintf(stderr, "%s\n", line.c_str());  // logs: one line per change
    }
    last_line_ = line;
    return statuses_;
}

void BatchTracker::finish() {
    update();
    write_batch_status(out_, statuses_);
    if (terminal_) std::fprintf(stderr, "\n");
}

}  // namespace zopp::batch
