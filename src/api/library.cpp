// The library's public API (include/senca/senca.h) over senca's own code: a scene is a scene
// file's document (or a mesh or model file and the edits made to it), loaded by the scene
// loader each time it renders, so a scene built in code means exactly what the same scene file
// means and fails with the same messages; rendering goes through the renderer interface
// (render/renderer.h) as the command's does.
#include "senca/senca.h"

#include <cctype>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <sstream>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/image.h"
#include "core/image_file.h"
#include "core/text.h"
#include "core/tone_map.h"
#include "render/comparison.h"
#include "render/renderer.h"
#include "render/scene_overrides.h"
#include "scene/scene_check.h"
#include "scene/scene_fields.h"
#include "scene/scene_loader.h"
#include "scene/scene_writer.h"

namespace senca::api {

const char* version() { return SENCA_VERSION; }

struct Scene::Document {
    toml::table root;  // the scene file's document
    // Where errors point, and what relative file names are resolved against (its folder).
    std::string path = "<scene>";
    // A mesh or glTF model loaded by Scene::load, and the set() edits made to it since, applied
    // to it as loaded (scene/scene_fields.h), in order.
    std::optional<std::string> model;
    std::vector<std::pair<std::string, std::string>> edits;
    std::map<std::string, senca::Mesh, std::less<>> meshes;  // add_mesh's, by name
};

namespace {

void put(toml::table& table, std::string_view key, const Value& value);

void push(toml::array& array, const Value& value) {
    switch (value.kind()) {
        case Value::Kind::Number: array.push_back(value.number()); break;
        case Value::Kind::Integer: array.push_back(value.integer()); break;
        case Value::Kind::Boolean: array.push_back(value.boolean()); break;
        case Value::Kind::String: array.push_back(value.text()); break;
        case Value::Kind::Array: {
            toml::array inner;
            for (const Value& item : value.items()) push(inner, item);
            array.push_back(std::move(inner));
            break;
        }
        case Value::Kind::Table: {
            toml::table inner;
            for (const auto& [key, item] : value.table()) put(inner, key, item);
            array.push_back(std::move(inner));
            break;
        }
    }
}

// The value as the TOML node a scene file would hold.
void put(toml::table& table, std::string_view key, const Value& value) {
    switch (value.kind()) {
        case Value::Kind::Number: table.insert_or_assign(key, value.number()); break;
        case Value::Kind::Integer: table.insert_or_assign(key, value.integer()); break;
        case Value::Kind::Boolean: table.insert_or_assign(key, value.boolean()); break;
        case Value::Kind::String: table.insert_or_assign(key, value.text()); break;
        case Value::Kind::Array: {
            toml::array array;
            for (const Value& item : value.items()) push(array, item);
            table.insert_or_assign(key, std::move(array));
            break;
        }
        case Value::Kind::Table: {
            toml::table inner;
            for (const auto& [k, item] : value.table()) put(inner, k, item);
            table.insert_or_assign(key, std::move(inner));
            break;
        }
    }
}

// The value in TOML syntax ("0.5", "[1.0, 0.0, 0.0]", "\"blinn\""), as set_scene_value takes it.
std::string toml_text(const Value& value) {
    toml::table holder;
    put(holder, "v", value);
    std::ostringstream out;
    holder.get("v")->visit([&](const auto& node) { out << node; });
    return out.str();
}

// One step of a key path: `light[0]`, `material["red"]` or `camera`.
struct Step {
    std::string key;
    std::optional<size_t> index;
    std::optional<std::string> name;
    bool entry() const { return index || name; }
};

[[noreturn]] void bad_path(std::string_view path, const std::string& why) {
    throw InputError("set: '" + std::string(path) + "': " + why +
                     " (a key path such as camera.fov_y, light[0].diffuse or material[\"red\"].shininess)");
}

std::vector<Step> parse_path(std::string_view path) {
    std::vector<Step> steps;
    size_t at = 0;
    while (true) {
        Step step;
        while (at < path.size() && path[at] != '.' && path[at] != '[') step.key.push_back(path[at++]);
        if (step.key.empty()) bad_path(path, "an empty key");
        if (at < path.size() && path[at] == '[') {
            const size_t close = path.find(']', at);
            if (close == std::string_view::npos) bad_path(path, "a '[' without its ']'");
            std::string_view inside = path.substr(at + 1, close - at - 1);
            if (inside.size() >= 2 && inside.front() == '"' && inside.back() == '"') {
                step.name = std::string(inside.substr(1, inside.size() - 2));
            } else {
                size_t index = 0;
                auto [end, error] = std::from_chars(inside.data(), inside.data() + inside.size(), index);
                if (error != std::errc() || end != inside.data() + inside.size() || inside.empty())
                    bad_path(path, "'[" + std::string(inside) + "]' is neither an index nor a \"name\"");
                step.index = index;
            }
            at = close + 1;
        }
        steps.push_back(std::move(step));
        if (at == path.size()) break;
        if (path[at] != '.') bad_path(path, "expected '.' after ']'");
        ++at;
    }
    return steps;
}

// The [[kind]] entry a step names, by index or by its `name` key.
toml::table& entry_of(toml::table& table, const Step& step, std::string_view path) {
    toml::array* entries = table[step.key].as_array();
    const size_t count = entries ? entries->size() : 0;
    if (step.index) {
        if (*step.index >= count)
            bad_path(path, "the scene has " + std::to_string(count) + " [[" + step.key + "]] entr" + (count == 1 ? "y" : "ies"));
        toml::table* entry = entries->get(*step.index)->as_table();
        if (!entry) bad_path(path, "[[" + step.key + "]] entry " + std::to_string(*step.index) + " is not a table");
        return *entry;
    }
    for (size_t i = 0; i < count; ++i)
        if (toml::table* entry = entries->get(i)->as_table())
            if (auto name = (*entry)["name"].value<std::string>(); name && *name == *step.name) return *entry;
    bad_path(path, "no [[" + step.key + "]] is named \"" + *step.name + "\"");
}

// Sets the path's key in the document, making the tables on the way where they are missing.
void set_in_document(toml::table& root, std::string_view path, const Value& value) {
    const std::vector<Step> steps = parse_path(path);
    toml::table* table = &root;
    for (size_t i = 0; i + 1 < steps.size(); ++i) {
        const Step& step = steps[i];
        if (step.entry()) {
            table = &entry_of(*table, step, path);
            continue;
        }
        toml::node* node = table->get(step.key);
        if (!node) node = &table->insert_or_assign(step.key, toml::table{}).first->second;
        table = node->as_table();
        if (!table) bad_path(path, "'" + step.key + "' holds a value, not a table");
    }
    const Step& last = steps.back();
    if (!last.entry()) {
        put(*table, last.key, value);
        return;
    }
    if (value.kind() != Value::Kind::Table) bad_path(path, "a [[" + last.key + "]] entry is set to a table");
    toml::table& entry = entry_of(*table, last, path);
    entry = toml::table{};
    for (const auto& [key, item] : value.table()) put(entry, key, item);
}

senca::Mesh mesh_of(const std::string& name, MeshData data) {
    const std::string where = "add_mesh \"" + name + "\"";
    if (data.positions.size() % 3) throw InputError(where + ": positions hold 3 numbers a vertex, not " + std::to_string(data.positions.size()));
    const size_t vertices = data.positions.size() / 3;
    if (data.indices.empty() || data.indices.size() % 3)
        throw InputError(where + ": indices hold 3 vertex indices a triangle (at least one), not " + std::to_string(data.indices.size()));
    if (!data.normals.empty() && data.normals.size() != data.positions.size())
        throw InputError(where + ": " + std::to_string(data.normals.size() / 3) + " normals for " + std::to_string(vertices) +
                         " vertices (one per vertex, or none)");
    if (!data.texcoords.empty() && data.texcoords.size() != 2 * vertices)
        throw InputError(where + ": " + std::to_string(data.texcoords.size() / 2) + " texture coordinates for " +
                         std::to_string(vertices) + " vertices (one per vertex, or none)");
    if (!data.colors.empty() && data.colors.size() != data.positions.size())
        throw InputError(where + ": " + std::to_string(data.colors.size() / 3) + " colours for " + std::to_string(vertices) +
                         " vertices (one per vertex, or none)");
    senca::Mesh mesh;
    for (size_t i = 0; i < data.colors.size() / 3; ++i) {
        const Vec3 c{data.colors[3 * i], data.colors[3 * i + 1], data.colors[3 * i + 2]};
        if (!is_finite(c) || c.x < 0 || c.y < 0 || c.z < 0 || std::max({c.x, c.y, c.z}) > 1e6f)
            throw InputError(where + ": the colour of vertex " + std::to_string(i) + " must be finite, >= 0 and <= 1e6");
        mesh.colors.push_back(c);
    }
    for (size_t i = 0; i < vertices; ++i) mesh.positions.push_back({data.positions[3 * i], data.positions[3 * i + 1], data.positions[3 * i + 2]});
    for (size_t i = 0; i < data.normals.size() / 3; ++i)
        mesh.normals.push_back(normalize(Vec3{data.normals[3 * i], data.normals[3 * i + 1], data.normals[3 * i + 2]}));
    for (size_t i = 0; i < data.texcoords.size() / 2; ++i) mesh.texcoords.push_back({data.texcoords[2 * i], data.texcoords[2 * i + 1]});
    for (size_t i = 0; i < data.indices.size(); ++i)
        if (data.indices[i] >= vertices)
            throw InputError(where + ": index " + std::to_string(i) + " is " + std::to_string(data.indices[i]) + ", past its " +
                             std::to_string(vertices) + " vertices");
    mesh.indices = std::move(data.indices);
    for (size_t i = 0; i < vertices; ++i) {
        if (!is_finite(mesh.positions[i])) throw InputError(where + ": vertex " + std::to_string(i) + " is not finite");
        if (mesh.has_normals() && !is_finite(mesh.normals[i]))
            throw InputError(where + ": the normal of vertex " + std::to_string(i) + " is not a direction");
    }
    return mesh;
}

// The scene as it renders: loaded as a scene file is, or the model as `senca render MODEL`
// loads it with the edits made since.
senca::Scene build(const Scene::Document& document, LoadOptions options) {
    if (document.model) {
        senca::Scene scene = load_scene(*document.model, options);
        for (const auto& [path, text] : document.edits) set_scene_value(scene, path, text);
        return scene;
    }
    options.meshes = &document.meshes;
    return load_scene_document(document.root, document.path, options);
}

Image public_image(senca::Image&& image) {
    Image out{image.width, image.height, {}};
    out.pixels.resize(image.pixels.size() * 3);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) out.pixels[3 * i + size_t(c)] = image.pixels[i][c];
    return out;
}

// An image's pixels must be 3 values a pixel: InputError naming `what` otherwise.
void check_pixels(const char* what, int width, int height, size_t values) {
    if (width <= 0 || height <= 0 || values != size_t(width) * size_t(height) * 3)
        throw InputError(std::string(what) + ": " + std::to_string(values) + " values for " + std::to_string(width) + " x " +
                         std::to_string(height) + " pixels (3 a pixel)");
}

senca::Image internal_image(const Image& image) {
    check_pixels("image", image.width, image.height, image.pixels.size());
    senca::Image out(image.width, image.height);
    for (size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] = {image.pixels[3 * i], image.pixels[3 * i + 1], image.pixels[3 * i + 2]};
    return out;
}

OutputEncoding transfer_of(const std::string& name) {
    if (name == "srgb") return OutputEncoding::Srgb;
    if (name == "linear") return OutputEncoding::Linear;
    throw InputError("encoding: expected \"srgb\" or \"linear\", got '" + name + "'");
}

ToneMapping tone_mapping_of(const Encoding& encoding) {
    SceneOverrides checked;
    checked.exposure = encoding.exposure;
    checked.tone_map = parse_tone_map(encoding.tone_map);
    senca::Scene holder;
    apply_overrides(holder, checked);  // the command's range check of --exposure
    return holder.output.tone_mapping;
}

// The command's overrides of the settings, with its messages.
SceneOverrides overrides_of(const RenderSettings& settings) {
    SceneOverrides o;
    if (settings.width || settings.height) {
        if (!settings.width || !settings.height) throw InputError("--size: give both the width and the height");
        parse_size(std::to_string(*settings.width) + "x" + std::to_string(*settings.height), o);
    }
    if (settings.shading) o.method = parse_shading_method(*settings.shading);
    if (settings.specular) o.specular = parse_specular_model(*settings.specular);
    o.samples = settings.samples;
    return o;
}

RendererSettings renderer_settings_of(const RenderSettings& settings) {
    if (settings.spp < 1 || settings.spp > (1 << 20)) throw InputError("--spp: must be in [1, 1048576], not " + std::to_string(settings.spp));
    if (settings.max_depth < 0 || settings.max_depth > 1024)
        throw InputError("--max-depth: must be in [0, 1024], not " + std::to_string(settings.max_depth));
    if (settings.filter != "box" && settings.filter != "gaussian")
        throw InputError("--filter: expected box or gaussian, got '" + settings.filter + "'");
    if (settings.threads < 0 || settings.threads > 1024) throw InputError("--threads: must be in [0, 1024], not " + std::to_string(settings.threads));
    return senca::renderer_settings(settings.spp, settings.max_depth, settings.seed, settings.filter == "gaussian", settings.gpu);
}

// The scene with the settings applied, as `senca render` has it before it renders.
senca::Scene prepared(const Scene::Document& document, const RenderSettings& settings, bool passes) {
    const SceneOverrides overrides = overrides_of(settings);
    LoadOptions load = load_options(overrides);
    load.passes = passes;
    senca::Scene scene = build(document, load);
    apply_overrides(scene, overrides);
    check_output_memory(scene, passes);
    return scene;
}

}  // namespace

