#include "scene/mtl_textures.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <tiny_obj_loader.h>

#include "core/error.h"
#include "core/image_file.h"
#include "scene/cube_map.h"
#include "scene/environment.h"
#include "scene/displacement.h"
#include "scene/sphere_map.h"
#include "texture/node.h"

namespace senca {
namespace {

// "FILE:LINE" of the statement that named a map, or what names it where there are no lines
// (a material of a binary format: "material 'name'").
std::string where(const TextureReference& ref) {
    return ref.line > 0 ? ref.source + ":" + std::to_string(ref.line) : ref.source;
}


// MTL names no threshold for map_d: cut at half, glTF's default alphaCutoff.
constexpr float kMtlAlphaCutoff = 0.5f;

// The channel a scalar map reads (-imfchan r|g|b; m, l and z read the mean of the channels).
TextureNodePtr scalar_channel(TextureNodePtr image, char channel) {
    if (!image) return nullptr;
    switch (channel) {
        case 'r': return std::make_shared<ChannelNode>(image, 0);
        case 'g': return std::make_shared<ChannelNode>(image, 1);
        case 'b': return std::make_shared<ChannelNode>(image, 2);
        default: return image;  // evaluate_scalar takes the mean
    }
}

// The pyramid of an image a model file holds (scene/material.h EmbeddedImage), decoded as the
// same file would be; InputError naming it when it cannot be.
std::shared_ptr<const MipPyramid> embedded_pyramid(const EmbeddedImage& e, const std::string& name, TextureColorSpace space) {
    const OutputEncoding encoding = space == TextureColorSpace::Srgb ? OutputEncoding::Srgb : OutputEncoding::Linear;
    if (e.width == 0) {
        ImageWithAlpha decoded = read_image_with_alpha_from_memory(e.bytes, name, encoding, e.type);
        return std::make_shared<const MipPyramid>(decoded.color, &decoded.alpha, space);
    }
    if (e.width < 0 || e.height <= 0 || int64_t(e.width) * e.height > kMaxReadPixels ||
        e.bytes.size() != size_t(e.width) * size_t(e.height) * 4)
        throw InputError(name, 0, "cannot read image: " + std::to_string(e.width) + " x " + std::to_string(e.height) +
                                      " texels in " + std::to_string(e.bytes.size()) + " bytes");
    Image image(e.width, e.height);
    std::vector<float> alpha(size_t(e.width) * size_t(e.height));
    auto decode = [&](unsigned char k) { return space == TextureColorSpace::Srgb ? srgb_to_linear(k / 255.0f) : k / 255.0f; };
    for (int y = 0; y < e.height; ++y)
        for (int x = 0; x < e.width; ++x) {
            const size_t i = size_t(y) * size_t(e.width) + size_t(x);
            const unsigned char* t = &e.bytes[4 * i];
            image.at(x, y) = {decode(t[0]), decode(t[1]), decode(t[2])};
            alpha[i] = t[3] / 255.0f;
        }
    return std::make_shared<const MipPyramid>(image, &alpha, space);
}

class MapBinder {
public:
    explicit MapBinder(std::vector<std::string>& warnings) : warnings_(warnings) {}

    TextureNodePtr image(const TextureReference& ref, TextureColorSpace space) {
        const auto key = std::make_pair(ref.path, space);
        std::shared_ptr<const MipPyramid> pyramid;
        if (auto it = pyramids_.find(key); it != pyramids_.end()) {
            pyramid = it->second;
            if (!pyramid) return nullptr;
        } else {
            try {
                pyramid = ref.embedded ? embedded_pyramid(*ref.embedded, ref.path, space) : load_mip_pyramid(ref.path, space);
            } catch (const InputError& e) {
                // As for a missing map file: the material is drawn without this map.
                warnings_.push_back(where(ref) + ": cannot read texture map '" + ref.path +
                                    "' (" + e.message() + "); the map is left out");
                pyramids_[key] = nullptr;
                return nullptr;
            }
            pyramids_[key] = pyramid;
        }
        ImageSampler sampler;
        sampler.wrap_u = sampler.wrap_v = ref.clamp ? WrapMode::Clamp : WrapMode::Repeat;
        sampler.filter = TextureFilter::Trilinear;
        UvTransform transform;
        transform.scale = ref.scale;
        transform.offset = ref.offset;
        return std::make_shared<ImageNode>(ImageTexture(pyramid, sampler), transform);
    }

