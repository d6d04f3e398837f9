// Moving the viewer's camera: orbit, pan and dolly about the point it looks at, and flying.
// Each moves position and look_at together as a turntable does (the world's up stays up), so
// the camera is always a valid [camera] of a scene file (scene/scene_fields.h writes it).
#pragma once

#include "core/math.h"
#include "scene/camera.h"

namespace senca::view {

// Turns the eye about look_at: yaw degrees about the camera's up axis, pitch degrees about its
// right axis (positive: the eye rises), kept at least 1 degree from looking straight along up.
void orbit(Camera& camera, float yaw_degrees, float pitch_degrees);
// Slides eye and look_at in the image plane by (dx, dy) times the height of the view at
// look_at's distance (dx right, dy up), so a drag across the whole window moves by its width.
void pan(Camera& camera, float dx, float dy);
// Moves the eye toward look_at: the distance is multiplied by factor (< 1 closer), at least 1e-4
// of the far plane's distance.
void dolly(Camera& camera, float factor);
// Moves eye and look_at along the camera's own axes: right, up (the camera's up) and forward.
void fly(Camera& camera, const Vec3& right_up_forward);

}  // namespace senca::view
