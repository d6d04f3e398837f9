#include "scene/gltf_animation.h"

#include <algorithm>
#include <cmath>

namespace senca {

namespace {

using Value = std::array<double, 4>;

// Key k's value (for a cubic spline: its value, between the in- and out-tangents).
Value key_value(const GltfChannel& c, size_t k, int element = 1) {
    const int w = c.width();
    const size_t stride = c.interpolation == GltfInterpolation::CubicSpline ? 3 : 1;
    const size_t slot = c.interpolation == GltfInterpolation::CubicSpline ? size_t(element) : 0;
    const float* p = c.values.data() + (k * stride + slot) * size_t(w);
    Value v{0, 0, 0, 0};
    for (int i = 0; i < w; ++i) v[size_t(i)] = p[i];
    return v;
}

Value normalized_quaternion(Value q) {
    const double length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(length > 0)) return {0, 0, 0, 1};
    for (double& x : q) x /= length;
    return q;
}

// Spherical linear interpolation of unit quaternions along the shorter arc (glTF 2.0 Appendix
// C: a = arccos |a.b|, s = sign(a.b), q = sin(a(1-t))/sin(a) a + s sin(a t)/sin(a) b); linear
// and renormalised where the two are nearly equal and sin(a) vanishes.
Value slerp(const Value& a, const Value& b, double t) {
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    const double s = d < 0 ? -1.0 : 1.0;
    d = std::min(std::abs(d), 1.0);
    double wa = 1 - t, wb = t;
    if (d < 1 - 1e-9) {
        const double angle = std::acos(d);
        wa = std::sin(angle * (1 - t)) / std::sin(angle);
        wb = std::sin(angle * t) / std::sin(angle);
    }
    Value q;
    for (size_t i = 0; i < 4; ++i) q[i] = wa * a[i] + s * wb * b[i];
    return normalized_quaternion(q);
}

}  // namespace

double GltfAnimation::duration() const {
    double end = 0;
    for (const GltfChannel& c : channels)
        if (!c.times.empty()) end = std::max(end, double(c.times.back()));
    return end;
}

std::array<double, 4> sample_channel(const GltfChannel& c, double t) {
    const bool rotation = c.path == GltfChannelPath::Rotation;
    const size_t keys = c.times.size();
    if (keys == 0) return rotation ? Value{0, 0, 0, 1} : Value{0, 0, 0, 0};
    auto finish = [&](Value v) { return rotation ? normalized_quaternion(v) : v; };
    if (t <= c.times.front()) return finish(key_value(c, 0));
    if (t >= c.times.back()) return finish(key_value(c, keys - 1));
    // The interval [t_k, t_k+1) holding t.
    const size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), float(t)) - c.times.begin()) - 1;
    const double t0 = c.times[k], t1 = c.times[k + 1];
    const double dt = t1 - t0;
    const double u = std::clamp((t - t0) / dt, 0.0, 1.0);
    switch (c.interpolation) {
        case GltfInterpolation::Step: return finish(key_value(c, k));
        case GltfInterpolation::Linear: {
            const Value a = key_value(c, k), b = key_value(c, k + 1);
            if (rotation) return slerp(a, b, u);
            Value v;
            for (size_t i = 0; i < 4; ++i) v[i] = a[i] + (b[i] - a[i]) * u;
            return v;
        }
        case GltfInterpolation::CubicSpline: {
            // p(u) = (2u^3 - 3u^2 + 1) v_k + (u^3 - 2u^2 + u) dt b_k + (-2u^3 + 3u^2) v_k+1
            //        + (u^3 - u^2) dt a_k+1, with b_k key k's out-tangent and a_k+1 key k+1's in-tangent.
            const Value v0 = key_value(c, k, 1), out0 = key_value(c, k, 2);
            const Value v1 = key_value(c, k + 1, 1), in1 = key_value(c, k + 1, 0);
            const double u2 = u * u, u3 = u2 * u;
            const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            Value v;
            for (size_t i = 0; i < 4; ++i) v[i] = h00 * v0[i] + h10 * dt * out0[i] + h01 * v1[i] + h11 * dt * in1[i];
            return finish(v);
        }
    }
    return finish(key_value(c, k));
}

const char* interpolation_name(GltfInterpolation interpolation) {
    switch (interpolation) {
        case GltfInterpolation::Step: return "step";
        case GltfInterpolation::Linear: return "linear";
        case GltfInterpolation::CubicSpline: return "cubic-spline";
    }
    return "?";
}

}  // namespace senca
