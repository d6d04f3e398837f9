// Fog: OpenGL's blend of the lit colour toward the fog colour with eye distance.
//
//   C = f C_lit + (1 - f) C_fog, f clamped to [0, 1], with z the eye-space distance:
//   linear  f = (end - z) / (end - start)
//   exp     f = e^(-density z)
//   exp2    f = e^(-(density z)^2)                       (OpenGL 2.1 spec, section 3.10)
//
// z is |z_eye|, the distance along the view axis (planar, what OpenGL implementations
// compute), or the true distance to the eye (radial), which does not change as the
// camera turns.
#pragma once

#include "core/color.h"
#include "scene/scene.h"

namespace senca {

class FogModel {
public:
    FogModel(const Fog& fog, const Camera& camera);

    bool enabled() const { return fog_.mode != FogMode::None; }
    // Eye distance of world-space point p, by the fog's distance measure.
    float distance(const Vec3& p) const;
    // The fraction f of the lit colour that survives at eye distance z.
    float factor(float z) const;
    Color apply(const Color& lit, const Vec3& p) const {
        if (!enabled()) return lit;
        float f = factor(distance(p));
        return lit * f + fog_.color * (1.0f - f);
    }

private:
    Fog fog_;
    Vec3 eye_;
    Vec3 forward_;
};

}  // namespace senca
