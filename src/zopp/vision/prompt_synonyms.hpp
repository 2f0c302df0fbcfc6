// SPDX-License-Identifier: MIT
// Prompt text -> class. Users and datasets name classes in many ways ("traffic cone",
// "traffic_cone", "construction_vehicle", "person", "a pedestrian", "human.pedestrian.adult"):
// the text is normalised (lower case; '_', '-', '.' as spaces; articles dropped; a plural's last
// word made singular) and looked up in the taxonomy's names and a table of dataset class names
// and everyday words (docs/vision.md lists it). Anything else is no class: the caller's clear
// error stays.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "zopp/core/taxonomy.hpp"

namespace zopp::vision {

/// The normalised form of a prompt ("A Traffic_Cones" -> "traffic cone").
[[nodiscard]] std::string normalise_prompt(std::string_view text);

/// The class the text names, if the taxonomy or the synonym table knows it.
[[nodiscard]] std::optional<core::ClassId> class_of_phrase(std::string_view text);

}  // namespace zopp::vision
