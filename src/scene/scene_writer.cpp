#include "scene/scene_writer.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <toml++/toml.h>

#include "core/error.h"
#include "scene/scene_fields.h"
#include "scene/toml_text.h"

namespace senca {

namespace {

namespace fs = std::filesystem;

bool bare_key(std::string_view key) {
    return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
}

std::string toml_quoted(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            case '\r': out += "\\r"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buffer[8];
                    std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
                    out += buffer;
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

std::string key_text(std::string_view key) { return bare_key(key) ? std::string(key) : toml_quoted(key); }

std::string double_text(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buffer[32];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    std::string s(buffer, end);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

// A table's entries in the order the file wrote them (toml++ keeps them sorted by name).
std::vector<std::pair<std::string, const toml::node*>> in_file_order(const toml::table& table) {
    std::vector<std::pair<std::string, const toml::node*>> entries;
    for (const auto& [key, node] : table) entries.emplace_back(std::string(key.str()), &node);
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
        const auto& pa = a.second->source().begin;
        const auto& pb = b.second->source().begin;
        return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    return entries;
}

// target as the scene file in folder names it: relative, unless that climbs to the root (the two
// share no folder but "/"), then absolute.
std::string file_name_from(const fs::path& target, const fs::path& folder) {
    const fs::path relative = target.lexically_relative(folder);
    if (relative.empty()) return target.string();
    size_t climbs = 0, depth = 0;
    for (const fs::path& part : relative)
        if (part == "..") ++climbs;
    for (const fs::path& part : folder.relative_path()) depth += !part.empty();
    return climbs >= depth && depth > 0 ? target.string() : relative.generic_string();
}

// Where a relative file name the source names is found from the destination's folder.
class PathRebase {
public:
    PathRebase(const std::string& source, const std::string& destination) {
        std::error_code ec;
        from_ = fs::absolute(fs::path(source).parent_path(), ec).lexically_normal();
        to_ = fs::absolute(fs::path(destination).parent_path(), ec).lexically_normal();
    }
    // The name for the new file; names that are not files (primitives, absolute paths) stay.
    std::string operator()(const std::string& name) const {
        const fs::path p(name);
        if (p.is_absolute() || from_ == to_) return name;
        std::error_code ec;
        const fs::path target = (from_ / p).lexically_normal();
        if (!fs::exists(target, ec)) return name;
        return file_name_from(target, to_);
    }

private:
    fs::path from_, to_;
};

// The keys whose strings name files: [[object]] mesh, an image node's file, [environment]
// image and cube.
bool names_a_file(std::string_view key) { return key == "mesh" || key == "file" || key == "image" || key == "cube"; }

std::string value_text(const toml::node& node, std::string_view key, const PathRebase& rebase) {
    if (auto s = node.as_string()) return toml_quoted(names_a_file(key) ? rebase(s->get()) : s->get());
    if (auto i = node.as_integer()) return std::to_string(i->get());
    if (auto d = node.as_floating_point()) return double_text(d->get());
    if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
    if (auto a = node.as_array()) {
        std::string out = "[";
        for (size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + value_text(*a->get(k), key, rebase);
        return out + "]";
    }
    if (auto t = node.as_table()) {
        std::string out = "{";
        bool first = true;
        for (const auto& [k, v] : in_file_order(*t)) {
            out += (first ? " " : ", ") + key_text(k) + " = " + value_text(*v, k, rebase);
            first = false;
        }
        return out + (first ? "}" : " }");
    }
    // Dates and times: no key of a scene file takes one, so the loader refused them already.
    throw InputError("'" + std::string(key) + "': a date or time has no place in a scene file");
}

template <typename Owner>
void write_fields(std::ostringstream& out, const std::vector<Field<Owner>>& fields, const Owner& owner) {
    for (const Field<Owner>& f : fields)
        if (f.applies(owner) && !f.omitted(owner)) out << f.key << " = " << field_text(f.get(owner)) << "\n";
}

std::string read_source(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot read the scene file again to save it");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

SceneText scene_toml(const Scene& scene, const std::string& destination, const toml::table* document) {
    const std::string& source = scene.source;
    const bool from_toml = fs::path(source).extension() == ".toml";
    toml::table doc;
    if (document) {
        doc = *document;
    } else if (from_toml) {
        try {
            doc = toml::parse(read_source(source), std::string_view(source));
        } catch (const toml::parse_error& e) {
            throw InputError(source, int(e.source().begin.line), "TOML syntax error: " + std::string(e.description()));
        }
    }
    const PathRebase rebase(source, destination);
    SceneText result;
    std::ostringstream out;
    out << "# " << fs::path(destination).filename().string() << ": " << fs::path(source).filename().string()
        << " with its edits, saved by senca (docs/scene-format.md).\n\n";

    out << "[output]\n";
    write_fields(out, output_fields(), scene.output);
    out << "\n[camera]\n";
    write_fields(out, camera_fields(), scene.camera);
    out << "\n[shading]\n";
    write_fields(out, shading_fields(), scene.shading);
    out << "\n[fog]\n";
    write_fields(out, fog_fields(), scene.fog);
    out << "\n[shadows]\n";
    write_fields(out, shadow_fields(), scene.shadows);
    if (scene.environment) {
        out << "\n[environment]\n";
        if (const toml::table* env = doc["environment"].as_table())
            for (std::string_view key : {"image", "cube"})
                if (const toml::node* n = env->get(key)) out << key << " = " << value_text(*n, key, rebase) << "\n";
        write_fields(out, environment_fields(), *scene.environment);
    }
    for (const Light& light : scene.lights) {
        out << "\n[[light]]\n";
        write_fields(out, light_fields(), light);
    }

    // The file's [[material]] tables by name: what the Scene keeps is written from it, the rest as the file has it.
    std::map<std::string, const toml::table*> file_materials;
    if (const toml::array* materials = doc["material"].as_array())
        for (const toml::node& m : *materials)
            if (const toml::table* t = m.as_table())
                if (auto name = (*t)["name"].value<std::string>()) file_materials[*name] = t;
    for (const Material& material : scene.materials) {
        auto it = file_materials.find(material.name);
        if (it == file_materials.end()) {
            result.unwritten_materials.push_back(material.name);
            continue;
        }
        out << "\n[[material]]\nname = " << toml_quoted(material.name) << "\n";
        write_fields(out, material_fields(), material);
        for (const auto& [key, node] : in_file_order(*it->second)) {
            if (key == "name") continue;
            const Field<Material>* field = find_field(material_fields(), key);
            if (field && field->applies(material)) continue;  // written from the Scene above
            if (field && !node->is_table()) continue;        // a constant that no longer applies
            out << key_text(key) << " = " << value_text(*node, key, rebase) << "\n";
        }
    }

    if (from_toml) {
        if (const toml::array* objects = doc["object"].as_array())
            for (const toml::node& o : *objects) {
                out << "\n[[object]]\n";
                if (const toml::table* t = o.as_table())
                    for (const auto& [key, node] : in_file_order(*t))
                        out << key_text(key) << " = " << value_text(*node, key, rebase) << "\n";
            }
    } else {
        // A mesh or glTF input: the whole file as one object, with its own materials.
        std::error_code ec;
        const fs::path target = fs::absolute(source, ec).lexically_normal();
        const fs::path folder = fs::absolute(fs::path(destination).parent_path(), ec).lexically_normal();
        out << "\n[[object]]\nmesh = " << toml_quoted(file_name_from(target, folder)) << "\n";
    }
    result.toml = out.str();
    return result;
}

SceneText write_scene_file(const Scene& scene, const std::string& destination, const toml::table* document) {
    if (fs::path(destination).extension() != ".toml")
        throw InputError(destination, 0, "a scene is saved as a .toml file");
    SceneText text = scene_toml(scene, destination, document);
    static std::atomic<int> counter{0};
    const std::string temporary = destination + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
    {
        std::ofstream file(temporary, std::ios::binary);
        file << text.toml;
        file.close();
        if (!file) {
            std::error_code ec;
            fs::remove(temporary, ec);
            throw RenderError(destination + ": cannot write file");
        }
    }
    std::error_code ec;
    fs::rename(temporary, destination, ec);
    if (ec) {
        fs::remove(temporary, ec);
        throw RenderError(destination + ": cannot write file: " + ec.message());
    }
    return text;
}

}  // namespace senca
