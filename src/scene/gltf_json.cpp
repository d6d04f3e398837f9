#include "scene/gltf_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"

namespace senca {

namespace {

using json = nlohmann::json;

// What a property must be.
enum class Kind { Object, Array, String, Number, Index, Bool };

std::string kind_text(Kind k) {
    switch (k) {
        case Kind::Object: return "an object";
        case Kind::Array: return "an array";
        case Kind::String: return "a string";
        case Kind::Number: return "a number";
        case Kind::Index: return "an integer >= 0";
        case Kind::Bool: return "true or false";
    }
    return "";
}

std::string type_text(const json& v) {
    switch (v.type()) {
        case json::value_t::object: return "an object";
        case json::value_t::array: return "an array";
        case json::value_t::string: return "a string";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::null: return "null";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned: return "the integer " + v.dump();
        case json::value_t::number_float: return "the number " + v.dump();
        default: return "something else";
    }
}

bool is_kind(const json& v, Kind k) {
    switch (k) {
        case Kind::Object: return v.is_object();
        case Kind::Array: return v.is_array();
        case Kind::String: return v.is_string();
        case Kind::Number: return v.is_number();
        case Kind::Index: return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
        case Kind::Bool: return v.is_boolean();
    }
    return false;
}

// Whether senca reads a property: a wrong one it reads is an error, one it does without a warning.
enum class Use { Read, Ignored };

class Checker {
public:
    Checker(const std::string& path) : path_(path) {}
    std::vector<std::string> warnings;

