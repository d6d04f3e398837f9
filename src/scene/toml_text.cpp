#include "scene/toml_text.h"

#include <algorithm>
#include <charconv>

#include "core/error.h"
#include "scene/key_suggestion.h"

namespace senca {

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }
int line_of(const toml::key& key) { return static_cast<int>(key.source().begin.line); }

// Built piecewise: "'" + std::string(s) trips a false -Wrestrict in GCC 12 at -O3 (GCC PR 105651).
std::string in_quotes(std::string_view s) {
    std::string r(1, '\'');
    r += s;
    r += '\'';
    return r;
}

namespace {
template <typename T>
std::string shortest(T v) {
    char buffer[64];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    return ec == std::errc() ? std::string(buffer, end) : std::to_string(v);
}
}  // namespace

std::string number_text(float v) { return shortest(v); }
std::string number_text(double v) { return shortest(v); }

std::string type_text(toml::node_type type) {
    switch (type) {
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a floating-point number";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::array: return "an array";
        case toml::node_type::table: return "a table";
        case toml::node_type::date: return "a date";
        case toml::node_type::time: return "a time";
        case toml::node_type::date_time: return "a date-time";
        default: return "nothing";
    }
}

std::string choices_text(Keys names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
        // Appended piecewise for the same GCC 12 false warning as in_quotes.
        s += '"';
        s += names[i];
        s += '"';
    }
    return s;
}

std::string keys_text(Keys names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i) s += ", ";
        s += names[i];
    }
    return s;
}

size_t choice_index(const std::string& value, Keys names, const std::string& label, const std::string& file, int line) {
    for (size_t i = 0; i < names.size(); ++i)
        if (value == names[i]) return i;
    std::string message = label + " must be " + choices_text(names) + " (got \"" + value + "\")";
    if (auto suggestion = nearest_key(value, names)) message += "; did you mean \"" + *suggestion + "\"?";
    throw InputError(file, line, message);
}

void reject_unknown_keys(const toml::table& table, Keys valid, const std::string& where, const std::string& file) {
    const toml::key* earliest = nullptr;
    for (auto&& [key, value] : table) {
        (void)value;
        if (std::find(valid.begin(), valid.end(), key.str()) != valid.end()) continue;
        if (!earliest || line_of(key) < line_of(*earliest)) earliest = &key;
    }
    if (!earliest) return;
    std::string message = "unknown key " + in_quotes(earliest->str()) + " in " + where;
    if (auto suggestion = nearest_key(earliest->str(), valid))
        message += "; did you mean " + in_quotes(*suggestion) + "?";
    else
        message += " (valid keys: " + keys_text(valid) + ")";
    throw InputError(file, line_of(*earliest), message);
}

}  // namespace senca
