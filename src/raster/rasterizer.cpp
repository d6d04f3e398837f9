#include "raster/rasterizer.h"

#include <algorithm>

#include "core/error.h"
#include "core/simd_path.h"
#include "raster/draw_frame.h"
#include "raster/frame.h"
#include "shading/environment_map.h"

namespace senca {

using raster::FrameBuffers;
using raster::FrameInputs;

namespace {

// The entry points of this process's SIMD path (core/simd_path.h, raster/draw_frame.h).
struct RasterPath {
    std::unique_ptr<FrameBuffers> (*make_frame_buffers)();
    void (*draw_frame)(const Scene&, const FrameInputs&, FrameBuffers&, const RenderOptions&, RenderOutput&);
};

const RasterPath& raster_path() {
    static const RasterPath chosen = [] {
        switch (simd_path()) {
#if defined(SENCA_SIMD_NATIVE)
            case SimdPath::Native: return RasterPath{simd::native::make_frame_buffers, simd::native::draw_frame};
#else
            case SimdPath::Sse2: return RasterPath{simd::sse2::make_frame_buffers, simd::sse2::draw_frame};
#if defined(SENCA_SIMD_HAS_SSE4)
            case SimdPath::Sse4: return RasterPath{simd::sse4::make_frame_buffers, simd::sse4::draw_frame};
#endif
#if defined(SENCA_SIMD_HAS_AVX2)
            case SimdPath::Avx2: return RasterPath{simd::avx2::make_frame_buffers, simd::avx2::draw_frame};
#endif
#if defined(SENCA_SIMD_HAS_AVX512)
            case SimdPath::Avx512: return RasterPath{simd::avx512::make_frame_buffers, simd::avx512::draw_frame};
#endif
#endif
            default: break;
        }
        throw RenderError(std::string("SIMD path ") + simd_path_name(simd_path()) + " is not in this build");
    }();
    return chosen;
}

}  // namespace

Rasterizer::Rasterizer(const Scene& scene) : scene_(scene) { update_mesh(); }

Rasterizer::~Rasterizer() = default;

namespace {

// The scene's mesh split by material, for the frames.
std::shared_ptr<const MaterialVertexSplit> split_of(const Mesh& mesh) {
    if (!mesh.has_normals() && mesh.vertex_count() > 0) throw RenderError("mesh has no vertex normals");
    if (mesh.triangle_count() > raster::kMaxTriangles)
        throw RenderError("too many triangles (" + std::to_string(mesh.triangle_count()) + "; at most " +
                          std::to_string(raster::kMaxTriangles) + ")");
    return std::make_shared<const MaterialVertexSplit>(split_vertices_by_material(mesh));
}

}  // namespace

void Rasterizer::update_mesh() {
    auto split = split_of(scene_.mesh);
    std::lock_guard<std::mutex> lock(mutex_);
    mesh_ = std::move(split);
    vertex_derivatives_.reset();
}

// The mesh, and the maps made of the scene's current materials and environment (reusing the
// last frame's where they are the same).
FrameInputs Rasterizer::frame_inputs() const {
    FrameInputs in;
    // The split reads the mesh's arrays in place: one that moved or changed size since
    // update_mesh() would be read where it no longer is, so the mesh is split again.
    if (!mesh_->made_of(scene_.mesh)) {
        mesh_ = split_of(scene_.mesh);
        vertex_derivatives_.reset();
    }
    in.mesh = mesh_;
    // Gouraud lights the vertices, so its normal and bump maps need each vertex's surface frame:
    // the mean of its triangles' dP/du and dP/dv (equal on a flat, evenly mapped surface).
    const bool perturbs = std::any_of(scene_.materials.begin(), scene_.materials.end(),
                                      [](const Material& m) { return m.textures.perturbs_normal(); });
    if (perturbs && scene_.mesh.has_texcoords() && !vertex_derivatives_)
        vertex_derivatives_ = std::make_shared<const VertexDerivatives>(mean_position_derivatives(*mesh_, scene_.mesh));
    static const auto none = std::make_shared<const VertexDerivatives>();  // no material perturbs normals
    in.vertex_derivatives = perturbs && vertex_derivatives_ ? vertex_derivatives_ : none;
    EnvironmentKey key;
    if (const std::optional<Environment>& e = scene_.environment) {
        key = {true, e->color, e->image.pixels.data(), e->image.width, e->image.height, e->intensity,
               e->rotation_degrees};
    } else {
        key.color = scene_.output.background;
    }
    if (!environment_ || !(key == environment_key_)) {
        environment_ = scene_.environment ? std::make_shared<const EnvironmentMap>(*scene_.environment)
                                          : std::make_shared<const EnvironmentMap>(scene_.output.background);
        environment_key_ = key;
    }
    in.environment = environment_;
    // Materials' own environments: the maps of those still named, made for new ones.
    decltype(material_environments_) kept;
    for (const Material& material : scene_.materials) {
        const std::shared_ptr<const Environment>& own = material.reflection_environment;
        if (!own || !own->has_image()) continue;
        bool known = false;
        for (const auto& entry : kept) known = known || entry.first == own;
        if (known) continue;
        auto cached = std::find_if(material_environments_.begin(), material_environments_.end(),
                                   [&](const auto& entry) { return entry.first == own; });
        kept.emplace_back(own, cached != material_environments_.end() ? cached->second
                                                                      : std::make_shared<const EnvironmentMap>(*own));
    }
    material_environments_ = kept;
    for (const auto& [environment, map] : kept) {
        in.material_maps.push_back(map);
        in.material_environments.emplace_back(environment.get(), map.get());
    }
    return in;
}

RenderOutput Rasterizer::render(const RenderOptions& options) const {
    RenderOutput output;
    render(options, output);
    return output;
}

void Rasterizer::render(const RenderOptions& options, RenderOutput& output) const {
    if (scene_.output.width <= 0 || scene_.output.height <= 0) throw RenderError("image size must be positive");
    // Covered pixel rectangles are kept in 16 bits.
    if (scene_.output.width > INT16_MAX || scene_.output.height > INT16_MAX)
        throw RenderError("image sides must be at most " + std::to_string(INT16_MAX) + " pixels");
    // This frame's inputs and buffers (a frame in flight keeps its own; they go back for reuse
    // when it ends, however it ends).
    FrameInputs in;
    std::unique_ptr<FrameBuffers> own_buffers;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        in = frame_inputs();
        if (idle_buffers_.empty()) {
            own_buffers = raster_path().make_frame_buffers();
        } else {
            own_buffers = std::move(idle_buffers_.back());
            idle_buffers_.pop_back();
        }
    }
    struct GiveBack {
        const Rasterizer& r;
        std::unique_ptr<FrameBuffers>& buffers;
        ~GiveBack() {
            std::lock_guard<std::mutex> lock(r.mutex_);
            r.idle_buffers_.push_back(std::move(buffers));
        }
    } give_back{*this, own_buffers};
    FrameBuffers& buffers = *own_buffers;
    raster_path().draw_frame(scene_, in, buffers, options, output);
}

}  // namespace senca