struct Access {
    static const Scene::Document& document(const Scene& scene) { return *scene.document_; }
};

Scene::Scene() : document_(std::make_unique<Document>()) {}
Scene::Scene(std::unique_ptr<Document> document) : document_(std::move(document)) {}
Scene::Scene(const Scene& other) : document_(std::make_unique<Document>(*other.document_)) {}
Scene& Scene::operator=(const Scene& other) {
    if (this != &other) document_ = std::make_unique<Document>(*other.document_);
    return *this;
}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

Scene Scene::load(const std::string& path) {
    auto document = std::make_unique<Document>();
    document->path = path;
    const std::string ext = [&] {
        std::string e = std::filesystem::path(path).extension().string();
        for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
        return e;
    }();
    if (ext == ".toml") {
        document->root = parse_scene_file(path);
    } else {
        document->model = path;
    }
    Scene scene(std::move(document));
    scene.summary();  // every error now, as `senca render` would give it
    return scene;
}

Scene Scene::parse(std::string_view toml_text, const std::string& folder, const std::string& name) {
    auto document = std::make_unique<Document>();
    document->path = (std::filesystem::path(folder) / name).string();
    document->root = parse_scene_text(toml_text, document->path);
    Scene scene(std::move(document));
    scene.summary();
    return scene;
}

