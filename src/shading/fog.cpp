#include "shading/fog.h"

namespace senca {

FogModel::FogModel(const Fog& fog, const Camera& camera) : fog_(fog), eye_(camera.position), forward_(camera.forward()) {}

float FogModel::distance(const Vec3& p) const {
    Vec3 d = p - eye_;
    return fog_.distance == FogDistance::Radial ? length(d) : std::fabs(dot(d, forward_));
}

float FogModel::factor(float z) const {
    float f = 1.0f;
    switch (fog_.mode) {
        case FogMode::None: return 1.0f;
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
