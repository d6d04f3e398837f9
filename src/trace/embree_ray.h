// An Embree 3 nearest-hit query for one ray, filled the way rtcIntersect1 expects: the
// renderer's Accelerator and the raw-throughput benchmark build their rays with it, so the
// benchmark times the same call the renderer makes.
#pragma once

#include <embree3/rtcore.h>

#include "core/math.h"

namespace senca::trace {

inline RTCRayHit nearest_hit_query(const Vec3& origin, const Vec3& direction, float t_min, float t_max) {
    RTCRayHit rh;
    rh.ray.org_x = origin.x;
    rh.ray.org_y = origin.y;
    rh.ray.org_z = origin.z;
    rh.ray.dir_x = direction.x;
    rh.ray.dir_y = direction.y;
    rh.ray.dir_z = direction.z;
    rh.ray.tnear = t_min;
    rh.ray.tfar = t_max;
    rh.ray.time = 0;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

}  // namespace senca::trace