    void root(const json& doc) {
        if (!doc.is_object()) fail("", "the glTF JSON must be an object, not " + type_text(doc));
        object(doc, "", "asset", Use::Ignored, [&](const json& a, const std::string& p) {
            value(a, p, "version", Kind::String, Use::Ignored);
            for (const char* key : {"generator", "copyright", "minVersion"}) value(a, p, key, Kind::String, Use::Ignored);
        });
        value(doc, "", "scene", Kind::Index, Use::Read);
        strings(doc, "", "extensionsUsed", Use::Ignored);
        strings(doc, "", "extensionsRequired", Use::Read);
        objects(doc, "", "scenes", Use::Read, [&](const json& s, const std::string& p) {
            named(s, p);
            indices(s, p, "nodes", Use::Read);
        });
        objects(doc, "", "nodes", Use::Read, [&](const json& n, const std::string& p) {
            named(n, p);
            for (const char* key : {"camera", "mesh", "skin"}) value(n, p, key, Kind::Index, key == std::string("skin") ? Use::Ignored : Use::Read);
            indices(n, p, "children", Use::Read);
            numbers(n, p, "matrix", 16, Use::Read);
            numbers(n, p, "rotation", 4, Use::Read);
            numbers(n, p, "scale", 3, Use::Read);
            numbers(n, p, "translation", 3, Use::Read);
            numbers(n, p, "weights", 0, Use::Ignored);
        });
        objects(doc, "", "meshes", Use::Read, [&](const json& m, const std::string& p) {
            named(m, p);
            numbers(m, p, "weights", 0, Use::Ignored);
            required(m, p, "primitives");
            objects(m, p, "primitives", Use::Read, [&](const json& prim, const std::string& pp) {
                required(prim, pp, "attributes");
                object(prim, pp, "attributes", Use::Read, [&](const json& a, const std::string& ap) {
                    for (auto it = a.begin(); it != a.end(); ++it) value(a, ap, it.key().c_str(), Kind::Index, Use::Read);
                });
                value(prim, pp, "indices", Kind::Index, Use::Read);
                value(prim, pp, "material", Kind::Index, Use::Read);
                value(prim, pp, "mode", Kind::Index, Use::Read);
                if (const json* mode = member(prim, "mode"); mode && is_kind(*mode, Kind::Index) && mode->get<uint64_t>() > 6)
                    fail(pp + ".mode", "expected a primitive mode 0..6, not " + mode->dump());
                kind(prim, pp, "targets", Kind::Array, Use::Ignored);
                extensions(prim, pp);
            });
            extensions(m, p);
        });
        objects(doc, "", "accessors", Use::Read, [&](const json& a, const std::string& p) {
            named(a, p);
            value(a, p, "bufferView", Kind::Index, Use::Read);
            value(a, p, "byteOffset", Kind::Index, Use::Read);
            required(a, p, "componentType");
            value(a, p, "componentType", Kind::Index, Use::Read);
            value(a, p, "normalized", Kind::Bool, Use::Read);
            required(a, p, "count");
            value(a, p, "count", Kind::Index, Use::Read);
            required(a, p, "type");
            value(a, p, "type", Kind::String, Use::Read);
            numbers(a, p, "max", 0, Use::Ignored);
            numbers(a, p, "min", 0, Use::Ignored);
            kind(a, p, "sparse", Kind::Object, Use::Read);
        });
        objects(doc, "", "bufferViews", Use::Read, [&](const json& v, const std::string& p) {
            named(v, p);
            required(v, p, "buffer");
            for (const char* key : {"buffer", "byteOffset", "byteLength", "byteStride"}) value(v, p, key, Kind::Index, Use::Read);
            required(v, p, "byteLength");
            value(v, p, "target", Kind::Index, Use::Ignored);
        });
        objects(doc, "", "buffers", Use::Read, [&](const json& b, const std::string& p) {
            named(b, p);
            value(b, p, "uri", Kind::String, Use::Read);
            required(b, p, "byteLength");
            value(b, p, "byteLength", Kind::Index, Use::Read);
        });
        objects(doc, "", "materials", Use::Read, [&](const json& m, const std::string& p) {
            named(m, p);
            object(m, p, "pbrMetallicRoughness", Use::Read, [&](const json& pbr, const std::string& pp) {
                numbers(pbr, pp, "baseColorFactor", 4, Use::Read);
                value(pbr, pp, "metallicFactor", Kind::Number, Use::Read);
                value(pbr, pp, "roughnessFactor", Kind::Number, Use::Read);
                texture_info(pbr, pp, "baseColorTexture", nullptr);
                texture_info(pbr, pp, "metallicRoughnessTexture", nullptr);
                extensions(pbr, pp);
            });
            texture_info(m, p, "normalTexture", "scale");
            texture_info(m, p, "occlusionTexture", "strength");
            texture_info(m, p, "emissiveTexture", nullptr);
            numbers(m, p, "emissiveFactor", 3, Use::Read);
            value(m, p, "alphaMode", Kind::String, Use::Read);
            if (const json* mode = member(m, "alphaMode"); mode && mode->is_string() && *mode != "OPAQUE" &&
                                                           *mode != "MASK" && *mode != "BLEND")
                fail(p + ".alphaMode", "expected \"OPAQUE\", \"MASK\" or \"BLEND\", not " + mode->dump());
            value(m, p, "alphaCutoff", Kind::Number, Use::Read);
            value(m, p, "doubleSided", Kind::Bool, Use::Read);
            extensions(m, p);
        });
        objects(doc, "", "textures", Use::Read, [&](const json& t, const std::string& p) {
            named(t, p);
            value(t, p, "sampler", Kind::Index, Use::Read);
            value(t, p, "source", Kind::Index, Use::Read);
            extensions(t, p);
        });
        objects(doc, "", "images", Use::Read, [&](const json& i, const std::string& p) {
            named(i, p);
            value(i, p, "uri", Kind::String, Use::Read);
            value(i, p, "bufferView", Kind::Index, Use::Read);
            value(i, p, "mimeType", Kind::String, Use::Ignored);
        });
        objects(doc, "", "samplers", Use::Read, [&](const json& s, const std::string& p) {
            named(s, p);
            value(s, p, "wrapS", Kind::Index, Use::Read);
            value(s, p, "wrapT", Kind::Index, Use::Read);
            value(s, p, "magFilter", Kind::Index, Use::Ignored);
            value(s, p, "minFilter", Kind::Index, Use::Ignored);
        });
        objects(doc, "", "cameras", Use::Read, [&](const json& c, const std::string& p) {
            named(c, p);
            value(c, p, "type", Kind::String, Use::Read);
            for (const char* projection : {"perspective", "orthographic"})
                object(c, p, projection, Use::Read, [&](const json& q, const std::string& qp) {
                    for (const char* key : {"aspectRatio", "yfov", "zfar", "znear", "xmag", "ymag"})
                        value(q, qp, key, Kind::Number, Use::Read);
                });
        });
        kind(doc, "", "skins", Kind::Array, Use::Ignored);
        kind(doc, "", "animations", Kind::Array, Use::Ignored);
        extensions(doc, "");
    }

private:
    [[noreturn]] void fail(const std::string& where, const std::string& message) const {
        throw InputError(path_, 0, (where.empty() ? std::string() : where + ": ") + message);
    }
    void complain(const std::string& where, const std::string& message, Use use) {
        if (use == Use::Read) fail(where, message);
        warnings.push_back(where + ": " + message + " (ignored)");
    }
    static std::string join(const std::string& parent, const std::string& key) {
        return parent.empty() ? key : parent + "." + key;
    }
    static const json* member(const json& obj, const char* key) {
        auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }

