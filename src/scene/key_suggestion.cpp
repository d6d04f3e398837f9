#include "scene/key_suggestion.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace senca {

namespace {
std::string lower(std::string_view s) {
    std::string r(s);
    for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return r;
}
}  // namespace

size_t edit_distance(std::string_view a, std::string_view b) {
    // Three rows of the dynamic-programming table: the transposition step looks two rows back.
    const size_t n = b.size();
    std::vector<size_t> before(n + 1), previous(n + 1), current(n + 1);
    for (size_t j = 0; j <= n; ++j) previous[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (size_t j = 1; j <= n; ++j) {
            size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                current[j] = std::min(current[j], before[j - 2] + 1);
        }
        std::swap(before, previous);
        std::swap(previous, current);
    }
    return previous[n];
}

std::optional<std::string> nearest_key(std::string_view name, std::span<const std::string_view> candidates) {
    const std::string wanted = lower(name);
    std::optional<std::string> best;
    size_t best_distance = 0;
    for (std::string_view candidate : candidates) {
        size_t d = edit_distance(wanted, lower(candidate));
        size_t limit = 1 + std::max(name.size(), candidate.size()) / 4;
        if (d <= limit && (!best || d < best_distance)) {
            best = std::string(candidate);
            best_distance = d;
        }
    }
    if (best) return best;
    // Otherwise a word that one contains at its start, as "spotlight" holds "spot" and "dir" starts "direction".
    for (std::string_view candidate : candidates) {
        std::string c = lower(candidate);
        size_t shorter = std::min(c.size(), wanted.size());
        if (shorter >= 3 && c.compare(0, shorter, wanted, 0, shorter) == 0) return std::string(candidate);
    }
    return std::nullopt;
}

}  // namespace senca
