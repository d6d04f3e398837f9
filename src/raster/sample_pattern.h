// Where the supersamples of a pixel lie, in 1/256ths of a pixel from its top-left corner.
#pragma once

#include <array>

namespace senca {

constexpr int kSubpixelBits = 8;  // vertices snap to 1/256 pixel
constexpr int kSubpixelScale = 1 << kSubpixelBits;

struct SampleOffset {
    int x, y;
};

struct SamplePattern {
    int count = 1;
    std::array<SampleOffset, 16> offsets{};
};

// 1: the pixel centre (OpenGL's sample point). 4: the rotated grid, no two samples on one
// row or column. 16: a 4x4 grid sheared so all 16 rows and columns differ (an n-rooks
// pattern). The count must be 1, 4 or 16.
SamplePattern sample_pattern(int count);

}  // namespace senca
