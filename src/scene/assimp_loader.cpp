#include "scene/assimp_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <cstring>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/error.h"
#include "core/image_file.h"
#include "scene/asset_path.h"
#include "scene/mtl_textures.h"
#include "scene/toml_text.h"

namespace senca {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

Mat4 to_mat4(const aiMatrix4x4& a) {
    Mat4 m;
    const float rows[4][4] = {{a.a1, a.a2, a.a3, a.a4}, {a.b1, a.b2, a.b3, a.b4}, {a.c1, a.c2, a.c3, a.c4}, {a.d1, a.d2, a.d3, a.d4}};
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m.m[r][c] = rows[r][c];
    return m;
}

Color colour(const aiMaterial& material, const char* key, unsigned type, unsigned index, Color fallback) {
    aiColor3D c;
    if (material.Get(key, type, index, c) != AI_SUCCESS) return fallback;
    const Color result{c.r, c.g, c.b};
    return std::isfinite(result.x) && std::isfinite(result.y) && std::isfinite(result.z) ? result : fallback;
}

// An image the model file holds (aiScene::mTextures): compressed (mHeight 0: the mWidth bytes
// of a PNG or JPEG file) or mWidth x mHeight aiTexels (b, g, r, a), as the reference's image.
TextureReference embedded_reference(const aiTexture& t, const std::string& file,
                                    const std::string& material_name) {
    auto image = std::make_shared<EmbeddedImage>();
    if (t.mHeight == 0) {
        const auto* bytes = reinterpret_cast<const unsigned char*>(t.pcData);
        if (bytes) image->bytes.assign(bytes, bytes + t.mWidth);
        image->type = lower(std::string(t.achFormatHint, strnlen(t.achFormatHint, sizeof t.achFormatHint)));
    } else {
        image->width = int(std::min<unsigned>(t.mWidth, 1u << 30));
        image->height = int(std::min<unsigned>(t.mHeight, 1u << 30));
        const size_t texels = size_t(t.mWidth) * size_t(t.mHeight);
        if (t.pcData && texels <= size_t(kMaxReadPixels)) {
            image->bytes.resize(4 * texels);
            for (size_t i = 0; i < texels; ++i) {
                const aiTexel& x = t.pcData[i];
                image->bytes[4 * i] = x.r, image->bytes[4 * i + 1] = x.g, image->bytes[4 * i + 2] = x.b, image->bytes[4 * i + 3] = x.a;
            }
        }
    }
    TextureReference reference;
    reference.path = "embedded texture " + file;  // the model file names it in messages
    reference.embedded = std::move(image);
    reference.source = "material '" + material_name + "'";
    return reference;
}

// A texture the material names, as an MTL map would be: an image the file holds ("*0", "*1",
// ... or a name the file gives one of its embedded images), or a file relative to the model's
// folder (Windows separators accepted); a warning and nothing for a missing one.
std::optional<TextureReference> texture(const aiScene& scene, const aiMaterial& material, aiTextureType type,
                                        const fs::path& folder, const std::string& path, const std::string& material_name,
                                        std::vector<std::string>& warnings) {
    aiString name;
    if (material.GetTexture(type, 0, &name) != AI_SUCCESS) return std::nullopt;
    std::string file = name.C_Str();
    if (file.empty()) return std::nullopt;
    if (const aiTexture* embedded = scene.GetEmbeddedTexture(file.c_str()))
        return embedded_reference(*embedded, file, material_name);
    if (file[0] == '*') {
        warnings.push_back("material '" + material_name + "': embedded texture '" + file + "' is not in the file (it holds " +
                           std::to_string(scene.mNumTextures) + (scene.mNumTextures == 1 ? " image" : " images") +
                           "); the map is left out");
        return std::nullopt;
    }
    std::string looked_for;
    const std::optional<FoundAsset> found = find_asset(folder, file, &looked_for);
    if (!found) {
        warnings.push_back("material '" + material_name + "': texture file '" + file + "' not found (looked for " +
                           looked_for + ")");
        return std::nullopt;
    }
    if (!found->note.empty()) warnings.push_back("material '" + material_name + "': texture file " + found->note);
    const fs::path resolved = found->path;
    (void)path;
    TextureReference reference;
    reference.path = resolved.string();
    reference.source = "material '" + material_name + "'";
    reference.line = 0;
    return reference;
}

// Counts in a header that the file is too small to hold (OFF's and PLY's vertex and face
// counts), refused before assimp reserves memory for them: every vertex takes at least 6 bytes
// of text ("0 0 0\n") or 12 of binary, every face at least 8 ("3 0 1 2\n") or 13.
void check_header_counts(const std::string& path) {
    const std::string ext = lower(fs::path(path).extension().string());
    if (ext != ".off" && ext != ".ply") return;
    std::error_code ec;
    const double size = double(fs::file_size(path, ec));
    std::ifstream in(path);
    std::string line;
    auto refuse = [&](const std::string& what, double count, int line_number) {
        throw InputError(path, line_number, "cannot read mesh: " + what + " " + number_text(count) + " does not fit in a file of " +
                                                number_text(size) + " bytes");
    };
    if (ext == ".off") {
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            if (line.empty() || line[0] == '#') continue;
            if (lower(line).find("off") != std::string::npos && number == 1) {
                std::istringstream rest(line.substr(lower(line).find("off") + 3));
                double v = 0, f = 0;
                if (rest >> v >> f) {
                    if (v * 6 > size) refuse("its vertex count", v, number);
                    if (f * 8 > size) refuse("its face count", f, number);
                    return;
                }
                continue;
            }
            std::istringstream counts(line);
            double v = 0, f = 0;
            if (counts >> v >> f) {
                if (v * 6 > size) refuse("its vertex count", v, number);
                if (f * 8 > size) refuse("its face count", f, number);
            }
            return;
        }
        return;
    }
    bool binary = false;
    int number = 0;
    while (std::getline(in, line) && number < 1000) {
        ++number;
        std::istringstream words(line);
        std::string word, element;
        words >> word;
        if (word == "format") binary = line.find("binary") != std::string::npos;
        if (word == "end_header") return;
        double count = 0;
        if (word == "element" && (words >> element >> count)) {
            if (element == "vertex" && count * (binary ? 12 : 6) > size) refuse("its vertex count", count, number);
            if (element == "face" && count * (binary ? 13 : 8) > size) refuse("its face count", count, number);
        }
    }
}

}  // namespace

