// The words of TOML error messages, shared by every reader of TOML (scene files, texture nodes):
// lines, quoted names, numbers as the user wrote them, and the check for unknown keys.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace senca {

using Keys = std::span<const std::string_view>;

int line_of(const toml::node& node);
int line_of(const toml::key& key);

// 'name', in single quotes.
std::string in_quotes(std::string_view s);
// Shortest round-trip spelling of a number ("0.1", "180", "nan"); floats as floats, so the -0.1 a
// user wrote is not shown as -0.10000000149011612.
std::string number_text(float v);
std::string number_text(double v);
// "a string", "an integer", ...: what a value is, for "must be X, not Y".
std::string type_text(toml::node_type type);
// "a", "a or b", "a, b or c", each in double quotes: the choices of an enumerated key.
std::string choices_text(Keys names);
// a, b, c: a plain list of names.
std::string keys_text(Keys names);

// The index of `value` among `names`; otherwise InputError(file, line, LABEL + ' must be "a", "b"
// or "c" (got "x")' + '; did you mean "b"?' when one is near). `label` names the key in
// messages ("'mode' in [fog]").
size_t choice_index(const std::string& value, Keys names, const std::string& label, const std::string& file, int line);

// One of a fixed set of strings mapped to a value (an enum): `fallback` when the key is absent
// (`value` empty), values[i] for names[i], the error of choice_index for anything else. The one
// implementation behind the readers of scene files and texture nodes; `line` is the value's.
template <typename E, size_t N>
E choice(const std::optional<std::string>& value, E fallback, const std::string_view (&names)[N], const E (&values)[N],
         const std::string& label, const std::string& file, int line) {
    return value ? values[choice_index(*value, names, label, file, line)] : fallback;
}

// Unknown keys are errors, the earliest in the file first, with the nearest valid key:
// InputError(file, its line, "unknown key 'k' in WHERE; did you mean 'x'?" or "... (valid keys: ...)").
void reject_unknown_keys(const toml::table& table, Keys valid, const std::string& where, const std::string& file);

}  // namespace senca