    // The value of `key`, when present, is of kind k.
    bool value(const json& obj, const std::string& parent, const char* key, Kind k, Use use) {
        const json* v = member(obj, key);
        if (!v) return false;
        if (is_kind(*v, k)) return true;
        complain(join(parent, key), "expected " + kind_text(k) + ", not " + type_text(*v), use);
        return false;
    }
    void kind(const json& obj, const std::string& parent, const char* key, Kind k, Use use) { value(obj, parent, key, k, use); }
    void required(const json& obj, const std::string& parent, const char* key) {
        if (!member(obj, key)) fail(join(parent, key), "missing (the specification requires it)");
    }
    void named(const json& obj, const std::string& p) {
        value(obj, p, "name", Kind::String, Use::Ignored);
    }

    // An object under `key`, checked by f.
    void object(const json& obj, const std::string& parent, const char* key, Use use,
                const std::function<void(const json&, const std::string&)>& f) {
        if (value(obj, parent, key, Kind::Object, use)) f(*member(obj, key), join(parent, key));
    }
    // An array of objects under `key`, each checked by f with its path "key[i]".
    void objects(const json& obj, const std::string& parent, const char* key, Use use,
                 const std::function<void(const json&, const std::string&)>& f) {
        if (!value(obj, parent, key, Kind::Array, use)) return;
        const json& array = *member(obj, key);
        for (size_t i = 0; i < array.size(); ++i) {
            const std::string p = join(parent, key) + "[" + std::to_string(i) + "]";
            if (!array[i].is_object()) {
                complain(p, "expected an object, not " + type_text(array[i]), use);
                continue;
            }
            f(array[i], p);
        }
    }
    // An array of `length` numbers (any length when 0).
    void numbers(const json& obj, const std::string& parent, const char* key, size_t length, Use use) {
        elements(obj, parent, key, Kind::Number, length, use);
    }
    void indices(const json& obj, const std::string& parent, const char* key, Use use) {
        elements(obj, parent, key, Kind::Index, 0, use);
    }
    void strings(const json& obj, const std::string& parent, const char* key, Use use) {
        elements(obj, parent, key, Kind::String, 0, use);
    }
    void elements(const json& obj, const std::string& parent, const char* key, Kind k, size_t length, Use use) {
        if (!value(obj, parent, key, Kind::Array, use)) return;
        const json& array = *member(obj, key);
        const std::string p = join(parent, key);
        if (length > 0 && array.size() != length)
            return complain(p, "expected " + std::to_string(length) + " numbers, not " + std::to_string(array.size()), use);
        for (size_t i = 0; i < array.size(); ++i)
            if (!is_kind(array[i], k))
                return complain(p + "[" + std::to_string(i) + "]", "expected " + kind_text(k) + ", not " + type_text(array[i]), use);
    }

