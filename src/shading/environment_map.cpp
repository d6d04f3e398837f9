#include "shading/environment_map.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>

#include "core/parallel.h"

namespace senca {

namespace {

// Lobe weights below this share of the peak are left out (a Gaussian-like lobe loses 1e-3 of
// its energy there, and the division by the kept weights' sum puts it back).
constexpr double kLobeCutoff = 1e-3;
// The smallest prefiltered level: coarser than any lobe that needs it.
constexpr int kMinLevelWidth = 64;

// Half the resolution in each direction, each texel the solid-angle weighted mean of the 2x2
// texels it covers (rows weighted by their band's area, so the reduction keeps the energy).
// An odd width or height clamps the last pair to one texel.
Image halved(const Image& source) {
    const int w = source.width, h = source.height;
    Image out(std::max(1, (w + 1) / 2), std::max(1, (h + 1) / 2));
    auto band = [h](int y) { return std::cos(kPi * float(y) / float(h)) - std::cos(kPi * float(y + 1) / float(h)); };
    for (int y = 0; y < out.height; ++y) {
        const int y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
        const float b0 = band(y0), b1 = y1 == y0 ? 0.0f : band(y1);
        const float inv = 1.0f / (2.0f * (b0 + b1));
        for (int x = 0; x < out.width; ++x) {
            const int x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
            out.at(x, y) = ((source.at(x0, y0) + source.at(x1, y0)) * b0 + (source.at(x0, y1) + source.at(x1, y1)) * b1) * inv;
        }
    }
    return out;
}

// The source convolved with the normalised lobe max(0, r.s)^n (see the header), at the
// source's own resolution.
Image convolved(const Image& source, double exponent) {
    const int w = source.width, h = source.height;
    std::vector<double> cos_theta(static_cast<size_t>(h)), sin_theta(static_cast<size_t>(h)), band(static_cast<size_t>(h));
    for (int y = 0; y < h; ++y) {
        const double theta = M_PI * (y + 0.5) / h;
        cos_theta[size_t(y)] = std::cos(theta);
        sin_theta[size_t(y)] = std::sin(theta);
        // The solid angle of a texel of row y, over 2 pi / w (a common factor, which cancels).
        band[size_t(y)] = std::cos(M_PI * y / h) - std::cos(M_PI * (y + 1) / h);
    }
    const int half = w / 2;
    std::vector<double> cos_offset(static_cast<size_t>(half) + 1);
    for (int j = 0; j <= half; ++j) cos_offset[size_t(j)] = std::cos(2.0 * M_PI * j / w);
    // The lobe's support: r.s >= cos_cut (n = 0: the hemisphere about r).
    const double cos_cut = exponent > 0 ? std::pow(kLobeCutoff, 1.0 / exponent) : 0.0;
    const double theta_cut = std::acos(cos_cut);
    const double row_angle = M_PI / h, column_angle = 2.0 * M_PI / w;

    Image out(w, h);
    parallel::parallel_for(tbb::blocked_range<int>(0, h, 1), [&](const tbb::blocked_range<int>& rows) {
        std::vector<double> sum(static_cast<size_t>(w) * 3);
        std::vector<double> weights;
        for (int yo = rows.begin(); yo != rows.end(); ++yo) {
            std::fill(sum.begin(), sum.end(), 0.0);
            double total = 0;
            const double co = cos_theta[size_t(yo)], so = sin_theta[size_t(yo)];
            const int reach = int(std::ceil(theta_cut / row_angle));
            for (int ys = std::max(0, yo - reach); ys <= std::min(h - 1, yo + reach); ++ys) {
                const double cs = cos_theta[size_t(ys)], ss = sin_theta[size_t(ys)];
                // The columns of row ys inside the support: cos(dphi) >= (cos_cut - co cs) / (so ss).
                int first, last;  // column offsets j in [first, last]
                const double denominator = so * ss;
                const double q = denominator > 0 ? (cos_cut - co * cs) / denominator : (co * cs >= cos_cut ? -2.0 : 2.0);
                if (q > 1.0) continue;
                const int reach_j = q <= -1.0 ? half : int(std::floor(std::acos(q) / column_angle));
                if (reach_j >= half) {
                    first = -half, last = w - 1 - half;  // the whole row, each column once
                } else {
                    first = -reach_j, last = reach_j;
                }
                weights.assign(size_t(last - first + 1), 0.0);
                for (int j = first; j <= last; ++j) {
                    const double c = co * cs + so * ss * cos_offset[size_t(std::abs(j))];
                    if (!(c > 0)) continue;
                    const double lobe = exponent > 0 ? std::pow(c, exponent) : 1.0;
                    weights[size_t(j - first)] = lobe * band[size_t(ys)];
                }
                const float* row = &source.at(0, ys).x;
                for (int j = first; j <= last; ++j) {
                    const double weight = weights[size_t(j - first)];
                    if (weight == 0) continue;
                    total += weight;
                    // out[x] += weight * row[(x + j) mod w], in the two runs that need no wrap.
                    const int shift = ((j % w) + w) % w;
                    const int split = w - shift;  // x < split reads x + shift, the rest x + shift - w
                    double* acc = sum.data();
                    const float* from = row + size_t(shift) * 3;
                    for (int i = 0; i < split * 3; ++i) acc[i] += weight * double(from[i]);
                    acc += size_t(split) * 3;
                    for (int i = 0; i < shift * 3; ++i) acc[i] += weight * double(row[i]);
                }
            }
            const double inv = total > 0 ? 1.0 / total : 0.0;
            for (int x = 0; x < w; ++x)
                out.at(x, yo) = Color(float(sum[size_t(x) * 3] * inv), float(sum[size_t(x) * 3 + 1] * inv),
                                      float(sum[size_t(x) * 3 + 2] * inv));
        }
    });
    return out;
}

}  // namespace

float EnvironmentMap::lobe_exponent(float roughness) {
    const double alpha = double(std::clamp(roughness, 0.0f, 1.0f)) * double(roughness);
    if (!(alpha > 0)) return INFINITY;
    return float(std::max(0.0, 2.0 / (alpha * alpha) - 2.0));
}

EnvironmentMap::EnvironmentMap(const Color& constant) : constant_(constant) {}

EnvironmentMap::EnvironmentMap(const Environment& environment)
    : scale_(environment.intensity), rotation_(radians(environment.rotation_degrees)) {
    if (!environment.has_image()) {
        constant_ = environment.color * environment.intensity;
        return;
    }
    source_ = &environment.image;
    // The reduction chain: the map, then halved down to kMinLevelWidth.
    std::vector<Image> chain;
    for (const Image* smaller = source_; smaller->width > kMinLevelWidth && smaller->height > 1;) {
        Image next = halved(*smaller);
        chain.push_back(std::move(next));
        smaller = &chain.back();  // (the vector may have moved: re-read after each push)
    }
    // Each level on the coarsest image of the chain whose texels (2 pi / width) are at most the
    // lobe's width 1 / sqrt(n).
    for (int k = 1; k < kLevels; ++k) {
        const double n = lobe_exponent(level_roughness(k));
        const double needed_width = std::max(double(kMinLevelWidth), 2.0 * M_PI * std::sqrt(std::max(1.0, n)));
        const Image* base = source_;
        for (const Image& image : chain)
            if (image.width >= needed_width) base = &image;
        levels_.push_back(convolved(*base, n));
    }
}

Color EnvironmentMap::lookup(const Image& image, const Vec3& direction) const {
    const Vec2 uv = environment_uv(rotate_about_y(direction, -rotation_));
    const int w = image.width, h = image.height;
    // Texel (x, y) is centred on ((x + 0.5) / w, (y + 0.5) / h).
    const float s = uv.x * float(w) - 0.5f, t = uv.y * float(h) - 0.5f;
    const float fs = std::floor(s), ft = std::floor(t);
    const float ax = s - fs, ay = t - ft;
    const int x0 = ((int(fs) % w) + w) % w, x1 = (x0 + 1) % w;
    const int y0 = std::clamp(int(ft), 0, h - 1), y1 = std::clamp(int(ft) + 1, 0, h - 1);
    const Color top = lerp(image.at(x0, y0), image.at(x1, y0), ax);
    const Color bottom = lerp(image.at(x0, y1), image.at(x1, y1), ax);
    return lerp(top, bottom, ay) * scale_;
}

Color EnvironmentMap::radiance(const Vec3& direction) const {
    if (!source_) return constant_;
    return lookup(*source_, direction);
}

Color EnvironmentMap::prefiltered(const Vec3& direction, float roughness) const {
    if (!source_) return constant_;
    const float t = std::clamp(roughness, 0.0f, 1.0f) * float(kLevels - 1);
    const int k = std::min(int(t), kLevels - 2);
    const float f = t - float(k);
    const Color a = lookup(level(k), direction);
    if (f == 0.0f) return a;
    return lerp(a, lookup(level(k + 1), direction), f);
}

}  // namespace senca
