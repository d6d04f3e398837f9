#include "trace/accelerator.h"
#include "trace/embree_ray.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "core/error.h"
#include "shading/surface.h"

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

// What the cut-out geometry's filters read: per primitive its corners' positions and texture
// coordinates and its material (a copy of the scene's, so the filters outlive no caller's data).
struct Accelerator::CutOuts {
    struct Triangle {
        Vec3 p[3];
        Vec2 uv[3];
        uint32_t material;
    };
    std::vector<Triangle> triangles;
    std::vector<Material> materials;

    // Whether the surface exists at Embree's barycentrics (u, v) of primitive `primitive`: the
    // opacity point-sampled at the interpolated texture coordinate (shading/surface.h).
    bool present(unsigned primitive, float u, float v) const {
        const Triangle& t = triangles[primitive];
        const float w = 1.0f - u - v;
        ShadingPoint point;
        point.object_position = t.p[0] * w + t.p[1] * u + t.p[2] * v;
        point.lookup.uv = t.uv[0] * w + t.uv[1] * u + t.uv[2] * v;
        return surface_present(materials[t.material], point);
    }

    // Embree's filter (intersection and occlusion alike): a hit on a hole is no hit, and the
    // traversal goes on past it.
    static void filter(const RTCFilterFunctionNArguments* args) {
        const auto* self = static_cast<const CutOuts*>(args->geometryUserPtr);
        for (unsigned i = 0; i < args->N; ++i) {
            if (args->valid[i] != -1) continue;
            if (!self->present(RTCHitN_primID(args->hit, args->N, i), RTCHitN_u(args->hit, args->N, i),
                               RTCHitN_v(args->hit, args->N, i)))
                args->valid[i] = 0;
        }
    }
};

uint32_t Accelerator::mesh_triangle(unsigned geometry, unsigned primitive) const {
    if (!cut_outs_) return primitive;
    return geometry == cut_out_geometry_ ? cut_out_triangles_[primitive] : solid_triangles_[primitive];
}

void Accelerator::check(const char* what) const {
    RTCError e = rtcGetDeviceError(device_);
    if (e != RTC_ERROR_NONE) throw RenderError(std::string("Embree: ") + what + ": " + error_name(e));
}

