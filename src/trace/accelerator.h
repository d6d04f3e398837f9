// The path tracer's ray queries: an Embree 3 device and scene built from Scene::mesh
// (one triangle geometry, triangle t = mesh triangle t). Triangles of materials with an alpha
// mask (cut-outs, shading/surface.h) go into a second geometry whose intersection and occlusion
// filters reject hits where the surface does not exist, so nearest-hit and shadow rays pass
// through the holes; the other triangles' geometry has no filter and costs nothing more.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/math.h"
#include "scene/material.h"
#include "scene/mesh.h"

struct RTCDeviceTy;
struct RTCSceneTy;
struct RTCRayHit;

namespace senca::trace {

// The nearest hit of a ray: distance t along the (not necessarily unit) direction, the
// triangle, and Embree's barycentrics: the point is (1 - u - v) p0 + u p1 + v p2.
struct Hit {
    float t = 0;
    uint32_t triangle = 0;
    float u = 0, v = 0;
};

// A ray: origin, direction (not necessarily unit) and the range [t_min, t_max] of t it covers.
struct Ray {
    Vec3 origin, direction;
    float t_min, t_max;
};

// How many ray queries an Accelerator has answered.
struct RayCounts {
    uint64_t intersect = 0;  // nearest hits: one per ray, traced alone or in a stream
    uint64_t occluded = 0;   // shadow rays
    uint64_t total() const { return intersect + occluded; }
};

class Accelerator {
public:
    // Builds the BVH over the mesh (which must outlive the Accelerator only for the
    // callers' sake: Embree copies the vertices and indices). RenderError on Embree errors.
    // materials: the scene's, indexed by mesh.material_ids; empty, or none masked, means every
    // triangle is solid.
    explicit Accelerator(const Mesh& mesh, const std::vector<Material>& materials = {});
    ~Accelerator();
    Accelerator(const Accelerator&) = delete;
    Accelerator& operator=(const Accelerator&) = delete;

    // The nearest hit with t in [t_min, t_max], if any. Thread-safe.
    std::optional<Hit> intersect(const Vec3& origin, const Vec3& direction, float t_min, float t_max) const;
    // The nearest hits of rays[0, n) into hits[0, n), for rays that start close together and
    // point alike (a pixel's camera rays): streams with Embree's coherent flag, which it traces
    // as packets of rays sharing one traversal. The hits of intersect() ray by ray, but for
    // rare ones whose t, u, v differ in their last bits (Embree's packet code and its single-ray
    // code do not always round alike). Thread-safe.
    void intersect_coherent(const Ray* rays, size_t n, std::optional<Hit>* hits) const;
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
    uint32_t mesh_triangle(unsigned geometry, unsigned primitive) const;
    std::optional<Hit> hit_of(const RTCRayHit& rh) const;
    RTCDeviceTy* device_ = nullptr;
    RTCSceneTy* scene_ = nullptr;
    // With cut-outs: the mesh triangle of each primitive of the solid and of the cut-out geometry
    // (empty without cut-outs: primitive = triangle), and what the filters read.
    unsigned cut_out_geometry_ = ~0u;
    std::vector<uint32_t> solid_triangles_, cut_out_triangles_;
    struct CutOuts;
    std::unique_ptr<CutOuts> cut_outs_;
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
