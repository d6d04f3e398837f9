#include "trace/accelerator.h"
#include "trace/embree_ray.h"

#include <embree3/rtcore.h>

#include <cstring>
#include <limits>
#include <string>

#include "core/error.h"

namespace senca::trace {
namespace {

const char* error_name(RTCError e) {
    switch (e) {
        case RTC_ERROR_NONE: return "no error";
        case RTC_ERROR_UNKNOWN: return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
        case RTC_ERROR_CANCELLED: return "cancelled";
    }
    return "error";
}

// This thread's counter slot: threads are numbered in the order they first trace a ray.
unsigned thread_slot(unsigned slots) {
    static std::atomic<unsigned> next_thread{0};
    thread_local const unsigned index = next_thread.fetch_add(1, std::memory_order_relaxed);
    return index % slots;
}

}  // namespace

void Accelerator::check(const char* what) const {
    RTCError e = rtcGetDeviceError(device_);
    if (e != RTC_ERROR_NONE) throw RenderError(std::string("Embree: ") + what + ": " + error_name(e));
}

Accelerator::Accelerator(const Mesh& mesh) : counters_(std::make_unique<CounterSlot[]>(kCounterSlots)) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw RenderError(std::string("Embree: cannot create a device: ") + error_name(rtcGetDeviceError(nullptr)));
    try {
        scene_ = rtcNewScene(device_);
        check("creating the scene");
        const size_t triangles = mesh.triangle_count();
        if (triangles > 0) {
            RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            check("creating the triangle geometry");
            auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
                geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertex_count()));
            auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
                geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangles));
            if (!vertices || !indices) {
                rtcReleaseGeometry(geometry);
                check("allocating the geometry buffers");
                throw RenderError("Embree: cannot allocate the geometry buffers");
            }
            for (size_t i = 0; i < mesh.vertex_count(); ++i) {
                vertices[3 * i] = mesh.positions[i].x;
                vertices[3 * i + 1] = mesh.positions[i].y;
                vertices[3 * i + 2] = mesh.positions[i].z;
            }
            std::memcpy(indices, mesh.indices.data(), triangles * 3 * sizeof(uint32_t));
            rtcCommitGeometry(geometry);
            rtcAttachGeometry(scene_, geometry);
            rtcReleaseGeometry(geometry);
            check("committing the triangle geometry");
        }
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        // Watertight ray/triangle tests: a ray through a shared edge hits one of its triangles
        // instead of slipping between them (paths inside closed meshes, glass, depend on it).
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        rtcCommitScene(scene_);
        check("building the BVH");
    } catch (...) {
        if (scene_) rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
        throw;
    }
}

Accelerator::~Accelerator() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
}

std::optional<Hit> Accelerator::intersect(const Vec3& o, const Vec3& d, float t_min, float t_max) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = nearest_hit_query(o, d, t_min, t_max);
    rtcIntersect1(scene_, &context, &rh);
    counters_[thread_slot(kCounterSlots)].intersect.fetch_add(1, std::memory_order_relaxed);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return Hit{rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v};
}

bool Accelerator::occluded(const Vec3& o, const Vec3& d, float t_min, float t_max) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray;
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
    ray.dir_x = d.x;
    ray.dir_y = d.y;
    ray.dir_z = d.z;
    ray.tnear = t_min;
    ray.tfar = t_max;
    ray.time = 0;
    ray.mask = 0xffffffffu;
    ray.id = 0;
    ray.flags = 0;
    rtcOccluded1(scene_, &context, &ray);
    counters_[thread_slot(kCounterSlots)].occluded.fetch_add(1, std::memory_order_relaxed);
    return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

RayCounts Accelerator::ray_counts() const {
    RayCounts counts;
    for (unsigned i = 0; i < kCounterSlots; ++i) {
        counts.intersect += counters_[i].intersect.load(std::memory_order_relaxed);
        counts.occluded += counters_[i].occluded.load(std::memory_order_relaxed);
    }
    return counts;
}

void Accelerator::reset_ray_counts() const {
    for (unsigned i = 0; i < kCounterSlots; ++i) {
        counters_[i].intersect.store(0, std::memory_order_relaxed);
        counters_[i].occluded.store(0, std::memory_order_relaxed);
    }
}

}  // namespace senca::trace