bool assimp_reads(const std::string& extension) {
    const std::string ext = lower(extension);
    if (ext.empty() || ext == ".obj" || ext == ".gltf" || ext == ".glb" || ext == ".toml") return false;
    Assimp::Importer importer;
    return importer.IsExtensionSupported(ext.c_str());
}

AssimpModel load_assimp(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "cannot open mesh file");
    check_header_counts(path);
    Assimp::Importer importer;
    // Points and lines are dropped by the importer itself (senca draws triangles).
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType |
                                                       aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
        std::string why = importer.GetErrorString();
        if (why.empty()) why = "no meshes";
        std::replace(why.begin(), why.end(), '\n', ' ');
        throw InputError(path, 0, "cannot read mesh: " + why);
    }
    AssimpModel model;
    const fs::path folder = fs::path(path).parent_path();
    // Materials that give no diffuse colour of their own (assimp's default one included): white
    // where a mesh with vertex colours uses them, so that the colours show as they are.
    std::vector<bool> own_diffuse;
    for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
        const aiMaterial& source = *scene->mMaterials[i];
        Material m;
        aiString name;
        m.name = source.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length ? name.C_Str() : "material " + std::to_string(i);
        aiColor3D given;
        own_diffuse.push_back(source.Get(AI_MATKEY_COLOR_DIFFUSE, given) == AI_SUCCESS && m.name != AI_DEFAULT_MATERIAL_NAME);
        m.diffuse = colour(source, AI_MATKEY_COLOR_DIFFUSE, m.diffuse);
        m.ambient = colour(source, AI_MATKEY_COLOR_AMBIENT, m.ambient);
        m.specular = colour(source, AI_MATKEY_COLOR_SPECULAR, m.specular);
        m.emission = colour(source, AI_MATKEY_COLOR_EMISSIVE, m.emission);
        float shininess = 0;
        if (source.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess) && shininess >= 0)
            m.shininess = std::min(shininess, 1e4f);
        else
            // No exponent, no Phong highlight: the default materials of PLY and STL (and assimp's
            // own) give a white specular colour without one, which with f = 0 would paint the
            // whole lit side white; the specular stays senca's default black.
            m.specular = Color(0.0f);
        m.maps.diffuse = texture(*scene, source, aiTextureType_DIFFUSE, folder, path, m.name, model.warnings);
        m.maps.specular = texture(*scene, source, aiTextureType_SPECULAR, folder, path, m.name, model.warnings);
        m.maps.emission = texture(*scene, source, aiTextureType_EMISSIVE, folder, path, m.name, model.warnings);
        m.maps.normal = texture(*scene, source, aiTextureType_NORMALS, folder, path, m.name, model.warnings);
        m.maps.bump = texture(*scene, source, aiTextureType_HEIGHT, folder, path, m.name, model.warnings);
        if (m.maps.bump) m.maps.bump->channel = 'l';
        bind_mtl_maps(m, model.warnings);
        model.materials.push_back(std::move(m));
    }
    if (model.materials.empty()) model.materials.push_back(Material{});
    own_diffuse.resize(model.materials.size(), false);

    bool all_normals = true;
    std::function<void(const aiNode&, const Mat4&)> visit = [&](const aiNode& node, const Mat4& parent) {
        const Mat4 transform = parent * to_mat4(node.mTransformation);
        for (unsigned k = 0; k < node.mNumMeshes; ++k) {
            const aiMesh& source = *scene->mMeshes[node.mMeshes[k]];
            if (!(source.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
            Mesh mesh;
            mesh.positions.resize(source.mNumVertices);
            for (unsigned v = 0; v < source.mNumVertices; ++v)
                mesh.positions[v] = {source.mVertices[v].x, source.mVertices[v].y, source.mVertices[v].z};
            if (source.HasNormals()) {
                mesh.normals.resize(source.mNumVertices);
                for (unsigned v = 0; v < source.mNumVertices; ++v)
                    mesh.normals[v] = {source.mNormals[v].x, source.mNormals[v].y, source.mNormals[v].z};
            } else {
                all_normals = false;
            }
            if (source.HasTextureCoords(0)) {
                mesh.texcoords.resize(source.mNumVertices);
                for (unsigned v = 0; v < source.mNumVertices; ++v)
                    mesh.texcoords[v] = {source.mTextureCoords[0][v].x, source.mTextureCoords[0][v].y};
            }
            // The first colour set, linear RGB (its alpha is not read).
            if (source.HasVertexColors(0)) {
                mesh.colors.resize(source.mNumVertices);
                for (unsigned v = 0; v < source.mNumVertices; ++v)
                    mesh.colors[v] = {source.mColors[0][v].r, source.mColors[0][v].g, source.mColors[0][v].b};
                const unsigned id = std::min(source.mMaterialIndex, unsigned(model.materials.size() - 1));
                if (!own_diffuse[id]) model.materials[id].diffuse = Color(1.0f);
            }
            for (unsigned f = 0; f < source.mNumFaces; ++f) {
                const aiFace& face = source.mFaces[f];
                if (face.mNumIndices != 3) continue;
                for (int c = 0; c < 3; ++c) mesh.indices.push_back(face.mIndices[c]);
                mesh.material_ids.push_back(std::min(source.mMaterialIndex, unsigned(model.materials.size() - 1)));
            }
            if (mesh.indices.empty()) continue;
            transform_mesh(mesh, transform);
            append_mesh(model.mesh, mesh);
        }
        for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], transform);
    };
    visit(*scene->mRootNode, Mat4::identity());
    if (model.mesh.triangle_count() == 0) throw InputError(path, 0, "cannot read mesh: it has no triangles");
    model.normals_from_file = all_normals && model.mesh.has_normals();
    // A file's normal that is not a unit vector (STL's degenerate facets have (0, 0, 0)) would be
    // refused by the scene check: such a file's normals are computed instead.
    if (model.normals_from_file)
        for (const Vec3& n : model.mesh.normals)
            if (!(std::abs(length(n) - 1.0f) < 0.01f)) {
                model.normals_from_file = false;
                model.warnings.push_back("some of its normals are not unit vectors; the normals are computed instead");
                break;
            }
    if (!model.normals_from_file) model.mesh.normals.clear();
    return model;
}

}  // namespace senca
