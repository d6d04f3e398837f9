// Writes scenes/assets/sky.hdr: a 512 x 256 latitude-longitude sky for scenes/environment.toml
// (no HDR environment map ships with Debian). A clear-sky gradient from a deep blue zenith to
// a pale horizon, a darker ground below, and a small, very bright sun with a soft glow.
// Directions follow docs/scene-format.md: u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi.
//
//   g++ -O2 -std=c++20 scripts/make-sky-hdr.cpp -I/usr/include/stb -lstb -o /tmp/make-sky-hdr
//   /tmp/make-sky-hdr scenes/assets/sky.hdr
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kWidth = 512, kHeight = 256;

struct Rgb {
    double r, g, b;
};
Rgb mix(Rgb a, Rgb b, double t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }

// The sun: 35 degrees above the horizon, toward -x and +z (behind the camera's left shoulder
// in scenes/environment.toml), 2 degrees in radius (four times the real sun, so the disk
// covers ~90 texels), radiance 1400: irradiance 1400 pi (2 deg)^2 = 5.4 at normal incidence,
// about three times the sky's.
constexpr double kSunElevation = 35 * kPi / 180, kSunAzimuth = -130 * kPi / 180;  // phi: map u = 0.139
constexpr double kSunRadius = 2.0 * kPi / 180;
const Rgb kSunRadiance{1400, 1320, 1180};

void direction(double u, double v, double d[3]) {
    const double phi = 2 * kPi * (u - 0.5), theta = kPi * v;
    d[0] = std::sin(theta) * std::sin(phi);
    d[1] = std::cos(theta);
    d[2] = -std::sin(theta) * std::cos(phi);
}

Rgb sky(const double d[3], const double sun[3]) {
    const double y = d[1];
    const double cos_sun = std::clamp(d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2], -1.0, 1.0);
    const double angle = std::acos(cos_sun);
    if (y < 0) {
        // Ground: a warm grey, darker straight down, blended into the horizon over 3 degrees.
        const Rgb ground = mix({0.16, 0.14, 0.11}, {0.07, 0.06, 0.05}, std::min(1.0, -y * 2));
        return mix({0.55, 0.58, 0.62}, ground, std::min(1.0, -y / 0.05));
    }
    // Sky: pale at the horizon, deep blue at the zenith (the gradient by elevation^0.5).
    Rgb c = mix({0.75, 0.82, 0.95}, {0.12, 0.25, 0.65}, std::pow(y, 0.5));
    // The aureole: forward scattering around the sun, falling off over ~10 degrees.
    const double glow = 1.5 * std::exp(-angle / 0.12) + 0.3 * std::exp(-angle / 0.6);
    c = {c.r + glow * 1.0, c.g + glow * 0.9, c.b + glow * 0.7};
    return c;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make-sky-hdr OUT.hdr\n");
        return 2;
    }
    const double sun[3] = {std::cos(kSunElevation) * std::sin(kSunAzimuth), std::sin(kSunElevation),
                           -std::cos(kSunElevation) * std::cos(kSunAzimuth)};
    std::vector<float> pixels(size_t(kWidth) * kHeight * 3);
    // 4 x 4 samples per texel, so the sun's edge is anti-aliased.
    const int n = 4;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            Rgb sum{0, 0, 0};
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    double d[3];
                    direction((x + (i + 0.5) / n) / kWidth, (y + (j + 0.5) / n) / kHeight, d);
                    Rgb c = sky(d, sun);
                    if (d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2] > std::cos(kSunRadius)) c = kSunRadiance;
                    sum = {sum.r + c.r, sum.g + c.g, sum.b + c.b};
                }
            float* p = &pixels[(size_t(y) * kWidth + x) * 3];
            p[0] = float(sum.r / (n * n));
            p[1] = float(sum.g / (n * n));
            p[2] = float(sum.b / (n * n));
        }
    if (!stbi_write_hdr(argv[1], kWidth, kHeight, 3, pixels.data())) {
        std::fprintf(stderr, "make-sky-hdr: cannot write %s\n", argv[1]);
        return 1;
    }
    return 0;
}
