// The camera: where the eye is and how eye space maps to the image.
#pragma once

#include "core/math.h"

namespace senca {

enum class Projection { Perspective, Orthographic };

struct Camera {
    Projection projection = Projection::Perspective;
    Vec3 position{0, 0, 5};
    Vec3 look_at{0, 0, 0};
    Vec3 up{0, 1, 0};
    float fov_y_degrees = 45.0f;  // perspective: full vertical field of view
    float ortho_height = 2.0f;    // orthographic: full height of the view volume in world units
    float near = 0.1f;
    float far = 100.0f;

    Mat4 view() const { return Mat4::look_at(position, look_at, up); }
    Mat4 projection_matrix(float aspect) const;
    // Unit vector the camera looks along (eye space -z, in world space).
    Vec3 forward() const { return normalize(look_at - position); }
};

}  // namespace senca
