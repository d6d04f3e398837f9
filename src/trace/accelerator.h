// The path tracer's ray queries: an Embree 3 device and scene built from Scene::mesh
// (one triangle geometry, triangle t = mesh triangle t).
#pragma once

#include <cstdint>
#include <optional>

#include "core/math.h"
#include "scene/mesh.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace senca::trace {

// The nearest hit of a ray: distance t along the (not necessarily unit) direction, the
// triangle, and Embree's barycentrics: the point is (1 - u - v) p0 + u p1 + v p2.
struct Hit {
    float t = 0;
    uint32_t triangle = 0;
    float u = 0, v = 0;
};

class Accelerator {
public:
    // Builds the BVH over the mesh (which must outlive the Accelerator only for the
    // callers' sake: Embree copies the vertices and indices). RenderError on Embree errors.
    explicit Accelerator(const Mesh& mesh);
    ~Accelerator();
    Accelerator(const Accelerator&) = delete;
    Accelerator& operator=(const Accelerator&) = delete;

    // The nearest hit with t in [t_min, t_max], if any. Thread-safe.
    std::optional<Hit> intersect(const Vec3& origin, const Vec3& direction, float t_min, float t_max) const;
    // Whether anything lies along the ray with t in [t_min, t_max]. Thread-safe.
    bool occluded(const Vec3& origin, const Vec3& direction, float t_min, float t_max) const;

private:
    void check(const char* what) const;
    RTCDeviceTy* device_ = nullptr;
    RTCSceneTy* scene_ = nullptr;
};

}  // namespace senca::trace
