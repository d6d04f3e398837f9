// exr_agree A.exr B.exr TOLERANCE: whether two renders agree to a relative tolerance in every
// pixel and channel (|a - b| <= TOLERANCE max(|a|, |b|)), for the cluster tests' shell script.
// Prints the worst relative difference; exit 0 when within, 1 when not, 2 on bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "core/image_file.h"

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: exr_agree A.exr B.exr TOLERANCE\n");
        return 2;
    }
    try {
        const senca::Image a = senca::read_image(argv[1], senca::OutputEncoding::Linear);
        const senca::Image b = senca::read_image(argv[2], senca::OutputEncoding::Linear);
        const double tolerance = std::atof(argv[3]);
        if (a.width != b.width || a.height != b.height) {
            std::printf("sizes differ: %dx%d and %dx%d\n", a.width, a.height, b.width, b.height);
            return 1;
        }
        double worst = 0;
        size_t lit = 0;
        for (size_t i = 0; i < a.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double x = a.pixels[i][c], y = b.pixels[i][c], scale = std::max(std::abs(x), std::abs(y));
                if (x != 0) ++lit;
                if (scale > 0) worst = std::max(worst, std::abs(x - y) / scale);
            }
        std::printf("worst relative difference %.3g over %dx%d pixels (%zu channels lit)\n", worst, a.width, a.height, lit);
        return worst <= tolerance && lit > 0 ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "exr_agree: %s\n", e.what());
        return 2;
    }
}