void Scene::set(std::string_view path, const Value& value) {
    if (document_->model) {
        if (value.kind() == Value::Kind::Table)
            throw InputError("set: '" + std::string(path) + "': " + *document_->model +
                             " is a model; set its keys one at a time (e.g. camera.fov_y)");
        // Checked now on the model as loaded, then kept for every render.
        senca::Scene scene = build(*document_, {});
        set_scene_value(scene, path, toml_text(value));
        document_->edits.emplace_back(path, toml_text(value));
        return;
    }
    set_in_document(document_->root, path, value);
}

size_t Scene::add(std::string_view kind, const Table& table) {
    if (kind != "light" && kind != "material" && kind != "object")
        throw InputError("add: '" + std::string(kind) + "' is not light, material or object");
    if (document_->model)
        throw InputError("add: " + *document_->model + " is a model, which takes no [[" + std::string(kind) +
                         "]]; make a scene of it instead (an [[object]] with mesh = its path)");
    toml::node* existing = document_->root.get(kind);
    if (existing && !existing->is_array_of_tables() && !(existing->is_array() && existing->as_array()->empty()))
        throw InputError("add: '" + std::string(kind) + "' is set to a value in this scene, not a list of [[" +
                         std::string(kind) + "]] tables");
    toml::array* entries =
        existing ? existing->as_array() : document_->root.insert_or_assign(kind, toml::array{}).first->second.as_array();
    toml::table entry;
    for (const auto& [key, item] : table) put(entry, key, item);
    entries->push_back(std::move(entry));
    return entries->size() - 1;
}

