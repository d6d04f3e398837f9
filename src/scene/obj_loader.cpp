#include "scene/obj_loader.h"
#include "scene/asset_path.h"
#include "scene/mtl_textures.h"
#include "scene/obj_parser.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>
#include <unordered_map>

#include "core/error.h"
#include "core/memory_budget.h"
#include "core/parallel.h"
#include "scene/scene_check.h"

namespace senca {

Material default_material() {
    Material m;
    m.name = "default";
    m.ambient = {0.2f, 0.2f, 0.2f};
    m.diffuse = {0.6f, 0.6f, 0.6f};
    m.specular = {0.4f, 0.4f, 0.4f};
    m.shininess = 32.0f;
    return m;
}

namespace {

namespace fs = std::filesystem;

std::string read_whole_file(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "cannot open file (no such file)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "cannot read file");
    return text.str();
}

// One line of an OBJ file split into whitespace-separated words, comments dropped.
std::vector<std::string_view> words_of(std::string_view line) {
    if (size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    std::vector<std::string_view> words;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

// Calls f(line_number, words) for every non-empty line.
template <typename F>
void for_each_line(const std::string& text, F&& f) {
    int number = 0;
    size_t pos = 0;
    while (pos <= text.size()) {
        size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        ++number;
        auto words = words_of(std::string_view(text).substr(pos, end - pos));
        if (!words.empty()) f(number, words);
        pos = end + 1;
    }
}

// A float as the file spells it; nullopt when the word is not a number at all.
std::optional<float> parse_float(std::string_view word) {
    // strtod, unlike tinyobjloader, reads "nan" and "inf", and turns 1e999 into inf (1e-999 into 0).
    std::string s(word);
    char* end = nullptr;
    double value = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) return std::nullopt;
    return static_cast<float>(value);  // beyond float range becomes inf, as tinyobjloader would read it
}

std::optional<long long> parse_index(std::string_view word) {
    long long value = 0;
    if (!word.empty() && word[0] == '+') word.remove_prefix(1);
    auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (ec != std::errc() || end != word.data() + word.size()) return std::nullopt;
    return value;
}

// tinyobjloader reads "nan" as 0 and does not say which face index is out of range, so the
// file is checked here first, line by line, to report the offending line.
void check_obj_text(const std::string& path, const std::string& text) {
    long long positions = 0, normals = 0, texcoords = 0;
    auto check_numbers = [&](int line, const std::vector<std::string_view>& w, const char* what) {
        if (w.size() < 4) throw InputError(path, line, std::string(what) + " needs 3 coordinates");
        for (size_t i = 1; i <= 3; ++i) {
            auto value = parse_float(w[i]);
            if (!value) throw InputError(path, line, std::string(what) + " coordinate '" + std::string(w[i]) + "' is not a number");
            if (!std::isfinite(*value))
                throw InputError(path, line, std::string("non-finite ") + what + " coordinate '" + std::string(w[i]) + "'");
            // A normal is a direction: any finite length will do (it is normalised).
            if (std::string_view(what) == "vertex" && std::abs(*value) > kMaxCoordinate)
                throw InputError(path, line, std::string(what) + " coordinate '" + std::string(w[i]) +
                                                 "' is outside the supported range (" + kCoordinateRangeText + ")");
        }
    };
    for_each_line(text, [&](int line, const std::vector<std::string_view>& w) {
        if (w[0] == "v") {
            check_numbers(line, w, "vertex");
            ++positions;
        } else if (w[0] == "vn") {
            check_numbers(line, w, "normal");
            ++normals;
        } else if (w[0] == "vt") {
            // vt u [v [w]]: v and w default to 0 (the OBJ spec).
            if (w.size() < 2) throw InputError(path, line, "texture coordinate needs at least 1 value");
            for (size_t i = 1; i < w.size() && i <= 3; ++i) {
                auto value = parse_float(w[i]);
                if (!value)
                    throw InputError(path, line, "texture coordinate '" + std::string(w[i]) + "' is not a number");
                if (!std::isfinite(*value))
                    throw InputError(path, line, "non-finite texture coordinate '" + std::string(w[i]) + "'");
                if (std::abs(*value) > kMaxCoordinate)
                    throw InputError(path, line, "texture coordinate '" + std::string(w[i]) +
                                                     "' is outside the supported range (" + kCoordinateRangeText + ")");
            }
            ++texcoords;
        }
    });

    // Second pass: faces may name vertices defined further down, so the totals are known first.
    long long positions_so_far = 0, normals_so_far = 0, texcoords_so_far = 0, triangles = 0;
    auto check_index = [&](int line, std::string_view word, long long so_far, long long total, const char* what,
                           const char* plural) {
        auto index = parse_index(word);
        if (!index) throw InputError(path, line, "face " + std::string(what) + " index '" + std::string(word) + "' is not an integer");
        if (*index == 0) throw InputError(path, line, "face " + std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
        long long resolved = *index > 0 ? *index - 1 : so_far + *index;  // negative: relative to the last one defined
        if (resolved < 0 || resolved >= total)
            throw InputError(path, line, "face " + std::string(what) + " index " + std::string(word) + " is out of range (the file has " +
                                             std::to_string(total) + " " + (total == 1 ? what : plural) + ")");
    };
    for_each_line(text, [&](int line, const std::vector<std::string_view>& w) {
        if (w[0] == "v") ++positions_so_far;
        else if (w[0] == "vn") ++normals_so_far;
        else if (w[0] == "vt") ++texcoords_so_far;
        else if (w[0] == "f") {
            if (w.size() < 4) throw InputError(path, line, "face has fewer than 3 vertices");
            triangles += (long long)w.size() - 3;  // a polygon of n corners becomes n - 2 triangles
            for (size_t i = 1; i < w.size(); ++i) {
                // v, v/vt, v//vn or v/vt/vn
                std::string_view corner = w[i];
                size_t s1 = corner.find('/');
                check_index(line, corner.substr(0, s1), positions_so_far, positions, "vertex", "vertices");
                if (s1 == std::string_view::npos) continue;
                std::string_view rest = corner.substr(s1 + 1);
                size_t s2 = rest.find('/');
                std::string_view vt = rest.substr(0, s2);
                if (!vt.empty()) check_index(line, vt, texcoords_so_far, texcoords, "texture coordinate", "texture coordinates");
                if (s2 != std::string_view::npos)
                    check_index(line, rest.substr(s2 + 1), normals_so_far, normals, "normal", "normals");
            }
        }
    });
    // The triangles are known before tinyobjloader or the renderers allocate anything for them.
    if (auto over = over_memory_budget(triangles * kBytesPerTriangle, "the mesh of " + std::to_string(triangles) + " triangles",
                                       "use a coarser mesh"))
        throw InputError(path, 0, *over);
}

// tinyobjloader's messages end in newlines and often carry "line N" (or "line: N").
int line_in_message(const std::string& message) {
    for (size_t at = message.find("line"); at != std::string::npos; at = message.find("line", at + 4)) {
        size_t digits = message.find_first_not_of(": ", at + 4);
        if (digits == at + 4 || digits == std::string::npos || !std::isdigit(static_cast<unsigned char>(message[digits])))
            continue;
        return std::atoi(message.c_str() + digits);
    }
    return 0;
}

std::string first_message(const std::string& text) {
    std::string s = text.substr(0, text.find('\n'));
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '.')) s.pop_back();
    return s;
}

// The MTL statements that name texture maps, by the MaterialMaps member they fill; tinyobjloader
// accepts the same spellings (map_bump and map_Bump for bump, map_disp for disp).
enum class MapSlot { Ambient, Diffuse, Specular, Shininess, Emission, Opacity, Bump, Displacement, Normal, Reflection };

std::optional<MapSlot> map_slot(std::string_view keyword) {
    if (keyword == "map_Ka") return MapSlot::Ambient;
    if (keyword == "map_Kd") return MapSlot::Diffuse;
    if (keyword == "map_Ks") return MapSlot::Specular;
    if (keyword == "map_Ns") return MapSlot::Shininess;
    if (keyword == "map_Ke") return MapSlot::Emission;
    if (keyword == "map_d") return MapSlot::Opacity;
    if (keyword == "bump" || keyword == "map_bump" || keyword == "map_Bump") return MapSlot::Bump;
    if (keyword == "disp" || keyword == "map_disp" || keyword == "map_Disp") return MapSlot::Displacement;
    if (keyword == "norm") return MapSlot::Normal;
    if (keyword == "refl") return MapSlot::Reflection;
    return std::nullopt;
}

// One MTL file as read: its path and, per material name, the line of each map statement.
struct MtlFile {
    std::string path;
    std::unordered_map<std::string, std::unordered_map<int, std::pair<std::string, int>>> map_lines;  // slot -> keyword, line
};

// tinyobjloader's MaterialFileReader, but remembering which file each material came from and on
// which lines its maps are named, for the maps' paths (relative to the MTL file) and messages.
class RecordingMaterialReader : public tinyobj::MaterialReader {
public:
    explicit RecordingMaterialReader(std::string base_dir) : base_dir_(std::move(base_dir)) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* material_map, std::string* warn, std::string* err) override {
        fs::path path = base_dir_.empty() ? fs::path(name) : fs::path(base_dir_) / name;
        std::error_code ec;
        std::ifstream in(path, std::ios::binary);
        if (!fs::is_regular_file(path, ec) || !in) {
            if (warn) *warn += "material file '" + name + "' not found (looked for " + path.string() + ")\n";
            return false;
        }
        std::ostringstream text;
        text << in.rdbuf();
        MtlFile file;
        file.path = path.string();
        std::string current;
        for_each_line(text.str(), [&](int line, const std::vector<std::string_view>& w) {
            if (w[0] == "newmtl") {
                // tinyobjloader names the material by the rest of the line.
                current = w.size() > 1 ? std::string(w[1]) : std::string();
                for (size_t i = 2; i < w.size(); ++i) {
                    current += ' ';  // appended piecewise: GCC 12 warns falsely on " " + string (PR 105651)
                    current += w[i];
                }
                file.map_lines[current].clear();  // a repeated name: its last definition counts
            } else if (auto slot = map_slot(w[0])) {
                file.map_lines[current][static_cast<int>(*slot)] = {std::string(w[0]), line};
            }
        });
        size_t before = materials->size();
        std::istringstream stream(text.str());
        tinyobj::LoadMtl(material_map, materials, &stream, warn, err);
        for (size_t i = before; i < materials->size(); ++i) source_of_.push_back(files_.size());
        files_.push_back(std::move(file));
        return true;
    }

