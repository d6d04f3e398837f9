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
    if (width <= 0 || height <= 0) return std::nullopt;  // refused by stb
    // Flat (uncompressed) data is 4 bytes a pixel, which stb reads as zeros past the end of the
    // file: a header claiming millions of pixels over a few bytes would take seconds to decode.
    const auto flat_error = [&](size_t from) -> std::optional<std::string> {
        const double needed = 4.0 * double(width) * double(height);
        if (double(file.size()) - double(from) >= needed) return std::nullopt;
        return "the file ends before its " + std::to_string(width) + " x " + std::to_string(height) +
               " pixels do (truncated data)";
    };
    if (width < 8 || width >= 32768) return flat_error(at);
    for (long y = 0; y < height; ++y) {
        const size_t scanline_start = at;
        const int c1 = next(), c2 = next(), high = next();
        // Flat from here on: stb decodes the whole image flat from this scanline's bytes.
        if (c1 != 2 || c2 != 2 || (high & 0x80)) return flat_error(scanline_start);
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