void Scene::add_mesh(const std::string& name, MeshData mesh) {
    if (name.empty()) throw InputError("add_mesh: a mesh needs a name");
    document_->meshes.insert_or_assign(name, mesh_of(name, std::move(mesh)));
}

std::string Scene::toml() const {
    if (document_->model) return scene_toml(build(*document_, {}), document_->path).toml;
    std::ostringstream out;
    out << document_->root << "\n";
    return out.str();
}

Scene::Summary Scene::summary() const {
    const senca::Scene scene = build(*document_, {});
    return {scene.output.width,  scene.output.height,         scene.lights.size(), scene.materials.size(),
            scene.mesh.triangle_count(), scene.mesh.vertex_count(), scene.warnings};
}

RenderResult render(const Scene& scene_in, const RenderSettings& settings) {
    const auto start = std::chrono::steady_clock::now();
    const RendererSettings renderer_settings = renderer_settings_of(settings);
    senca::Scene scene = prepared(Access::document(scene_in), settings, settings.passes);
    std::unique_ptr<Renderer> renderer = make_renderer(settings.backend, scene, renderer_settings);
    if (settings.passes && !renderer->draws_passes())
        throw InputError("--passes: the lighting-term images come from --backend raster or gl");
    RenderOptions options;
    options.threads = settings.threads;
    options.passes = settings.passes;
    RenderOutput frame = renderer->render(options);
    RenderResult result;
    result.color = public_image(std::move(frame.color));
    if (settings.passes) {
        result.passes["ambient"] = public_image(std::move(frame.ambient));
        result.passes["diffuse"] = public_image(std::move(frame.diffuse));
        result.passes["specular"] = public_image(std::move(frame.specular));
        result.passes["emission"] = public_image(std::move(frame.emission));
        result.passes["reflection"] = public_image(std::move(frame.reflection));
        result.passes["background"] = public_image(std::move(frame.background));
    }
    result.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
}

