#include "view/camera_control.h"

#include <algorithm>
#include <cmath>

namespace senca::view {

namespace {

// Rodrigues' rotation of v about the unit axis k by angle a.
Vec3 rotate(const Vec3& v, const Vec3& k, float a) {
    const float c = std::cos(a), s = std::sin(a);
    return v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));
}

}  // namespace

void orbit(Camera& camera, float yaw_degrees, float pitch_degrees) {
    const Vec3 up = normalize(camera.up);
    Vec3 offset = camera.position - camera.look_at;
    offset = rotate(offset, up, radians(-yaw_degrees));
    const float distance = length(offset);
    // The angle from up, kept in [1, 179] degrees.
    const float from_up = std::acos(std::clamp(dot(offset, up) / distance, -1.0f, 1.0f));
    const float wanted = std::clamp(from_up - radians(pitch_degrees), radians(1.0f), radians(179.0f));
    const Vec3 right = normalize(cross(up, offset));
    if (length(right) > 0) offset = rotate(offset, right, wanted - from_up);  // a positive angle about up x offset turns it away from up
    camera.position = camera.look_at + offset;
}

void pan(Camera& camera, float dx, float dy) {
    const Vec3 forward = camera.forward();
    const Vec3 right = normalize(cross(forward, camera.up));
    const Vec3 up = cross(right, forward);
    const float distance = length(camera.look_at - camera.position);
    const float height = camera.projection == Projection::Orthographic
                             ? camera.ortho_height
                             : 2.0f * distance * std::tan(radians(camera.fov_y_degrees) * 0.5f);
    const Vec3 move = right * (dx * height) + up * (dy * height);
    camera.position += move;
    camera.look_at += move;
}

void dolly(Camera& camera, float factor) {
    const Vec3 offset = camera.position - camera.look_at;
    const float distance = length(offset);
    const float wanted = std::max(distance * factor, 1e-4f * camera.far);
    camera.position = camera.look_at + offset * (wanted / distance);
    if (camera.projection == Projection::Orthographic) camera.ortho_height *= factor;
}

void fly(Camera& camera, const Vec3& right_up_forward) {
    const Vec3 forward = camera.forward();
    const Vec3 right = normalize(cross(forward, camera.up));
    const Vec3 up = cross(right, forward);
    const Vec3 move = right * right_up_forward.x + up * right_up_forward.y + forward * right_up_forward.z;
    camera.position += move;
    camera.look_at += move;
}

}  // namespace senca::view
