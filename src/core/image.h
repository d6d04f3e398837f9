// Film: a linear float RGB image, the renderers' output before any encoding.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/color.h"

namespace senca {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<Color> pixels;  // row-major, row 0 at the top

    Image() = default;
    Image(int w, int h, Color fill = {}) : width(w), height(h), pixels(size_t(w) * size_t(h), fill) {}

    Color& at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
    const Color& at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
};

// How linear values become the 8-bit code values of PNG and PPM files.
enum class OutputEncoding { Srgb, Linear };

// The 8-bit code value of one linear channel: round(255 * encode(clamp(v, 0, 1))).
uint8_t encode_8bit(float linear, OutputEncoding encoding);

}  // namespace senca