Accelerator::Accelerator(const Mesh& mesh, const std::vector<Material>& materials)
    : counters_(std::make_unique<CounterSlot[]>(kCounterSlots)) {
    // Which triangles are cut-outs: only then do the triangles split into two geometries.
    const size_t triangles = mesh.triangle_count();
    std::vector<uint8_t> cut_out(triangles, 0);
    bool any_cut_out = false;
    for (size_t t = 0; t < triangles && t < mesh.material_ids.size(); ++t) {
        const uint32_t m = mesh.material_ids[t];
        cut_out[t] = m < materials.size() && alpha_masked(materials[m]);
        any_cut_out = any_cut_out || cut_out[t];
    }
    if (any_cut_out) {
        cut_outs_ = std::make_unique<CutOuts>();
        cut_outs_->materials = materials;
        for (size_t t = 0; t < triangles; ++t) {
            if (!cut_out[t]) {
                solid_triangles_.push_back(uint32_t(t));
                continue;
            }
            cut_out_triangles_.push_back(uint32_t(t));
            CutOuts::Triangle c;
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = mesh.indices[3 * t + size_t(k)];
                c.p[k] = mesh.positions[v];
                c.uv[k] = mesh.triangle_has_texcoords(t) ? mesh.texcoords[v] : Vec2{0, 0};
            }
            c.material = mesh.material_ids[t];
            cut_outs_->triangles.push_back(c);
        }
    }
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw RenderError(std::string("Embree: cannot create a device: ") + error_name(rtcGetDeviceError(nullptr)));
    try {
        scene_ = rtcNewScene(device_);
        check("creating the scene");
        // One triangle geometry over the listed mesh triangles (all of them when `list` is null).
        auto attach = [&](const std::vector<uint32_t>* list, bool filtered) {
            const size_t count = list ? list->size() : triangles;
            if (count == 0) return ~0u;
            RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            check("creating the triangle geometry");
            auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
                geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertex_count()));
            auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
                geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), count));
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
            if (!list) {
                std::memcpy(indices, mesh.indices.data(), triangles * 3 * sizeof(uint32_t));
            } else {
                for (size_t i = 0; i < count; ++i)
                    std::memcpy(indices + 3 * i, mesh.indices.data() + 3 * size_t((*list)[i]), 3 * sizeof(uint32_t));
            }
            if (filtered) {
                rtcSetGeometryUserData(geometry, cut_outs_.get());
                rtcSetGeometryIntersectFilterFunction(geometry, &CutOuts::filter);
                rtcSetGeometryOccludedFilterFunction(geometry, &CutOuts::filter);
            }
            rtcCommitGeometry(geometry);
            const unsigned id = rtcAttachGeometry(scene_, geometry);
            rtcReleaseGeometry(geometry);
            check("committing the triangle geometry");
            return id;
        };
        if (!cut_outs_) {
            attach(nullptr, false);
        } else {
            attach(&solid_triangles_, false);
            cut_out_geometry_ = attach(&cut_out_triangles_, true);
        }
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        // Watertight ray/triangle tests: a ray through a shared edge hits one of its triangles
        // instead of slipping between them (paths inside closed meshes, glass, depend on it).
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        // Embree builds the BVH on oneTBB's workers, in an arena of its own, all of it inside
        // libembree3.so. In the ThreadSanitizer build (scripts/test.sh) that is left to TSan's
        // ignore_noninstrumented_modules, not annotated like senca's loops (core/parallel.h):
        // Embree is not instrumented, so TSan sees its heap only through the C library calls
        // it makes, and those are what the option skips. Without it TSan reports Embree's own
        // blocks, allocated inside libembree3.so by a build worker and freed by this thread
        // (here, or in rtcReleaseScene), handed over in Embree's wait for its build, which TSan
        // cannot see either; no code of senca's touches them. Nothing else passes between the
        // build's threads and senca's: the buffers filled above are written before the commit
        // on this thread and only read by Embree, and no code of senca's runs on the build's
        // threads (no progress or memory monitor; the cut-out filters run inside rtcIntersect1
        // and rtcOccluded1, on the tracing thread). Not "threads=1" for that build: Embree makes
        // it a process-wide tbb::global_control, which would run senca's own loops on one
        // thread for as long as the device lives (the path tracer's threads would never meet).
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

std::optional<Hit> Accelerator::hit_of(const RTCRayHit& rh) const {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return Hit{rh.ray.tfar, mesh_triangle(rh.hit.geomID, rh.hit.primID), rh.hit.u, rh.hit.v};
}

std::optional<Hit> Accelerator::intersect(const Vec3& o, const Vec3& d, float t_min, float t_max) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = nearest_hit_query(o, d, t_min, t_max);
    rtcIntersect1(scene_, &context, &rh);
    counters_[thread_slot(kCounterSlots)].intersect.fetch_add(1, std::memory_order_relaxed);
    return hit_of(rh);
}

void Accelerator::intersect_coherent(const Ray* rays, size_t n, std::optional<Hit>* hits) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    constexpr size_t kStream = 64;  // rays per call (5 KB of queries on the stack)
    RTCRayHit rh[kStream];
    for (size_t first = 0; first < n; first += kStream) {
        const size_t m = std::min(kStream, n - first);
        for (size_t k = 0; k < m; ++k) {
            const Ray& r = rays[first + k];
            rh[k] = nearest_hit_query(r.origin, r.direction, r.t_min, r.t_max);
        }
        rtcIntersect1M(scene_, &context, rh, unsigned(m), sizeof(RTCRayHit));
        for (size_t k = 0; k < m; ++k) hits[first + k] = hit_of(rh[k]);
    }
    counters_[thread_slot(kCounterSlots)].intersect.fetch_add(n, std::memory_order_relaxed);  // each ray counts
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
