// SPDX-License-Identifier: MIT
#include "support/run_zopp.hpp"

#include <cstdlib>
#include <sys/wait.h>

#include "zopp/io/atomic_file.hpp"

namespace zopp::test {

CliResult run_zopp(const TempDir& dir, const std::string& arguments) {
    const auto out = dir / "zopp-stdout.txt";
    const auto err = dir / "zopp-stderr.txt";
    const std::string command = std::string(ZOPP_EXE) + " " + arguments + " >" + out.string() +
                                " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, io::read_file_text(out),
            io::read_file_text(err)};
}

}  // namespace zopp::test
