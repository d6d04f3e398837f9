#include "scene/sphere_map.h"

#include <algorithm>
#include <cmath>

#include "scene/environment.h"

namespace senca {

Vec2 sphere_map_coordinate(const Vec3& r) {
    const float m = 2.0f * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0f) * (r.z + 1.0f));
    if (!(m > 0)) return {0.5f, 0.0f};  // -z: every point of the rim; take the bottom one
    return {r.x / m + 0.5f, r.y / m + 0.5f};
}

Image equirect_from_sphere_map(const Image& sphere) {
    const int n = std::max(sphere.width, sphere.height);
    Image out(2 * n, n);
    if (sphere.width <= 0 || sphere.height <= 0) return out;
    // The rim's radius in texels of the smaller side, less half a texel: a lookup never reads
    // outside the disc, where a mirror-ball picture holds whatever was behind the ball.
    const float rim = 0.5f - 0.5f / float(std::min(sphere.width, sphere.height));
    auto texel = [&](int x, int y) -> const Color& {
        return sphere.at(std::clamp(x, 0, sphere.width - 1), std::clamp(y, 0, sphere.height - 1));
    };
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const Vec2 uv{(float(x) + 0.5f) / float(out.width), (float(y) + 0.5f) / float(out.height)};
            Vec2 st = sphere_map_coordinate(environment_direction(uv));
            const float ds = st.x - 0.5f, dt = st.y - 0.5f, radius = std::sqrt(ds * ds + dt * dt);
            if (radius > rim) st = {0.5f + ds * (rim / radius), 0.5f + dt * (rim / radius)};
            // Image rows run down, t up: row coordinate (1 - t) H; bilinear between texel centres.
            const float fx = st.x * float(sphere.width) - 0.5f, fy = (1.0f - st.y) * float(sphere.height) - 0.5f;
            const float x0 = std::floor(fx), y0 = std::floor(fy), ax = fx - x0, ay = fy - y0;
            const int ix = int(x0), iy = int(y0);
            out.at(x, y) = lerp(lerp(texel(ix, iy), texel(ix + 1, iy), ax), lerp(texel(ix, iy + 1), texel(ix + 1, iy + 1), ax), ay);
        }
    return out;
}

}  // namespace senca
