#include "trace/environment_light.h"

#include <cmath>
#include <vector>

#include "trace/sampling.h"

namespace senca::trace {
namespace {

// Rec. ITU-R BT.709 luminance of linear RGB.
float rec709_luminance(const Color& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

bool is_zero(const Color& c) { return !(c.x > 0 || c.y > 0 || c.z > 0); }

}  // namespace

EnvironmentLight::EnvironmentLight(const Scene& scene) {
    if (scene.environment) {
        build(*scene.environment);
    } else {
        constant_ = scene.output.background;
        black_ = is_zero(constant_);
    }
}

EnvironmentLight::EnvironmentLight(const Environment& environment) { build(environment); }

void EnvironmentLight::build(const Environment& environment) {
    rotation_ = radians(environment.rotation_degrees);
    if (!environment.has_image()) {
        constant_ = environment.color * environment.intensity;
        black_ = is_zero(constant_);
        return;
    }
    image_ = &environment.image;
    scale_ = environment.intensity;
    const int w = image_->width, h = image_->height;
    std::vector<float> lum(size_t(w) * size_t(h));
    for (size_t i = 0; i < lum.size(); ++i) lum[i] = rec709_luminance(image_->pixels[i]);
    // The mean of the bilinear interpolant over texel (x, y): weights 1/8, 3/4, 1/8 of the
    // texel and its neighbours along each axis (u wraps, v clamps, as the lookup does).
    auto at = [&](int x, int y) { return lum[size_t(std::clamp(y, 0, h - 1)) * size_t(w) + size_t((x + w) % w)]; };
    const float k[3] = {0.125f, 0.75f, 0.125f};
    std::vector<float> weights(lum.size());
    for (int y = 0; y < h; ++y) {
        const float sin_theta = std::sin(kPi * (float(y) + 0.5f) / float(h));
        for (int x = 0; x < w; ++x) {
            float mean = 0;
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 3; ++i) mean += k[j] * k[i] * at(x + i - 1, y + j - 1);
            weights[size_t(y) * size_t(w) + size_t(x)] = mean * sin_theta;
        }
    }
    distribution_ = Distribution2D(weights, size_t(w), size_t(h));
    black_ = !(distribution_.integral() > 0) || !(scale_ > 0);
}

Vec2 EnvironmentLight::uv_of(const Vec3& direction) const {
    return environment_uv(rotate_about_y(direction, -rotation_));
}

Vec3 EnvironmentLight::direction_of(Vec2 uv) const { return rotate_about_y(environment_direction(uv), rotation_); }

Color EnvironmentLight::lookup(Vec2 uv) const {
    const int w = image_->width, h = image_->height;
    // Texel (x, y) is centred on ((x + 0.5) / w, (y + 0.5) / h).
    const float s = uv.x * float(w) - 0.5f, t = uv.y * float(h) - 0.5f;
    const float fs = std::floor(s), ft = std::floor(t);
    const float ax = s - fs, ay = t - ft;
    const int x0 = ((int(fs) % w) + w) % w, x1 = (x0 + 1) % w;
    const int y0 = std::clamp(int(ft), 0, h - 1), y1 = std::clamp(int(ft) + 1, 0, h - 1);
    const Color top = lerp(image_->at(x0, y0), image_->at(x1, y0), ax);
    const Color bottom = lerp(image_->at(x0, y1), image_->at(x1, y1), ax);
    return lerp(top, bottom, ay) * scale_;
}

Color EnvironmentLight::radiance(const Vec3& direction) const {
    if (black_) return {0, 0, 0};
    if (!image_) return constant_;
    return lookup(uv_of(direction));
}

std::optional<EnvironmentSample> EnvironmentLight::sample(Vec2 u, const Vec3& n) const {
    if (black_) return std::nullopt;
    if (!image_) {
        const Frame frame = Frame::from_normal(n);
        const Vec3 local = sample_cosine_hemisphere(u);
        const float pdf = cosine_hemisphere_pdf(local.z);
        if (!(pdf > 0)) return std::nullopt;
        return EnvironmentSample{normalize(frame.to_world(local)), constant_, pdf};
    }
    float map_pdf = 0;
    const Vec2 uv = distribution_.sample(u, &map_pdf);
    const float sin_theta = std::sin(kPi * uv.y);
    if (!(map_pdf > 0) || !(sin_theta > 0)) return std::nullopt;
    return EnvironmentSample{direction_of(uv), lookup(uv), map_pdf / (2.0f * kPi * kPi * sin_theta)};
}

float EnvironmentLight::pdf(const Vec3& wi, const Vec3& n) const {
    if (black_) return 0.0f;
    if (!image_) return cosine_hemisphere_pdf(dot(wi, n));
    const Vec3 d = rotate_about_y(wi, -rotation_);
    const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - d.y * d.y));
    if (!(sin_theta > 0)) return 0.0f;
    return distribution_.pdf(environment_uv(d)) / (2.0f * kPi * kPi * sin_theta);
}

}  // namespace senca::trace
