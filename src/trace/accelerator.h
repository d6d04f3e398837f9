// The path tracer's ray queries: an Embree 3 device and scene built from Scene::mesh
// (one triangle geometry, triangle t = mesh triangle t).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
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

// How many ray queries an Accelerator has answered.
struct RayCounts {
    uint64_t intersect = 0;  // rtcIntersect1: nearest hits
    uint64_t occluded = 0;   // rtcOccluded1: shadow rays
    uint64_t total() const { return intersect + occluded; }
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

    // The queries answered since construction or the last reset, summed over threads. Exact
    // once the threads that made them are done (after a render returns).
    RayCounts ray_counts() const;
    void reset_ray_counts() const;
    // The committed Embree scene, for benchmarks that time Embree itself on the same BVH.
    RTCSceneTy* embree_scene() const { return scene_; }

private:
    void check(const char* what) const;
    RTCDeviceTy* device_ = nullptr;
    RTCSceneTy* scene_ = nullptr;
    // Per-thread counters: each thread adds to its own cache line (a slot chosen by a
    // thread-local index), so counting costs an uncontended relaxed add per query, not a
    // shared atomic every thread writes. More threads than slots share slots, still exactly.
    struct alignas(64) CounterSlot {
        std::atomic<uint64_t> intersect{0}, occluded{0};
    };
    static constexpr unsigned kCounterSlots = 64;
    std::unique_ptr<CounterSlot[]> counters_;
};

}  // namespace senca::trace
