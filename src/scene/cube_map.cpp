#include "scene/cube_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "core/error.h"
#include "core/image_file.h"
#include "scene/environment.h"
#include "scene/toml_text.h"

namespace senca {

namespace {

constexpr const char* kFaceNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};

std::string size_text(const Image& image) { return std::to_string(image.width) + " x " + std::to_string(image.height); }

// Bilinear between texel centres, clamped to the face's edge texels.
Color face_lookup(const Image& face, float s, float t) {
    const int n = face.width;
    const float x = s * float(n) - 0.5f, y = t * float(n) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float ax = x - fx, ay = y - fy;
    const int x0 = std::clamp(int(fx), 0, n - 1), x1 = std::clamp(int(fx) + 1, 0, n - 1);
    const int y0 = std::clamp(int(fy), 0, n - 1), y1 = std::clamp(int(fy) + 1, 0, n - 1);
    return lerp(lerp(face.at(x0, y0), face.at(x1, y0), ax), lerp(face.at(x0, y1), face.at(x1, y1), ax), ay);
}

[[noreturn]] void fail_at(const std::string& file, const toml::node& at, const std::string& message) {
    throw InputError(file, line_of(at), message);
}

}  // namespace

CubeCoordinate cube_coordinate(const Vec3& r) {
    const float ax = std::abs(r.x), ay = std::abs(r.y), az = std::abs(r.z);
    CubeFace face;
    float sc, tc, ma;
    // Ties go to x, then y (the table leaves them open; either face has the same texel at an edge).
    if (ax >= ay && ax >= az) {
        face = r.x >= 0 ? CubeFace::PositiveX : CubeFace::NegativeX;
        sc = r.x >= 0 ? -r.z : r.z;
        tc = -r.y;
        ma = ax;
    } else if (ay >= az) {
        face = r.y >= 0 ? CubeFace::PositiveY : CubeFace::NegativeY;
        sc = r.x;
        tc = r.y >= 0 ? r.z : -r.z;
        ma = ay;
    } else {
        face = r.z >= 0 ? CubeFace::PositiveZ : CubeFace::NegativeZ;
        sc = r.z >= 0 ? r.x : -r.x;
        tc = -r.y;
        ma = az;
    }
    const float inv = ma > 0 ? 1.0f / ma : 0.0f;
    return {face, 0.5f * (sc * inv + 1.0f), 0.5f * (tc * inv + 1.0f)};
}

std::string cube_faces_problem(const CubeFaces& faces) {
    for (int i = 0; i < 6; ++i) {
        const Image& f = faces[size_t(i)];
        if (f.width != f.height || f.width <= 0)
            return std::string("face ") + kFaceNames[i] + " is " + size_text(f) + " pixels; cube faces must be square";
        if (f.width != faces[0].width)
            return std::string("face ") + kFaceNames[i] + " is " + size_text(f) + " pixels and face px " +
                   size_text(faces[0]) + "; all six faces must be the same size";
    }
    return "";
}

Image equirect_from_cube(const CubeFaces& faces) {
    if (const std::string problem = cube_faces_problem(faces); !problem.empty()) throw std::invalid_argument(problem);
    const int n = faces[0].width;
    Image out(4 * n, 2 * n);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const Vec2 uv{(float(x) + 0.5f) / float(out.width), (float(y) + 0.5f) / float(out.height)};
            const CubeCoordinate c = cube_coordinate(environment_direction(uv));
            out.at(x, y) = face_lookup(faces[size_t(c.face)], c.s, c.t);
        }
    return out;
}

Image read_cube_map(const toml::node& cube, const std::string& scene_file, const std::filesystem::path& folder) {
    const std::string label = "'cube' in [environment]";
    auto fail = [&](const toml::node& at, const std::string& message) { fail_at(scene_file, at, message); };
    const toml::array* list = cube.as_array();
    if (!list) fail(cube, label + " must be an array of 6 image files (px, nx, py, ny, pz, nz), not " + type_text(cube.type()));
    if (list->size() != 6)
        fail(cube, label + " must name 6 faces in OpenGL's order px, nx, py, ny, pz, nz (got " +
                       std::to_string(list->size()) + ")");
    CubeFaces faces;
    for (size_t i = 0; i < 6; ++i) {
        const toml::node& entry = *list->get(i);
        const std::string face = std::string("face ") + kFaceNames[i];
        const auto* name_node = entry.as_string();
        if (!name_node) fail(entry, label + ": " + face + " must be a file name (a string), not " + type_text(entry.type()));
        const std::string name = name_node->get();
        std::string ext = std::filesystem::path(name).extension().string();
        for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        constexpr std::string_view kImageTypes[] = {".hdr", ".exr", ".png", ".jpg", ".jpeg"};
        if (std::find(std::begin(kImageTypes), std::end(kImageTypes), ext) == std::end(kImageTypes))
            fail(entry, label + ": " + face + " must be an .hdr, .exr, .png or .jpg file (got \"" + name + "\")");
        const std::filesystem::path resolved = folder / name;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(resolved, ec))
            fail(entry, "cannot open cube " + face + " '" + name + "' (looked for " + resolved.string() + ")");
        try {
            // 8-bit faces are sRGB-encoded, as an [environment] image is taken to be.
            faces[i] = read_image(resolved.string(), OutputEncoding::Srgb);
        } catch (const InputError& error) {
            fail(entry, "cannot read cube " + face + " '" + name + "': " + error.message());
        }
        for (size_t p = 0; p < faces[i].pixels.size(); ++p) {
            const Color& c = faces[i].pixels[p];
            if (!is_finite(c) || c.x < 0 || c.y < 0 || c.z < 0)
                fail(entry, "cube " + face + " '" + name + "' has a negative or non-finite value at pixel (" +
                                std::to_string(p % size_t(faces[i].width)) + ", " +
                                std::to_string(p / size_t(faces[i].width)) + ")");
        }
    }
    if (const std::string problem = cube_faces_problem(faces); !problem.empty()) {
        // At the first face that does not fit.
        size_t at = 0;
        for (size_t i = 0; i < 6; ++i)
            if (faces[i].width != faces[i].height || faces[i].width != faces[0].width) {
                at = i;
                break;
            }
        fail(*list->get(at), label + ": " + problem);
    }
    return equirect_from_cube(faces);
}

}  // namespace senca
