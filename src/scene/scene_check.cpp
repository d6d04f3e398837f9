#include "scene/scene_check.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "core/memory_budget.h"
#include "core/parallel.h"

namespace senca {

namespace {

std::string float_text(float v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", double(v));
    return buffer;
}

[[noreturn]] void fail(const Scene& scene, const std::string& message) { throw InputError(scene.source, 0, message); }

// The first i in [0, n) with bad(i), or n: the one a loop would find, looked for on all threads
// (a mesh of millions of vertices is checked before every render).
template <class Bad>
size_t first_where(size_t n, const Bad& bad) {
    std::atomic<size_t> first{n};
    parallel::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 14), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end() && i < first.load(std::memory_order_relaxed); ++i)
            if (bad(i)) {
                for (size_t seen = first.load(); i < seen && !first.compare_exchange_weak(seen, i);) {}
                return;
            }
    });
    return first.load();
}

void check_colour(const Scene& scene, const Color& c, const std::string& what) {
    if (!is_finite(c)) fail(scene, what + " is " + point_text(c) + ", not finite");
    if (std::max({c.x, c.y, c.z}) > kMaxColour || std::min({c.x, c.y, c.z}) < 0)
        fail(scene, what + " is " + point_text(c) + ", outside the supported range (components in [0, 1e6])");
}

// Triangles under this many float steps along their longest edge have visibly lost their shape.
constexpr float kMinEdgeSteps = 16.0f;

// The gap between floats near |c|.
float float_step(float c) {
    const float a = std::abs(c);
    return std::nextafter(a, std::numeric_limits<float>::infinity()) - a;
}

// A warning when more than 1% of the triangles are shorter than kMinEdgeSteps float steps at
// their distance from the origin: e.g. a unit object 1e7 from the origin, where floats are 1 apart.
void warn_about_precision(Scene& scene) {
    const Mesh& mesh = scene.mesh;
    // Whether triangle t is coarse, and the float step at its farthest coordinate.
    auto coarse_triangle = [&](size_t t, float& step) {
        const Vec3& a = mesh.positions[mesh.indices[3 * t]];
        const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
        const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
        const float edge = std::max({length(b - a), length(c - b), length(a - c)});
        if (!(edge > 0)) return false;  // degenerate at any position
        float far = 0;
        for (const Vec3* p : {&a, &b, &c}) far = std::max({far, std::abs(p->x), std::abs(p->y), std::abs(p->z)});
        step = float_step(far);
        return edge < kMinEdgeSteps * step;
    };
    // Counted on all threads, by blocks; the example is the first coarse triangle.
    struct Count {
        size_t coarse = 0, first = SIZE_MAX;
    };
    constexpr size_t kBlock = 1 << 14;
    std::vector<Count> blocks((mesh.triangle_count() + kBlock - 1) / kBlock);
    parallel::parallel_for(size_t(0), blocks.size(), [&](size_t b) {
        Count& c = blocks[b];
        for (size_t t = b * kBlock; t < std::min(mesh.triangle_count(), (b + 1) * kBlock); ++t) {
            float step;
            if (coarse_triangle(t, step) && c.coarse++ == 0) c.first = t;
        }
    });
    Count count;
    for (const Count& c : blocks) count = {count.coarse + c.coarse, std::min(count.first, c.first)};
    const size_t coarse = count.coarse, example = count.first;
    float example_step = 0;
    if (coarse > 0) coarse_triangle(example, example_step);
    if (coarse == 0 || coarse * 100 <= mesh.triangle_count()) return;
    const Vec3& p = mesh.positions[mesh.indices[3 * example]];
    scene.warnings.push_back(scene.source + ": " + std::to_string(coarse) + " of " +
                             std::to_string(mesh.triangle_count()) + " triangles are shorter than " +
                             float_text(kMinEdgeSteps) + " float steps, e.g. triangle " + std::to_string(example) +
                             " near " + point_text(p) + ", where floats are " + float_text(example_step) +
                             " apart: their vertices are rounded to that grid; move the scene nearer the origin");
}

}  // namespace