    // image x constant, the MTL meaning of a colour map (null when the image is left out).
    TextureNodePtr times(TextureNodePtr node, const Color& constant) {
        if (!node) return nullptr;
        return std::make_shared<ScaleNode>(std::move(node), std::make_shared<ConstantNode>(constant));
    }

    void unsupported(const std::optional<TextureReference>& ref, const std::string& what) {
        if (ref) warnings_.push_back(where(*ref) + ": " + what + " is not drawn yet");
    }

private:
    std::vector<std::string>& warnings_;
    std::map<std::pair<std::string, TextureColorSpace>, std::shared_ptr<const MipPyramid>> pyramids_;
};

// One MTL refl statement of a material, its options as tinyobjloader reads them.
struct ReflectionStatement {
    tinyobj::texture_type_t type;
    std::string path;  // resolved against the MTL file's folder
    int line;
};

// The refl statements of material `name` (its last definition) in the MTL file `mtl`.
// tinyobjloader keeps only a material's last refl, and a cube takes six: each statement is given
// to tinyobjloader alone, so its options mean what they mean everywhere else.
std::vector<ReflectionStatement> reflection_statements(const std::string& mtl, const std::string& name) {
    std::ifstream in(mtl, std::ios::binary);
    std::vector<ReflectionStatement> found;
    std::string text;
    bool inside = false;
    for (int line = 1; std::getline(in, text); ++line) {
        std::istringstream words(text);
        std::string keyword, word, rest;
        words >> keyword;
        if (keyword == "newmtl") {
            while (words >> word) rest += (rest.empty() ? "" : " ") + word;  // tinyobjloader's name: the rest
            inside = rest == name;
            if (inside) found.clear();  // a repeated name: its last definition counts
        } else if (inside && keyword == "refl") {
            std::istringstream one("newmtl m\n" + text + "\n");
            std::vector<tinyobj::material_t> parsed;
            std::map<std::string, int> names;
            std::string warn, err;
            tinyobj::LoadMtl(&names, &parsed, &one, &warn, &err);
            if (parsed.empty()) continue;
            std::string file = parsed[0].reflection_texname;
            while (!file.empty() && std::isspace(static_cast<unsigned char>(file.back()))) file.pop_back();
            if (file.empty()) continue;
            const std::filesystem::path relative(file);
            const std::filesystem::path resolved =
                relative.is_absolute() ? relative : std::filesystem::path(mtl).parent_path() / relative;
            found.push_back({parsed[0].reflection_texopt.type, resolved.lexically_normal().string(), line});
        }
    }
    return found;
}

// The six MTL cube faces in OpenGL's face order (px, nx, py, ny, pz, nz): right, left, top,
// bottom, front, back, the order sky-box image sets are uploaded to GL_TEXTURE_CUBE_MAP_POSITIVE_X + i.
constexpr tinyobj::texture_type_t kCubeFaceTypes[6] = {tinyobj::TEXTURE_TYPE_CUBE_RIGHT, tinyobj::TEXTURE_TYPE_CUBE_LEFT,
                                                       tinyobj::TEXTURE_TYPE_CUBE_TOP,   tinyobj::TEXTURE_TYPE_CUBE_BOTTOM,
                                                       tinyobj::TEXTURE_TYPE_CUBE_FRONT, tinyobj::TEXTURE_TYPE_CUBE_BACK};
constexpr const char* kCubeFaceNames[6] = {"cube_right", "cube_left", "cube_top", "cube_bottom", "cube_front", "cube_back"};

// The environment refl names for material m (ref: its last refl statement): a sphere map
// (scene/sphere_map.h) or six cube faces (scene/cube_map.h), converted to an equirectangular map.
// A file that cannot be read, a missing face or faces that do not fit are warnings at the MTL
// line, and the material is drawn without the reflection map (null).
std::shared_ptr<const Environment> reflection_environment(const Material& m, const TextureReference& ref,
                                                          std::vector<std::string>& warnings) {
    auto warn = [&](int line, const std::string& what) {
        warnings.push_back(ref.source + ":" + std::to_string(line) + ": refl of material '" + m.name + "': " + what +
                           "; the material is drawn without it");
        return nullptr;
    };
    auto environment = std::make_shared<Environment>();
    if (ref.sphere) {
        try {
            environment->image = equirect_from_sphere_map(read_image(ref.path, OutputEncoding::Srgb));
        } catch (const InputError& e) {
            return warn(ref.line, "cannot read sphere map '" + ref.path + "' (" + e.message() + ")");
        }
        environment->image_path = ref.path;
        return environment;
    }
    CubeFaces faces;
    std::optional<int> face_line[6];
    for (const ReflectionStatement& statement : reflection_statements(ref.source, m.name))
        for (int i = 0; i < 6; ++i) {
            if (statement.type != kCubeFaceTypes[i]) continue;
            try {
                faces[size_t(i)] = read_image(statement.path, OutputEncoding::Srgb);
            } catch (const InputError& e) {
                return warn(statement.line, std::string("cannot read ") + kCubeFaceNames[i] + " '" + statement.path +
                                                "' (" + e.message() + ")");
            }
            face_line[i] = statement.line;
        }
    std::string missing;
    int named = 0;
    for (int i = 0; i < 6; ++i) {
        if (face_line[i]) ++named;
        else missing += std::string(missing.empty() ? "" : ", ") + kCubeFaceNames[i];
    }
    if (named == 0) return warn(ref.line, "needs -type sphere or -type cube_top|cube_bottom|cube_front|cube_back|cube_left|cube_right");
    if (!missing.empty()) return warn(ref.line, "a cube map needs six faces; missing " + missing);
    if (const std::string problem = cube_faces_problem(faces); !problem.empty()) return warn(ref.line, problem);
    environment->image = equirect_from_cube(faces);
    environment->image_path = ref.path;
    return environment;
}

}  // namespace

void bind_mtl_maps(Material& m, std::vector<std::string>& warnings) {
    const MaterialMaps& maps = m.maps;
    if (maps.empty()) return;
    MapBinder binder(warnings);
    MaterialTextures& t = m.textures;
    const TextureColorSpace colour = TextureColorSpace::Srgb, data = TextureColorSpace::Linear;
    if (maps.ambient) t.ambient = binder.times(binder.image(*maps.ambient, colour), m.ambient);
    if (maps.diffuse) t.diffuse = binder.times(binder.image(*maps.diffuse, colour), m.diffuse);
    if (maps.specular) t.specular = binder.times(binder.image(*maps.specular, colour), m.specular);
    if (maps.emission) t.emission = binder.times(binder.image(*maps.emission, colour), m.emission);
    if (maps.shininess)
        t.shininess = binder.times(scalar_channel(binder.image(*maps.shininess, data), maps.shininess->channel),
                                   Color(m.shininess));
    if (maps.bump) {
        t.bump = scalar_channel(binder.image(*maps.bump, data), maps.bump->channel);
        if (t.bump) t.bump_scale = maps.bump->bump_multiplier;
    }
    if (maps.normal) t.normal = binder.image(*maps.normal, data);
    if (maps.displacement) {
        // Real geometry (scene/displacement.h), moved when the scene is loaded: heights in the
        // map's channel (linear) times -bm; MTL names no tessellation, so the surface is
        // subdivided to edges of kMtlDisplacementEdgePixels on screen.
        t.displacement = scalar_channel(binder.image(*maps.displacement, data), maps.displacement->channel);
        if (t.displacement) {
            m.displacement_scale = maps.displacement->bump_multiplier;
            m.tessellation_edge_pixels = kMtlDisplacementEdgePixels;
        }
    }
    if (maps.opacity) {
        // map_d: a scalar map (linear data, -imfchan's channel, the mean by default) times d, drawn
        // as a cut-out at 0.5 (shading/surface.h); a constant d without a map stays opaque.
        t.opacity = binder.times(scalar_channel(binder.image(*maps.opacity, data), maps.opacity->channel), Color(m.opacity));
        if (t.opacity) m.alpha_cutoff = kMtlAlphaCutoff;
    }
    if (maps.reflection) {
        // refl: the material mirrors its own environment in place of the scene's. The MTL spec
        // weights a reflection by Ks (illum 3); a refl without illum 3 asks for a reflection as
        // well, so it gets illum 3's weighting: reflectivity Ks, added to the local colour.
        m.reflection_environment = reflection_environment(m, *maps.reflection, warnings);
        const bool reflects = m.reflectivity.x > 0 || m.reflectivity.y > 0 || m.reflectivity.z > 0;
        if (m.reflection_environment && !reflects && !t.reflectivity) {
            m.reflectivity = m.specular;
            m.reflection_mode = ReflectionMode::Add;
        }
    }
}

}  // namespace senca