    // A textureInfo (glTF 2.0 section 5.22): a required index, texCoord, the extra number of a
    // normal (scale) or occlusion (strength) texture, and KHR_texture_transform.
    void texture_info(const json& obj, const std::string& parent, const char* key, const char* extra) {
        object(obj, parent, key, Use::Read, [&](const json& t, const std::string& p) {
            required(t, p, "index");
            value(t, p, "index", Kind::Index, Use::Read);
            value(t, p, "texCoord", Kind::Index, Use::Read);
            if (extra) value(t, p, extra, Kind::Number, Use::Read);
            extensions(t, p);
        });
    }

    // `extensions`: an object whose values are objects; those senca reads are checked further.
    void extensions(const json& obj, const std::string& parent) {
        if (!value(obj, parent, "extensions", Kind::Object, Use::Read)) return;
        const json& all = *member(obj, "extensions");
        const std::string p = join(parent, "extensions");
        for (auto it = all.begin(); it != all.end(); ++it) {
            const std::string& name = it.key();
            const bool read = name == "KHR_texture_transform" || name == "KHR_lights_punctual" ||
                              name == "KHR_materials_emissive_strength";
            const std::string ep = p + "." + name;
            if (!it->is_object()) {
                complain(ep, "expected an object, not " + type_text(*it), read ? Use::Read : Use::Ignored);
                continue;
            }
            const json& e = *it;
            if (name == "KHR_texture_transform") {
                numbers(e, ep, "offset", 2, Use::Read);
                numbers(e, ep, "scale", 2, Use::Read);
                value(e, ep, "rotation", Kind::Number, Use::Read);
                value(e, ep, "texCoord", Kind::Index, Use::Read);
            } else if (name == "KHR_materials_emissive_strength") {
                value(e, ep, "emissiveStrength", Kind::Number, Use::Read);
            } else if (name == "KHR_lights_punctual") {
                value(e, ep, "light", Kind::Index, Use::Read);  // on a node
                objects(e, ep, "lights", Use::Read, [&](const json& l, const std::string& lp) {  // at the root
                    named(l, lp);
                    value(l, lp, "type", Kind::String, Use::Read);
                    numbers(l, lp, "color", 3, Use::Read);
                    value(l, lp, "intensity", Kind::Number, Use::Read);
                    value(l, lp, "range", Kind::Number, Use::Read);
                    object(l, lp, "spot", Use::Read, [&](const json& s, const std::string& sp) {
                        value(s, sp, "innerConeAngle", Kind::Number, Use::Read);
                        value(s, sp, "outerConeAngle", Kind::Number, Use::Read);
                    });
                });
            }
        }
    }

    const std::string& path_;
};

}  // namespace

std::vector<std::string> check_gltf_json(const std::string& path, const std::string& json_text) {
    const json doc = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return {};  // not JSON: tinygltf says where
    Checker checker(path);
    checker.root(doc);
    return checker.warnings;
}

std::string glb_json_chunk(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char header[20];
    if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return {};
    auto u32 = [&](int at) {
        uint32_t v;
        std::memcpy(&v, header + at, 4);
        return v;  // little-endian, as glTF and every machine senca builds on
    };
    if (std::memcmp(header, "glTF", 4) != 0 || u32(16) != 0x4E4F534Au) return {};  // magic, chunk type "JSON"
    const uint32_t length = u32(12);
    if (length > u32(8)) return {};  // longer than the whole file says it is
    // ... or than the file is (its header may claim 4 GiB): nothing is allocated for bytes that are not there.
    std::error_code ec;
    const uintmax_t file_size = std::filesystem::file_size(path, ec);
    if (ec || uintmax_t(length) > file_size - std::min<uintmax_t>(file_size, sizeof header)) return {};
    std::string text(length, '\0');
    if (!in.read(text.data(), std::streamsize(length))) return {};
    return text;
}

}  // namespace senca
