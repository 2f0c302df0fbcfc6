// SPDX-License-Identifier: MIT
#include "cli_errors.hpp"

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "zopp/io/error.hpp"

namespace zopp::cli {
namespace {

// One line: newlines inside a message (from a library) would break the contract.
void print_error(const std::string& message) {
    std::string line = message;
    for (char& c : line) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    std::fprintf(stderr, "zopp: error: %s\n", line.c_str());
}

}  // namespace

int run_guarded(const std::function<int()>& body) {
    try {
        return body();
    } catch (const io::InputError& error) {
        print_error(error.what());
        return kExitBadInput;
    } catch (const std::invalid_argument& error) {
        print_error(error.what());
        return kExitUsage;
    } catch (const std::bad_alloc&) {
        print_error("out of memory");
        return kExitBadInput;
    } catch (const std::exception& error) {
        // Disk full, permission denied, ...: the environment, reported like bad input.
        print_error(error.what());
        return kExitBadInput;
    }
}

}  // namespace zopp::cli
