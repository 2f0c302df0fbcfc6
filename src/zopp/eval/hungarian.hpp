// SPDX-License-Identifier: MIT
// The Hungarian method lives in the core (core/assignment.hpp) so that the stage libraries
// (association, paper 3.1.2) can use it too; the evaluator's name stays.
#pragma once

#include "zopp/core/assignment.hpp"

namespace zopp::eval {

using core::max_weight_assignment;

}  // namespace zopp::eval