Image compare(const Scene& scene_in, const std::vector<std::string>& backends, const RenderSettings& settings) {
    const RendererSettings renderer_settings = renderer_settings_of(settings);
    senca::Scene scene = prepared(Access::document(scene_in), settings, false);
    RenderOptions options;
    options.threads = settings.threads;
    std::vector<ComparisonPanel> panels = comparison_panels(
        scene, backends, renderer_settings,
        [&](Renderer& renderer, const std::string&, RenderOutput& frame) { renderer.render(options, frame); });
    for (ComparisonPanel& panel : panels) panel.image = apply_tone_mapping(panel.image, scene.output.tone_mapping);
    return public_image(side_by_side(std::move(panels)));
}

void draw_label(Image& image, int x, int y, const std::string& text, float pixel_height, float red, float green, float blue) {
    if (!(pixel_height > 0 && pixel_height <= 4096)) throw InputError("draw_label: a pixel height in (0, 4096], not " + std::to_string(pixel_height));
    senca::Image pixels = internal_image(image);
    senca::draw_label(pixels, x, y, text, pixel_height, {red, green, blue});
    image = public_image(std::move(pixels));
}

Encoding output_encoding(const Scene& scene_in) {
    const senca::Scene scene = build(Access::document(scene_in), {});
    return {scene.output.encoding == OutputEncoding::Srgb ? "srgb" : "linear", scene.output.tone_mapping.exposure,
            std::string(tone_map_name(scene.output.tone_mapping.op))};
}

Image8 encode(const Image& image, const Encoding& encoding) {
    const OutputEncoding transfer = transfer_of(encoding.transfer);
    const senca::Image mapped = apply_tone_mapping(internal_image(image), tone_mapping_of(encoding));
    Image8 out{image.width, image.height, {}};
    out.pixels.resize(mapped.pixels.size() * 3);
    for (size_t i = 0; i < mapped.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) out.pixels[3 * i + size_t(c)] = encode_8bit(mapped.pixels[i][c], transfer);
    return out;
}

std::vector<uint8_t> png_bytes(const Image8& image) {
    check_pixels("png_bytes", image.width, image.height, image.pixels.size());
    return png_file_bytes(image.width, image.height, image.pixels);
}

void write_image(const std::string& path, const Image& image, const Encoding& encoding) {
    const ImageFormat format = check_output_path(path);
    const OutputEncoding transfer = transfer_of(encoding.transfer);
    senca::Image pixels = internal_image(image);
    if (!is_linear_format(format)) pixels = apply_tone_mapping(pixels, tone_mapping_of(encoding));
    senca::write_image(path, pixels, transfer);
}

void write_image(const std::string& path, const Image& image, const Scene& scene) {
    write_image(path, image, output_encoding(scene));
}

Image read_image(const std::string& path) { return public_image(senca::read_image(path, OutputEncoding::Srgb)); }

}  // namespace senca::api