    // The MTL file material i (in tinyobjloader's list) came from.
    const MtlFile& source(size_t material) const { return files_.at(source_of_.at(material)); }

private:
    std::string base_dir_;
    std::vector<MtlFile> files_;
    std::vector<size_t> source_of_;  // per material: index into files_
};

// The map a material names in one slot, resolved against its MTL file's folder. Bad option values
// are errors at the statement's line; a missing image file is a warning and the map is dropped,
// so the material draws with its constant colour, as for a missing MTL file.
std::optional<TextureReference> texture_reference(const MtlFile& mtl, const tinyobj::material_t& m, MapSlot slot,
                                                  const std::string& texname, const tinyobj::texture_option_t& option,
                                                  std::vector<std::string>& warnings) {
    std::string name = texname;
    while (!name.empty() && (name.back() == ' ' || name.back() == '\t' || name.back() == '\r')) name.pop_back();
    std::string keyword = "map";
    int line = 0;
    if (auto it = mtl.map_lines.find(m.name); it != mtl.map_lines.end())
        if (auto at = it->second.find(static_cast<int>(slot)); at != it->second.end()) std::tie(keyword, line) = at->second;
    if (name.empty()) {
        // tinyobjloader reads -s, -o and -t as three numbers each, taking a file name in place of a
        // missing one: "map_Kd -s 2 2 wood.png" leaves no name.
        if (line > 0)
            warnings.push_back(mtl.path + ":" + std::to_string(line) + ": " + keyword + " of material '" + m.name +
                               "' names no texture file (-s, -o and -t take three numbers: u v w); ignored");
        return std::nullopt;
    }

    TextureReference ref;
    std::string looked_for;
    const std::optional<FoundAsset> found = find_asset(fs::path(mtl.path).parent_path(), name, &looked_for);
    ref.path = found ? found->path.string() : looked_for;
    ref.scale = {option.scale[0], option.scale[1]};
    ref.offset = {option.origin_offset[0], option.origin_offset[1]};
    ref.clamp = option.clamp;
    ref.bump_multiplier = option.bump_multiplier;
    ref.channel = option.imfchan;
    ref.sphere = option.type == tinyobj::TEXTURE_TYPE_SPHERE;
    ref.source = mtl.path;
    ref.line = line;
    auto where = [&] { return keyword + " of material '" + m.name + "'"; };
    if (!std::isfinite(ref.scale.x) || !std::isfinite(ref.scale.y) || !std::isfinite(ref.offset.x) || !std::isfinite(ref.offset.y))
        throw InputError(mtl.path, line, where() + ": -s and -o must be finite");
    if (!std::isfinite(ref.bump_multiplier)) throw InputError(mtl.path, line, where() + ": -bm must be finite");
    if (std::string_view("rgbmlz").find(ref.channel) == std::string_view::npos)
        throw InputError(mtl.path, line, where() + ": -imfchan must be one of r, g, b, m, l, z");

    if (!found) {
        warnings.push_back(mtl.path + ":" + std::to_string(line) + ": " + where() + ": texture file '" + name +
                           "' not found (looked for " + ref.path + "); the material is drawn without it");
        return std::nullopt;
    }
    if (!found->note.empty()) warnings.push_back(mtl.path + ":" + std::to_string(line) + ": " + where() + ": " + found->note);
    return ref;
}

MaterialMaps convert_maps(const MtlFile& mtl, const tinyobj::material_t& m, std::vector<std::string>& warnings) {
    MaterialMaps maps;
    auto read = [&](MapSlot slot, const std::string& texname, const tinyobj::texture_option_t& option) {
        return texture_reference(mtl, m, slot, texname, option, warnings);
    };
    maps.ambient = read(MapSlot::Ambient, m.ambient_texname, m.ambient_texopt);
    maps.diffuse = read(MapSlot::Diffuse, m.diffuse_texname, m.diffuse_texopt);
    maps.specular = read(MapSlot::Specular, m.specular_texname, m.specular_texopt);
    maps.shininess = read(MapSlot::Shininess, m.specular_highlight_texname, m.specular_highlight_texopt);
    maps.emission = read(MapSlot::Emission, m.emissive_texname, m.emissive_texopt);
    maps.opacity = read(MapSlot::Opacity, m.alpha_texname, m.alpha_texopt);
    maps.bump = read(MapSlot::Bump, m.bump_texname, m.bump_texopt);
    maps.displacement = read(MapSlot::Displacement, m.displacement_texname, m.displacement_texopt);
    maps.normal = read(MapSlot::Normal, m.normal_texname, m.normal_texopt);
    maps.reflection = read(MapSlot::Reflection, m.reflection_texname, m.reflection_texopt);
    return maps;
}

Material convert_material(const std::string& path, const tinyobj::material_t& m) {
    Material out;
    out.name = m.name;
    out.ambient = {m.ambient[0], m.ambient[1], m.ambient[2]};
    out.diffuse = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
    out.specular = {m.specular[0], m.specular[1], m.specular[2]};
    out.shininess = m.shininess;
    out.emission = {m.emission[0], m.emission[1], m.emission[2]};
    out.opacity = m.dissolve;
    auto bad_colour = [](const Color& c) { return !is_finite(c) || c.x < 0 || c.y < 0 || c.z < 0; };
    auto complain = [&](const char* what) {
        throw InputError(path, 0, "material '" + m.name + "': " + what);
    };
    if (bad_colour(out.ambient)) complain("Ka must be finite and >= 0");
    if (bad_colour(out.diffuse)) complain("Kd must be finite and >= 0");
    if (bad_colour(out.specular)) complain("Ks must be finite and >= 0");
    if (bad_colour(out.emission)) complain("Ke must be finite and >= 0");
    if (!std::isfinite(out.shininess) || out.shininess < 0) complain("Ns must be finite and >= 0");
    if (!std::isfinite(out.opacity)) complain("d must be finite");
    out.opacity = std::clamp(out.opacity, 0.0f, 1.0f);
    // illum 3, "reflection on": the MTL spec adds Ks times the reflected intensity I_r to the
    // colour, the rasterizer's reflection_mode "add" with reflectivity Ks (shading/lighting.h).
    if (m.illum == 3) {
        out.reflectivity = out.specular;
        out.reflection_mode = ReflectionMode::Add;
    }
    return out;
}

// The line of the OBJ text's vertex `index` (0-based, in the order of its v lines), 0 if none.
int line_of_vertex(const std::string& text, size_t index) {
    std::istringstream lines(text);
    int number = 0;
    size_t seen = 0;
    for (std::string line; std::getline(lines, line);) {
        ++number;
        const size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos || line.compare(start, 2, "v ") != 0) continue;
        if (seen++ == index) return number;
    }
    return 0;
}

}  // namespace

