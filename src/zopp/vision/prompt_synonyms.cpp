// SPDX-License-Identifier: MIT
#include "zopp/vision/prompt_synonyms.hpp"

#include <array>
#include <cctype>
#include <utility>
#include <vector>

namespace zopp::vision {
namespace {

using core::ClassId;

// Normalised phrase -> class: dataset class names (nuScenes, Waymo, Argoverse 2, KITTI) and
// everyday words. The taxonomy's own names need no entry.
constexpr std::array<std::pair<std::string_view, ClassId>, 44> kSynonyms{{
    {"person", ClassId::kPedestrian},
    {"people", ClassId::kPedestrian},
    {"human", ClassId::kPedestrian},
    {"human pedestrian", ClassId::kPedestrian},  // nuScenes human.pedestrian.*
    {"adult", ClassId::kPedestrian},
    {"child", ClassId::kPedestrian},
    {"man", ClassId::kPedestrian},
    {"woman", ClassId::kPedestrian},
    {"walker", ClassId::kPedestrian},
    {"person sitting", ClassId::kPedestrian},  // KITTI Person_sitting
    {"vehicle", ClassId::kCar},                // Waymo TYPE_VEHICLE
    {"vehicle car", ClassId::kCar},            // nuScenes vehicle.car
    {"regular vehicle", ClassId::kCar},        // Argoverse 2
    {"automobile", ClassId::kCar},
    {"van", ClassId::kCar},  // KITTI Van
    {"suv", ClassId::kCar},
    {"vehicle truck", ClassId::kTruck},
    {"box truck", ClassId::kTruck},
    {"lorry", ClassId::kTruck},
    {"vehicle bus", ClassId::kBus},  // vehicle.bus.rigid / bendy
    {"school bus", ClassId::kBus},
    {"articulated bus", ClassId::kBus},
    {"construction vehicle", ClassId::kOtherVehicle},  // nuScenes
    {"vehicle construction", ClassId::kOtherVehicle},
    {"trailer", ClassId::kOtherVehicle},
    {"vehicle trailer", ClassId::kOtherVehicle},
    {"large vehicle", ClassId::kOtherVehicle},  // Argoverse 2
    {"tram", ClassId::kOtherVehicle},           // KITTI
    {"vehicle bicycle", ClassId::kBicycle},
    {"bike", ClassId::kBicycle},
    {"vehicle motorcycle", ClassId::kMotorcycle},
    {"motorbike", ClassId::kMotorcycle},
    {"scooter", ClassId::kMotorcycle},
    {"cyclist", ClassId::kBicyclist},              // Waymo TYPE_CYCLIST, KITTI Cyclist
    {"traffic cone", ClassId::kConstructionCone},  // nuScenes traffic_cone
    {"movable object trafficcone", ClassId::kConstructionCone},
    {"trafficcone", ClassId::kConstructionCone},
    {"cone", ClassId::kConstructionCone},
    {"construction barrel", ClassId::kConstructionCone},  // Argoverse 2
    {"traffic signal", ClassId::kTrafficLight},
    {"traffic sign", ClassId::kSign},
    {"road sign", ClassId::kSign},
    {"stop sign", ClassId::kSign},
    {"lamp post", ClassId::kPole},
}};

std::optional<ClassId> lookup(const std::string& phrase) {
    std::string name = phrase;
    for (char& c : name)
        if (c == ' ') c = '_';
    if (const auto id = core::class_from_name(name); id && *id != ClassId::kUnlabeled) return id;
    for (const auto& [text, id] : kSynonyms)
        if (text == phrase) return id;
    return std::nullopt;
}

// The last word made singular, in the ways English plurals of these nouns go.
std::vector<std::string> singulars(const std::string& phrase) {
    std::vector<std::string> forms;
    const auto ends = [&](std::string_view suffix) {
        return phrase.size() > suffix.size() + 1 &&
               phrase.compare(phrase.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (ends("ies")) forms.push_back(phrase.substr(0, phrase.size() - 3) + "y");
    if (ends("es")) forms.push_back(phrase.substr(0, phrase.size() - 2));
    if (ends("s")) forms.push_back(phrase.substr(0, phrase.size() - 1));
    if (ends("men")) forms.push_back(phrase.substr(0, phrase.size() - 3) + "man");
    return forms;
}

}  // namespace

std::string normalise_prompt(std::string_view text) {
    std::vector<std::string> words;
    std::string word;
    const auto flush = [&] {
        if (!word.empty() && word != "a" && word != "an" && word != "the") words.push_back(word);
        word.clear();
    };
    for (const char raw : text) {
        const auto c = static_cast<unsigned char>(raw);
        if (std::isalnum(c)) {
            word += static_cast<char>(std::tolower(c));
        } else {
            flush();  // spaces, '_', '-', '.', punctuation separate words
        }
    }
    flush();
    std::string phrase;
    for (const std::string& w : words)
        phrase += (phrase.empty() ? "" : " ") + w;
    return phrase;
}

std::optional<core::ClassId> class_of_phrase(std::string_view text) {
    std::string phrase = normalise_prompt(text);
    const auto find = [](const std::string& p) -> std::optional<core::ClassId> {
        if (const auto id = lookup(p)) return id;
        for (const std::string& singular : singulars(p))
            if (const auto id = lookup(singular)) return id;
        return std::nullopt;
    };
    if (const auto id = find(phrase)) return id;
    const bool dotted = text.find('.') != std::string_view::npos;
    std::size_t space = phrase.rfind(' ');
    if (space == std::string::npos) return std::nullopt;
    if (!dotted) return find(phrase.substr(space + 1));  // the head noun: "the red car" -> car
    // A dataset's dotted name falls back to its parents: human.pedestrian.adult -> human
    // pedestrian.
    while (space != std::string::npos) {
        phrase.resize(space);
        if (const auto id = find(phrase)) return id;
        space = phrase.rfind(' ');
    }
    return std::nullopt;
}

}  // namespace zopp::vision
