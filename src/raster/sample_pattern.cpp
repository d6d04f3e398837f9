#include "raster/sample_pattern.h"

#include <stdexcept>

namespace senca {

SamplePattern sample_pattern(int count) {
    SamplePattern p;
    p.count = count;
    if (count == 1) {
        p.offsets[0] = {128, 128};
    } else if (count == 4) {
        // (3/8, 1/8), (7/8, 3/8), (1/8, 5/8), (5/8, 7/8)
        p.offsets[0] = {96, 32};
        p.offsets[1] = {224, 96};
        p.offsets[2] = {32, 160};
        p.offsets[3] = {160, 224};
    } else if (count == 16) {
        // x = (i + (j + 1/2) / 4) / 4, y = (j + (i + 1/2) / 4) / 4 for the 4x4 cells (i, j).
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) p.offsets[j * 4 + i] = {64 * i + 16 * j + 8, 64 * j + 16 * i + 8};
    } else {
        throw std::invalid_argument("samples per pixel must be 1, 4 or 16");
    }
    return p;
}

}  // namespace senca