namespace {

// A model's warnings (tinyobjloader's, one per line: those it tolerates, a missing MTL file or an
// unknown usemtl name, leave the faces with the default material; the caller may show them) and
// its materials with their maps, as both OBJ paths make them.
ObjModel model_with_materials(const std::string& path, const std::string& warn,
                              const std::vector<tinyobj::material_t>& materials, const RecordingMaterialReader& reader) {
    ObjModel model;
    std::istringstream warnings(warn);
    for (std::string line; std::getline(warnings, line);) {
        line = first_message(line);
        if (!line.empty()) model.warnings.push_back(line);
    }
    for (size_t i = 0; i < materials.size(); ++i) {
        model.materials.push_back(convert_material(path, materials[i]));
        model.materials.back().maps = convert_maps(reader.source(i), materials[i], model.warnings);
        bind_mtl_maps(model.materials.back(), model.warnings);
    }
    return model;
}

// A face's material: its MTL material id, or (for -1 or an id out of range) the default material,
// added to the model's list the first time a face needs it.
uint32_t face_material(ObjModel& model, int id, std::optional<uint32_t>& default_id) {
    if (id >= 0 && static_cast<size_t>(id) < model.materials.size()) return static_cast<uint32_t>(id);
    if (!default_id) {
        default_id = static_cast<uint32_t>(model.materials.size());
        model.materials.push_back(default_material());
    }
    return *default_id;
}

}  // namespace

