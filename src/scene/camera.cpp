#include "scene/camera.h"

#include <cmath>

namespace senca {

Mat4 Camera::projection_matrix(float aspect) const {
    if (projection == Projection::Orthographic) return Mat4::orthographic(ortho_height * 0.5f, aspect, near, far);
    return Mat4::perspective(radians(fov_y_degrees), aspect, near, far);
}

CameraRays::CameraRays(const Camera& camera, int width, int height)
    : position_(camera.position),
      forward_(camera.forward()),
      near_(camera.near),
      far_(camera.far),
      width_(float(width)),
      height_(float(height)),
      orthographic_(camera.projection == Projection::Orthographic) {
    right_ = normalize(cross(forward_, camera.up));
    up_ = cross(right_, forward_);
    const float aspect = float(width) / float(height);
    half_height_ = orthographic_ ? 0.5f * camera.ortho_height : std::tan(0.5f * radians(camera.fov_y_degrees));
    half_width_ = half_height_ * aspect;
}

}  // namespace senca
