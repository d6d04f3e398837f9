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
//
// Height fog (beyond OpenGL): a density that falls off exponentially with height y,
//   sigma(y) = density e^(-falloff (y - height)),
// and f = e^(-tau), tau the optical depth along the segment from the eye e to the point p of
// length L = |p - e|:
//   tau = integral_0^L sigma(e_y + t (p_y - e_y) / L) dt
//       = density L e^(-falloff (e_y - height)) (1 - e^(-x)) / x,   x = falloff (p_y - e_y),
// with (1 - e^(-x)) / x = 1 at x = 0 (a level ray). (The exponential height fog of Wenzel,
// "Real-time atmospheric effects in games", SIGGRAPH 2006 course notes, and of Unreal and
// Frostbite; here integrated exactly rather than per vertex.)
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
    // The fraction f of the lit colour that survives at eye distance z (linear, exp, exp2).
    float factor(float z) const;
    // The fraction that survives at world-space point p, by any mode.
    float factor_at(const Vec3& p) const;
    Color apply(const Color& lit, const Vec3& p) const {
        if (!enabled()) return lit;
        float f = factor_at(p);
        return lit * f + fog_.color * (1.0f - f);
    }

private:
    Fog fog_;
    Vec3 eye_;
    Vec3 forward_;
};

}  // namespace senca