ObjModel load_obj_in_full(const std::string& path) {
    const std::string text = read_whole_file(path);
    check_obj_text(path, text);

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::istringstream stream(text);
    // MTL files are looked up next to the OBJ, whatever the working directory.
    std::string base_dir = fs::path(path).parent_path().string();
    RecordingMaterialReader material_reader(base_dir);
    bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream, &material_reader,
                               /*triangulate=*/true, /*default_vcols_fallback=*/false);
    if (!ok || !err.empty()) {
        std::string message = err.empty() ? std::string("cannot parse OBJ file") : err;
        throw InputError(path, line_in_message(message), first_message(message));
    }

    ObjModel model = model_with_materials(path, warn, materials, material_reader);

    // The file's normals are used only when every corner names one and all are usable.
    bool use_normals = !attrib.normals.empty();
    size_t corners = 0;
    for (const auto& shape : shapes) {
        corners += shape.mesh.indices.size();
        for (const auto& index : shape.mesh.indices)
            if (index.normal_index < 0) use_normals = false;
    }
    if (corners == 0) throw InputError(path, 0, "the OBJ file has no faces");
    if (use_normals) {
        for (size_t i = 0; i + 2 < attrib.normals.size(); i += 3) {
            Vec3 n{attrib.normals[i], attrib.normals[i + 1], attrib.normals[i + 2]};
            // Scaled to a largest component of 1 first, so a long vn (1e30) does not overflow its length.
            const float largest = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
            if (largest > 0)
                for (int c = 0; c < 3; ++c) attrib.normals[i + size_t(c)] /= largest;
            if (!(largest > 0)) use_normals = false;  // a zero vn: recompute all rather than shade black
        }
    }

    // Vertex colours, the common `v x y z r g b` extension: tinyobjloader keeps them only when
    // every v has them (default_vcols_fallback off). Linear RGB, finite and >= 0.
    const bool use_colors = !attrib.colors.empty() && attrib.colors.size() == attrib.vertices.size();
    if (use_colors)
        for (size_t i = 0; i + 2 < attrib.colors.size(); i += 3) {
            const Color c{attrib.colors[i], attrib.colors[i + 1], attrib.colors[i + 2]};
            if (!is_finite(c) || c.x < 0 || c.y < 0 || c.z < 0 || std::max({c.x, c.y, c.z}) > 1e6f)
                throw InputError(path, line_of_vertex(text, i / 3),
                                 "the colour of vertex " + std::to_string(i / 3 + 1) + " must be finite, >= 0 and <= 1e6");
        }

    // Texcoords are kept when any corner names a vt; triangles with a corner that does not are
    // marked untextured (Mesh::textured_triangles), their vt-less vertices at (0, 0).
    bool use_texcoords = false;
    for (const auto& shape : shapes)
        for (const auto& index : shape.mesh.indices)
            if (index.texcoord_index >= 0) use_texcoords = true;

    Mesh& mesh = model.mesh;
    // One mesh vertex per distinct (position, texcoord, normal) triple the faces use.
    struct CornerKey {
        int v, vt, vn;
        bool operator==(const CornerKey&) const = default;
    };
    struct CornerHash {
        size_t operator()(const CornerKey& k) const {
            uint64_t h = static_cast<uint32_t>(k.v) * 0x9E3779B97F4A7C15ull;
            h ^= (static_cast<uint64_t>(static_cast<uint32_t>(k.vt)) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
            h ^= (static_cast<uint64_t>(static_cast<uint32_t>(k.vn)) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2));
            return static_cast<size_t>(h);
        }
    };
    std::unordered_map<CornerKey, uint32_t, CornerHash> vertex_of;
    auto vertex = [&](const tinyobj::index_t& index) {
        CornerKey key{index.vertex_index, use_texcoords ? index.texcoord_index : -1, use_normals ? index.normal_index : -1};
        auto [it, inserted] = vertex_of.try_emplace(key, static_cast<uint32_t>(mesh.positions.size()));
        if (inserted) {
            size_t p = 3 * static_cast<size_t>(index.vertex_index);
            mesh.positions.push_back({attrib.vertices[p], attrib.vertices[p + 1], attrib.vertices[p + 2]});
            if (use_normals) {
                size_t n = 3 * static_cast<size_t>(index.normal_index);
                mesh.normals.push_back(normalize({attrib.normals[n], attrib.normals[n + 1], attrib.normals[n + 2]}));
            }
            if (use_texcoords) {
                // OBJ's v points up the image, as Mesh's does: taken as they are.
                Vec2 uv{};
                if (key.vt >= 0) {
                    size_t t = 2 * static_cast<size_t>(key.vt);
                    uv = {attrib.texcoords[t], attrib.texcoords[t + 1]};
                }
                mesh.texcoords.push_back(uv);
            }
            if (use_colors) mesh.colors.push_back({attrib.colors[p], attrib.colors[p + 1], attrib.colors[p + 2]});
        }
        return it->second;
    };
    std::vector<uint8_t> textured;  // per triangle: every corner has a vt

    std::optional<uint32_t> default_id;  // added to the list only when some face lacks a material
    for (const auto& shape : shapes) {
        size_t offset = 0;
        for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            size_t n = shape.mesh.num_face_vertices[f];
            int id = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
            const uint32_t material = face_material(model, id, default_id);
            // Triangulation already made triangles; a fan covers anything it left as a polygon.
            for (size_t k = 1; k + 1 < n; ++k) {
                const tinyobj::index_t corners[3] = {shape.mesh.indices[offset], shape.mesh.indices[offset + k],
                                                     shape.mesh.indices[offset + k + 1]};
                for (const auto& corner : corners) mesh.indices.push_back(vertex(corner));
                mesh.material_ids.push_back(material);
                textured.push_back(corners[0].texcoord_index >= 0 && corners[1].texcoord_index >= 0 &&
                                   corners[2].texcoord_index >= 0);
            }
            offset += n;
        }
    }
    if (mesh.indices.empty()) throw InputError(path, 0, "the OBJ file has no faces");
    if (use_texcoords && std::find(textured.begin(), textured.end(), uint8_t{0}) != textured.end())
        mesh.textured_triangles = std::move(textured);
    model.normals_from_file = use_normals;
    return model;
}

