#include "shading/fog.h"

#include <cmath>

namespace senca {

FogModel::FogModel(const Fog& fog, const Camera& camera) : fog_(fog), eye_(camera.position), forward_(camera.forward()) {}

float FogModel::distance(const Vec3& p) const {
    Vec3 d = p - eye_;
    return fog_.distance == FogDistance::Radial ? length(d) : std::fabs(dot(d, forward_));
}

float FogModel::factor_at(const Vec3& p) const {
    if (fog_.mode != FogMode::Height) return factor(distance(p));
    const float length_to_eye = length(p - eye_);
    const double x = double(fog_.falloff) * (double(p.y) - double(eye_.y));
    // (1 - e^(-x)) / x without cancellation near x = 0: -expm1(-x) / x, and its series there.
    const double mean_density = std::abs(x) < 1e-6 ? 1.0 - 0.5 * x : -std::expm1(-x) / x;
    const double tau = double(fog_.density) * length_to_eye *
                       std::exp(-double(fog_.falloff) * (double(eye_.y) - double(fog_.height))) * mean_density;
    return clamp01(float(std::exp(-tau)));
}

float FogModel::factor(float z) const {
    float f = 1.0f;
    switch (fog_.mode) {
        case FogMode::None:
        case FogMode::Height: return 1.0f;
        case FogMode::Linear: f = (fog_.end - z) / (fog_.end - fog_.start); break;
        case FogMode::Exp: f = std::exp(-fog_.density * z); break;
        case FogMode::Exp2: {
            float dz = fog_.density * z;
            f = std::exp(-dz * dz);
            break;
        }
    }
    return clamp01(f);
}

}  // namespace senca