std::string point_text(const Vec3& p) {
    std::string text = "(";
    text.append(float_text(p.x)).append(", ").append(float_text(p.y)).append(", ").append(float_text(p.z)).append(")");
    return text;
}

std::optional<std::string> coordinate_problem(float c) {
    if (std::isnan(c)) return "is NaN";
    if (!std::isfinite(c)) return "is infinite";
    if (std::abs(c) > kMaxCoordinate)
        return "is " + float_text(c) + ", outside the supported range (" + std::string(kCoordinateRangeText) + ")";
    return std::nullopt;
}

std::optional<std::string> coordinate_problem(const Vec3& p) {
    for (int i = 0; i < 3; ++i) {
        if (std::isnan(p[i])) return "is NaN";
        if (!std::isfinite(p[i])) return point_text(p) + " is infinite";
    }
    for (int i = 0; i < 3; ++i)
        if (std::abs(p[i]) > kMaxCoordinate)
            return "is at " + point_text(p) + ", outside the supported range (" + std::string(kCoordinateRangeText) + ")";
    return std::nullopt;
}

namespace {

// Whether coordinate_problem has nothing to say, without making its message (this runs for every
// vertex): finite and within the supported range.
bool within_range(float c) { return std::abs(c) <= kMaxCoordinate; }
bool within_range(const Vec3& p) { return within_range(p.x) && within_range(p.y) && within_range(p.z); }

}  // namespace

