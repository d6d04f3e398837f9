#include "scene/camera.h"

namespace senca {

Mat4 Camera::projection_matrix(float aspect) const {
    if (projection == Projection::Orthographic) return Mat4::orthographic(ortho_height * 0.5f, aspect, near, far);
    return Mat4::perspective(radians(fov_y_degrees), aspect, near, far);
}

}  // namespace senca
