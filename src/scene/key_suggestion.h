// "Did you mean ...?": the nearest valid name to a misspelt one, for error messages.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace senca {

// Optimal string alignment distance (Levenshtein plus adjacent transpositions, each edit
// costing 1), so "ouptut" is one edit from "output" as a reader would count it.
size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `name` (compared case-insensitively), when it is close enough to
// be a plausible misspelling: at most 1 + length / 4 edits (ties go to the earlier candidate);
// failing that, a candidate that starts the name or that the name starts (3 letters at least).
std::optional<std::string> nearest_key(std::string_view name, std::span<const std::string_view> candidates);

}  // namespace senca
