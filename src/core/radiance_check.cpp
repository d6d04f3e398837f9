#include "core/radiance_check.h"

#include <cstdlib>

namespace senca {

std::optional<std::string> radiance_run_length_error(std::span<const unsigned char> file) {
    size_t at = 0;
    // stb's reader returns 0 past the end of the data.
    const auto next = [&]() -> int { return at < file.size() ? file[at++] : (++at, 0); };
    const auto line = [&] {
        std::string text;
        while (at < file.size() && file[at] != '\n') text.push_back(char(file[at++]));
        ++at;
        return text;
    };
    line();  // "#?RADIANCE" (stb checks it)
    while (at < file.size() && !line().empty()) {
    }
    const std::string resolution = line();
    // "-Y H +X W": anything else stb refuses itself.
    if (resolution.compare(0, 3, "-Y ") != 0) return std::nullopt;
    char* end = nullptr;
    const long height = std::strtol(resolution.c_str() + 3, &end, 10);
    while (*end == ' ') ++end;
    if (std::string_view(end).substr(0, 3) != "+X ") return std::nullopt;
    const long width = std::strtol(end + 3, nullptr, 10);
    if (width < 8 || width >= 32768 || height <= 0) return std::nullopt;  // flat data, or refused by stb
    for (long y = 0; y < height; ++y) {
        const int c1 = next(), c2 = next(), high = next();
        if (c1 != 2 || c2 != 2 || (high & 0x80)) return std::nullopt;  // flat from here on
        if (((high << 8) | next()) != width) return std::nullopt;   // stb refuses the length
        for (int component = 0; component < 4; ++component) {
            for (long x = 0; x < width;) {
                int count = next();
                if (count > 128) {
                    next();
                    count -= 128;
                } else if (count == 0) {
                    return "scanline " + std::to_string(y) + ": a run-length count of 0 (truncated or corrupt data)";
                } else {
                    at += size_t(count);
                }
                if (count > width - x) return std::nullopt;  // stb refuses it
                x += count;
            }
        }
    }
    return std::nullopt;
}

}  // namespace senca