namespace {

// The file names of an mtllib statement as tinyobjloader's SplitString cuts them: at spaces, a
// backslash taking the next character as it is; the last name is kept even when empty.
std::vector<std::string> mtllib_names(const std::string& text) {
    std::vector<std::string> names;
    std::string name;
    bool escaping = false;
    for (char c : text) {
        if (escaping) {
            escaping = false;
        } else if (c == '\\') {
            escaping = true;
            continue;
        } else if (c == ' ') {
            if (!name.empty()) names.push_back(name);
            name.clear();
            continue;
        }
        name += c;
    }
    names.push_back(name);
    return names;
}

// The model of geometry read by read_obj_geometry: the materials and mesh load_obj_in_full makes
// of the same file, to the bit. Nothing where an MTL file has an error (the full path reports it).
std::optional<ObjModel> model_of_geometry(const std::string& path, ObjGeometry&& geometry) {
    // The material statements as tinyobjloader's LoadObj meets them: mtllib reads the first of
    // its files that opens (unless one was read before), usemtl looks the name up in the
    // materials read so far; each is followed by the material of the faces after it (-1: none).
    std::vector<tinyobj::material_t> materials;
    std::map<std::string, int> material_map;
    std::set<std::string> material_files;
    std::string warn, err;
    RecordingMaterialReader material_reader(fs::path(path).parent_path().string());
    std::vector<int> material_after(geometry.material_statements.size());
    int material = -1;
    for (size_t i = 0; i < geometry.material_statements.size(); ++i) {
        const ObjMaterialStatement& statement = geometry.material_statements[i];
        if (statement.is_library) {
            bool found = false;
            for (const std::string& name : mtllib_names(statement.text)) {
                if (material_files.count(name) > 0) {
                    found = true;
                    continue;
                }
                std::string mtl_warn, mtl_err;
                const bool ok = material_reader(name, &materials, &material_map, &mtl_warn, &mtl_err);
                warn += mtl_warn;
                err += mtl_err;
                if (ok) {
                    found = true;
                    material_files.insert(name);
                    break;
                }
            }
            if (!found) warn += "Failed to load material file(s). Use default material.\n";
        } else {
            auto it = material_map.find(statement.text);
            if (it == material_map.end()) warn += "material [ '" + statement.text + "' ] not found in .mtl\n";
            material = it != material_map.end() ? it->second : -1;
        }
        material_after[i] = material;
    }
    if (!err.empty()) return std::nullopt;

    ObjModel model = model_with_materials(path, warn, materials, material_reader);

    // As load_obj_in_full: the file's normals when every corner names one and none is zero,
    // texcoords when any corner names one, colours when every v has them (the reader refused
    // colours out of range, which the full path reports).
    std::atomic<bool> every_vn = !geometry.normals.empty() && geometry.every_corner_has_vn;
    const bool use_texcoords = geometry.some_corner_has_vt;
    ObjArray<float>& normals = geometry.normals;
    if (every_vn) {  // (on all threads: this runs over every vn)
        parallel::parallel_for(tbb::blocked_range<size_t>(0, normals.size() / 3, 1 << 14),
                               [&](const tbb::blocked_range<size_t>& r) {
                                   for (size_t i = 3 * r.begin(); i != 3 * r.end(); i += 3) {
                                       // Scaled to a largest component of 1 first, so a long vn (1e30) does not
                                       // overflow its length.
                                       const float largest =
                                           std::max({std::abs(normals[i]), std::abs(normals[i + 1]), std::abs(normals[i + 2])});
                                       if (largest > 0)
                                           for (int c = 0; c < 3; ++c) normals[i + size_t(c)] /= largest;
                                       else  // a zero vn: recompute all rather than shade black
                                           every_vn.store(false, std::memory_order_relaxed);
                                   }
                               });
    }
    const bool use_normals = every_vn;
    const bool use_colors = !geometry.colors.empty() && geometry.colors.size() == geometry.positions.size();

    // One mesh vertex per distinct (v, vt, vn) the faces use, numbered in the order the
    // triangles' corners first name them. The vertices of one v are chained, so a lookup compares
    // the few (usually one) that share its position.
    constexpr uint32_t kNone = UINT32_MAX;
    std::vector<uint32_t> first_of_position(geometry.vertex_count(), kNone);
    std::vector<uint32_t> next_of_position;  // per mesh vertex: the next one with its v
    std::vector<ObjCorner> source;           // per mesh vertex: the (v, vt, vn) it is
    source.reserve(geometry.vertex_count());
    next_of_position.reserve(geometry.vertex_count());
    // (Inlined: this runs for every corner, on one thread.)
    auto vertex = [&](ObjCorner corner) __attribute__((always_inline)) {
        if (!use_texcoords) corner.vt = -1;
        if (!use_normals) corner.vn = -1;
        uint32_t* link = &first_of_position[size_t(corner.v)];
        for (; *link != kNone; link = &next_of_position[*link]) {
            const ObjCorner& known = source[*link];
            if (known.vt == corner.vt && known.vn == corner.vn) return *link;
        }
        const uint32_t id = static_cast<uint32_t>(source.size());
        *link = id;  // before the push_backs, which may move next_of_position
        source.push_back(corner);
        next_of_position.push_back(kNone);
        return id;
    };

    Mesh& mesh = model.mesh;
    const size_t triangles = geometry.triangle_count();
    mesh.indices.resize(3 * triangles);
    mesh.material_ids.resize(triangles);
    std::vector<uint8_t> textured(use_texcoords ? triangles : 0);  // per triangle: every corner has a vt
    bool all_textured = true;
    std::optional<uint32_t> default_id;  // added to the list only when some face lacks a material
    size_t next_statement = 0;
    uint32_t material_id = 0;
    size_t t = 0;  // the next triangle
    const ObjCorner* corners = geometry.corners.data();
    const float* positions = geometry.positions.data();
    for (size_t face = 0; face < geometry.face_sizes.size(); ++face) {
        // The material changes only at a statement (none before the first).
        if (face == 0 ||
            (next_statement < material_after.size() && geometry.material_statements[next_statement].faces_before <= face)) {
            while (next_statement < material_after.size() &&
                   geometry.material_statements[next_statement].faces_before <= face)
                material = material_after[next_statement++];
            if (next_statement == 0) material = -1;
            material_id = face_material(model, material, default_id);
        }
        // tinyobjloader's triangulation: a quad along its shorter diagonal.
        auto triangle = [&](const ObjCorner& a, const ObjCorner& b, const ObjCorner& c) __attribute__((always_inline)) {
            uint32_t* out = &mesh.indices[3 * t];
            out[0] = vertex(a);
            out[1] = vertex(b);
            out[2] = vertex(c);
            mesh.material_ids[t] = material_id;
            if (use_texcoords) {
                const bool has = a.vt >= 0 && b.vt >= 0 && c.vt >= 0;
                textured[t] = has;
                all_textured = all_textured && has;
            }
            ++t;
        };
        const ObjCorner* f = corners;
        if (geometry.face_sizes[face] == 3) {
            triangle(f[0], f[1], f[2]);
        } else if (quad_splits_along_02(positions + 3 * f[0].v, positions + 3 * f[1].v, positions + 3 * f[2].v,
                                        positions + 3 * f[3].v)) {
            triangle(f[0], f[1], f[2]);
            triangle(f[0], f[2], f[3]);
        } else {
            triangle(f[0], f[1], f[3]);
            triangle(f[1], f[2], f[3]);
        }
        corners += geometry.face_sizes[face];
    }
    // The corners' memory back before the vertices take theirs.
    geometry.corners = {};
    geometry.face_sizes = {};
    first_of_position = {};
    next_of_position = {};

    mesh.positions.resize(source.size());
    if (use_normals) mesh.normals.resize(source.size());
    if (use_texcoords) mesh.texcoords.resize(source.size());
    if (use_colors) mesh.colors.resize(source.size());
    const float* colors = geometry.colors.data();
    const float* texcoords = geometry.texcoords.data();
    // Each vertex on its own: on all threads.
    parallel::parallel_for(tbb::blocked_range<size_t>(0, source.size(), 1 << 14), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const ObjCorner& s = source[i];
            const size_t p = 3 * size_t(s.v);
            mesh.positions[i] = {positions[p], positions[p + 1], positions[p + 2]};
            if (use_normals) {
                const size_t n = 3 * size_t(s.vn);
                mesh.normals[i] = normalize({normals[n], normals[n + 1], normals[n + 2]});
            }
            // OBJ's v points up the image, as Mesh's does: taken as they are.
            if (use_texcoords)
                mesh.texcoords[i] = s.vt >= 0 ? Vec2{texcoords[2 * size_t(s.vt)], texcoords[2 * size_t(s.vt) + 1]} : Vec2{};
            if (use_colors) mesh.colors[i] = {colors[p], colors[p + 1], colors[p + 2]};
        }
    });
    if (use_texcoords && !all_textured) mesh.textured_triangles = std::move(textured);
    model.normals_from_file = use_normals;
    return model;
}

}  // namespace

ObjModel load_obj(const std::string& path) {
    if (std::optional<ObjGeometry> geometry = read_obj_geometry(path))
        if (std::optional<ObjModel> model = model_of_geometry(path, std::move(*geometry))) return std::move(*model);
    return load_obj_in_full(path);
}

}  // namespace senca