void check_world_scene(Scene& scene, bool passes) {
    const Mesh& mesh = scene.mesh;
    // Memory first: the renderers' copies of the mesh are still to come.
    if (auto over = over_memory_budget(int64_t(mesh.triangle_count()) * kBytesPerTriangle,
                                       "the mesh of " + std::to_string(mesh.triangle_count()) + " triangles",
                                       "use a coarser mesh, fewer subdivisions or a lower tessellation level"))
        fail(scene, *over);
    // Each array's first bad vertex, as the loop over them found it.
    const size_t vertices = mesh.positions.size();
    if (size_t i = first_where(vertices, [&](size_t i) { return !within_range(mesh.positions[i]); }); i < vertices)
        fail(scene, "vertex " + std::to_string(i) + " of the world-space mesh " + *coordinate_problem(mesh.positions[i]));
    if (mesh.has_normals())
        if (size_t i = first_where(mesh.normals.size(),
                                   [&](size_t i) { return !is_finite(mesh.normals[i]) || !(length(mesh.normals[i]) > 0.5f); });
            i < mesh.normals.size())
            fail(scene, "the normal of vertex " + std::to_string(i) + " of the world-space mesh is " +
                            point_text(mesh.normals[i]) + ", not a unit vector");
    if (mesh.has_texcoords()) {
        auto problem = [&](size_t i) {
            auto p = coordinate_problem(mesh.texcoords[i].x);
            return p ? p : coordinate_problem(mesh.texcoords[i].y);
        };
        if (size_t i = first_where(mesh.texcoords.size(),
                                   [&](size_t i) { return !within_range(mesh.texcoords[i].x) || !within_range(mesh.texcoords[i].y); });
            i < mesh.texcoords.size())
            fail(scene, "a texture coordinate of vertex " + std::to_string(i) + " " + *problem(i));
    }
    if (mesh.has_colors())
        if (size_t i = first_where(mesh.colors.size(),
                                   [&](size_t i) {
                                       const Color& c = mesh.colors[i];
                                       return !(c.x >= 0 && c.x <= kMaxColour) || !(c.y >= 0 && c.y <= kMaxColour) ||
                                              !(c.z >= 0 && c.z <= kMaxColour);
                                   });
            i < mesh.colors.size())
            fail(scene, "the colour of vertex " + std::to_string(i) + " of the world-space mesh is " +
                            point_text(mesh.colors[i]) + ", not a colour (each channel finite, in [0, 1e6])");
    if (mesh.has_tangents())
        if (size_t i = first_where(mesh.tangents.size(),
                                   [&](size_t i) {
                                       const Vec4& t = mesh.tangents[i];
                                       return !std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z) ||
                                              !std::isfinite(t.w);
                                   });
            i < mesh.tangents.size())
            fail(scene, "the tangent of vertex " + std::to_string(i) + " of the world-space mesh is not finite");

    const Camera& c = scene.camera;
    if (auto problem = coordinate_problem(c.position)) fail(scene, "the camera position " + *problem);
    if (auto problem = coordinate_problem(c.look_at)) fail(scene, "the camera's look_at point " + *problem);
    if (!is_finite(c.up) || !(length(c.up) > 0)) fail(scene, "the camera's up vector " + point_text(c.up) + " is not a direction");
    if (!(c.near > 0) || !std::isfinite(c.far) || !(c.far > c.near) || !std::isfinite(c.fov_y_degrees) ||
        !std::isfinite(c.ortho_height))
        fail(scene, "the camera's projection is not finite (near " + float_text(c.near) + ", far " + float_text(c.far) + ")");
    if (!(length(c.look_at - c.position) > 0)) fail(scene, "the camera's position and look_at point coincide");

    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& l = scene.lights[i];
        const std::string name = "light " + std::to_string(i);
        if (l.type != LightType::Directional)
            if (auto problem = coordinate_problem(l.position)) fail(scene, "the position of " + name + " " + *problem);
        if (l.type != LightType::Point && (!is_finite(l.direction) || !(length(l.direction) > 0.5f)))
            fail(scene, "the direction of " + name + " is " + point_text(l.direction) + ", not a unit vector");
        check_colour(scene, l.ambient, "the ambient colour of " + name);
        check_colour(scene, l.diffuse, "the diffuse colour of " + name);
        check_colour(scene, l.specular, "the specular colour of " + name);
        if (!std::isfinite(l.constant_attenuation) || !std::isfinite(l.linear_attenuation) ||
            !std::isfinite(l.quadratic_attenuation))
            fail(scene, "the attenuation of " + name + " is not finite");
    }
    for (const Material& m : scene.materials) {
        const std::string name = "material '" + m.name + "'";
        check_colour(scene, m.ambient, "the ambient colour of " + name);
        check_colour(scene, m.diffuse, "the diffuse colour of " + name);
        check_colour(scene, m.specular, "the specular colour of " + name);
        check_colour(scene, m.emission, "the emission of " + name);
        if (!std::isfinite(m.shininess) || !std::isfinite(m.roughness) || !std::isfinite(m.metallic) ||
            !std::isfinite(m.opacity) || !std::isfinite(m.displacement_scale))
            fail(scene, "a parameter of " + name + " is not finite");
    }
    check_colour(scene, scene.shading.global_ambient, "the global ambient colour");
    check_colour(scene, scene.output.background, "the background colour");
    check_colour(scene, scene.fog.color, "the fog colour");
    if (scene.environment) {
        check_colour(scene, scene.environment->color, "the environment colour");
        check_colour(scene, Color(scene.environment->intensity), "the environment intensity");
    }
    check_colour(scene, Color(scene.fog.density, scene.fog.falloff, 0), "the fog density and falloff");
    check_output_memory(scene, passes);
    warn_about_precision(scene);
}

std::optional<std::string> output_memory_problem(const OutputSettings& output, bool passes) {
    const int64_t pixels = int64_t(output.width) * output.height;
    return over_memory_budget(pixels * kBytesPerPixel * (passes ? 5 : 1),
                              "an image of " + std::to_string(output.width) + " x " + std::to_string(output.height) +
                                  " pixels" + (passes ? " with its four passes" : ""),
                              passes ? "lower [output] width and height (or --size), or leave out --passes"
                                     : "lower [output] width and height (or --size)");
}

void check_output_memory(const Scene& scene, bool passes) {
    if (auto over = output_memory_problem(scene.output, passes)) throw InputError(scene.source, 0, *over);
}

}  // namespace senca
