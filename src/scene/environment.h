// The environment: radiance arriving from infinitely far away in every direction nothing blocks
// (the sky), a constant colour or a latitude-longitude (equirectangular) image.
//
// Direction convention (world space, +y up), for a map turned by `rotation_degrees` = 0:
//   u = 0.5 + atan2(x, -z) / (2 pi)   image column u * width: the centre column looks along -z,
//                                     u = 0.75 along +x, u = 0.25 along -x, the left and right
//                                     edges along +z
//   v = acos(y) / pi                  image row v * height: row 0 (the top) is +y, the bottom -y
// and back: phi = 2 pi (u - 0.5), theta = pi v, d = (sin theta sin phi, cos theta, -sin theta cos phi).
// A rotation of r degrees turns the map right-handedly about +y (seen from above, counter-
// clockwise: at r = 90 what the map has at +x is seen at -z); the map is looked up at R_y(-r) d.
#pragma once

#include <cmath>
#include <string>

#include "core/color.h"
#include "core/image.h"
#include "core/math.h"

namespace senca {

struct Environment {
    Color color{0, 0, 0};    // the constant sky when there is no image
    Image image;             // linear radiance, equirectangular; empty for a constant sky
    std::string image_path;  // where the image came from (messages)
    float intensity = 1.0f;  // scales the colour or the image
    float rotation_degrees = 0.0f;

    bool has_image() const { return image.width > 0 && image.height > 0; }
};

// The map coordinates (u, v) in [0, 1]^2 of a unit direction in the map's own frame.
inline Vec2 environment_uv(const Vec3& d) {
    const float phi = std::atan2(d.x, -d.z);  // (-pi, pi], 0 along -z
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    return {0.5f + phi * (0.5f / kPi), theta / kPi};
}

// The unit direction (map frame) of map coordinates (u, v).
inline Vec3 environment_direction(Vec2 uv) {
    const float phi = 2.0f * kPi * (uv.x - 0.5f), theta = kPi * uv.y;
    const float sin_theta = std::sin(theta);
    return {sin_theta * std::sin(phi), std::cos(theta), -sin_theta * std::cos(phi)};
}

// R_y(angle) v: right-handed rotation about +y (turns +x toward -z for a positive angle).
inline Vec3 rotate_about_y(const Vec3& v, float radians) {
    const float c = std::cos(radians), s = std::sin(radians);
    return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

}  // namespace senca
