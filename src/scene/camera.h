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

// The camera's rays through an image of width x height pixels, for the projection the rasterizer
// draws (projection_matrix over the whole image, gluLookAt's basis: f forward, s = normalize(f x
// up), u = s x f): through image point (x, y) in pixels (row 0 at the top, (0, 0) the top-left
// corner), with x_ndc = 2x/w - 1, y_ndc = 1 - 2y/h, t = tan(fov_y / 2) (perspective) or
// ortho_height / 2 and a = w / h,
//   perspective   from the eye along normalize(f + x_ndc a t s + y_ndc t u)
//   orthographic  from the eye + x_ndc a t s + y_ndc t u along f
// between the near and the far plane (t_min, t_max along the unit direction). Both backends
// take their camera rays here: the path tracer's paths start on them, and the rasterizer looks
// its [environment] sky up along them. ray() is inline, so each caller's build flags decide its
// arithmetic as they did for the copies it replaces.
struct CameraRay {
    Vec3 origin, direction;
    float t_min, t_max;
};

class CameraRays {
public:
    CameraRays(const Camera& camera, int width, int height);
    CameraRay ray(float x, float y) const {
        const float ndc_x = 2.0f * x / width_ - 1.0f;
        const float ndc_y = 1.0f - 2.0f * y / height_;
        if (orthographic_) {
            const Vec3 origin = position_ + right_ * (ndc_x * half_width_) + up_ * (ndc_y * half_height_);
            return {origin, forward_, near_, far_};
        }
        const Vec3 d = normalize(forward_ + right_ * (ndc_x * half_width_) + up_ * (ndc_y * half_height_));
        const float c = dot(d, forward_);  // the planes z = -near and z = -far in eye space
        return {position_, d, near_ / c, far_ / c};
    }
    Vec3 direction(float x, float y) const { return ray(x, y).direction; }
    // The frame the rays are made of, for a GPU shader that makes the same rays.
    const Vec3& forward() const { return forward_; }
    const Vec3& right() const { return right_; }
    const Vec3& up() const { return up_; }
    float half_width() const { return half_width_; }
    float half_height() const { return half_height_; }
    bool orthographic() const { return orthographic_; }

private:
    Vec3 position_, forward_, right_, up_;  // right_ and up_ unit
    float half_width_, half_height_;        // of the image plane at distance 1, or in world units
    float near_, far_;
    float width_, height_;
    bool orthographic_;
};

}  // namespace senca
