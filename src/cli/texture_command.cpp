#include "cli/texture_command.h"

#include <algorithm>
#include <cmath>

#include "core/image_file.h"
#include "core/parallel.h"
#include "texture/node_parser.h"

namespace senca {

namespace {

// The square [0, 1]^2 seen straight on, one texel-sized footprint per pixel: u to the right,
// v up (row 0 is v = 1), the object-space point (u, v, 0).
ShadingPoint square_point(int x, int y, int n) {
    const float pixel = 1.0f / float(n);
    ShadingPoint p;
    p.lookup.uv = {(float(x) + 0.5f) * pixel, 1.0f - (float(y) + 0.5f) * pixel};
    p.lookup.duv_dx = {pixel, 0.0f};
    p.lookup.duv_dy = {0.0f, -pixel};
    p.object_position = {p.lookup.uv.x, p.lookup.uv.y, 0.0f};
    p.object_footprint = pixel;
    return p;
}

// The unit sphere seen orthographically down -z, filling the picture.
Vec3 sphere_surface(float sx, float sy) { return {sx, sy, std::sqrt(std::max(0.0f, 1.0f - sx * sx - sy * sy))}; }

// Longitude-latitude coordinates: u = 1/2 + atan2(x, z) / 2 pi, v = 1/2 + asin(y) / pi.
Vec2 sphere_uv(const Vec3& p) {
    return {0.5f + std::atan2(p.x, p.z) / (2.0f * kPi), 0.5f + std::asin(std::clamp(p.y, -1.0f, 1.0f)) / kPi};
}

// A point of the sphere preview, or nothing outside the disc. Derivatives are the differences
// to the neighbouring pixels' points; the object footprint is the pixel's width on the
// surface, stretched by 1 / cos of the viewing angle toward the silhouette.
std::optional<ShadingPoint> sphere_point(int x, int y, int n, Vec3& normal) {
    const float pixel = 2.0f / float(n);
    const float sx = -1.0f + (float(x) + 0.5f) * pixel, sy = 1.0f - (float(y) + 0.5f) * pixel;
    if (sx * sx + sy * sy > 1.0f) return std::nullopt;
    const Vec3 p = sphere_surface(sx, sy);
    const Vec2 uv = sphere_uv(p);
    const auto difference = [&](float ex, float ey) {
        // The neighbour clamped onto the disc, so the silhouette pixels keep finite derivatives.
        float nx = sx + ex, ny = sy + ey;
        const float r = std::hypot(nx, ny);
        if (r > 1.0f) {
            nx /= r;
            ny /= r;
        }
        const Vec2 q = sphere_uv(sphere_surface(nx, ny));
        float du = q.x - uv.x;
        if (du > 0.5f) du -= 1.0f;  // across the seam behind the sphere
        if (du < -0.5f) du += 1.0f;
        return Vec2{du, q.y - uv.y};
    };
    ShadingPoint s;
    s.lookup.uv = uv;
    s.lookup.duv_dx = difference(pixel, 0.0f);
    s.lookup.duv_dy = difference(0.0f, -pixel);
    s.object_position = p;
    s.object_footprint = pixel / std::max(p.z, 0.1f);
    normal = p;
    return s;
}

}  // namespace

CLI::App* add_texture_command(CLI::App& app, TextureCommandFlags& flags) {
    CLI::App* command = app.add_subcommand("texture", "a picture of one texture node (docs/textures.md)");
    command->add_option("input", flags.input, "node file (.toml): one texture node table")->required();
    command->add_option("-o,--output", flags.output, "output image: .png, .ppm or .exr")->required();
    command->add_option("--size", flags.size, "the picture's side in pixels (default 256)")->check(CLI::Range(1, 8192));
    command->add_option("--preview", flags.preview, "square: uv over [0,1]^2; sphere: a lit ball, longitude-latitude uv")
        ->check(CLI::IsMember({"square", "sphere"}));
    command->add_flag("--unfiltered", flags.unfiltered, "point-sample the node (no footprint), to compare with the filtered picture");
    return command;
}

int run_texture_command(const TextureCommandFlags& flags) {
    check_output_path(flags.output);
    TextureCache cache;
    const TextureNodePtr node = load_texture_node_file(flags.input, cache);
    const int n = flags.size;
    const bool sphere = flags.preview == "sphere";
    Image image(n, n, Color(0.05f));
    // The sphere's light: a fixed direction up and to the left, Lambert plus a little ambient.
    const Vec3 light = normalize(Vec3(-0.5f, 0.6f, 0.8f));
    const auto shade = [&](ShadingPoint p) {
        if (flags.unfiltered) {
            p.lookup.duv_dx = p.lookup.duv_dy = {0.0f, 0.0f};
            p.object_footprint = 0.0f;
        }
        return node->evaluate(p);
    };
    parallel::parallel_for(0, n, [&](int y) {
        for (int x = 0; x < n; ++x) {
            if (!sphere) {
                image.at(x, y) = shade(square_point(x, y, n));
                continue;
            }
            Vec3 normal;
            if (auto p = sphere_point(x, y, n, normal))
                image.at(x, y) = shade(*p) * (0.15f + 0.85f * std::max(0.0f, dot(normal, light)));
        }
    });
    write_image(flags.output, image, OutputEncoding::Srgb);
    return 0;
}

}  // namespace senca
