// senca as a library: load or build a scene, render it with any backend into an image in
// memory, and write or compare images. The same scene files, names and one-line messages as
// the `senca` command (README.md, docs/scene-format.md); nothing of senca's internals is in
// this header.
//
//   #include <senca/senca.h>
//
//   senca::api::Scene scene = senca::api::Scene::load("scenes/demo.toml");
//   scene.set("shading.method", "gouraud");                 // the scene file's names
//   senca::api::RenderResult result = senca::api::render(scene, {.backend = "raster", .width = 320, .height = 240});
//   senca::api::write_image("demo.png", result.color, scene);  // tone mapped and encoded as the file says
//
// A scene built in code is a scene file's document: sections set by name, [[light]],
// [[material]] and [[object]] entries added as tables, meshes given as arrays:
//
//   senca::api::Scene scene;
//   scene.set("camera", senca::api::Table{{"position", {0, 1, 4}}, {"look_at", {0, 0, 0}}});
//   scene.add("light", senca::api::Table{{"type", "point"}, {"position", {2, 3, 2}}});
//   scene.add("material", senca::api::Table{{"name", "red"}, {"diffuse", {0.8, 0.1, 0.1}}});
//   scene.add("object", senca::api::Table{{"mesh", "teapot"}, {"material", "red"}});
//
// The API is in namespace senca::api (senca's own code is in senca). Errors are exceptions:
// senca::InputError for bad input (a file, a key, a value; its what() is the command's message,
// "FILE:LINE: what is wrong"), senca::RenderError for a render that could not finish; both are
// senca::Error.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "senca/error.h"
#include "senca/version.h"

namespace senca::api {

// The version, "MAJOR.MINOR.PATCH" (SENCA_VERSION in senca/version.h at compile time).
SENCA_API const char* version();

// The errors are senca's own (senca/error.h): InputError (what(), file(), line(), message()),
// RenderError, both Error.
using senca::Error;
using senca::InputError;
using senca::RenderError;

// A value as a scene file writes it: a number, a boolean, a string, an array or a table.
// {0.8, 0.1, 0.1} is an array of numbers (a colour, a position).
class Value;
using Table = std::vector<std::pair<std::string, Value>>;

class Value {
public:
    enum class Kind { Number, Integer, Boolean, String, Array, Table };
    Value(double number) : kind_(Kind::Number), number_(number) {}
    Value(float number) : kind_(Kind::Number), number_(number) {}
    Value(int integer) : kind_(Kind::Integer), integer_(integer) {}
    Value(int64_t integer) : kind_(Kind::Integer), integer_(integer) {}
    Value(bool boolean) : kind_(Kind::Boolean), boolean_(boolean) {}
    Value(const char* text) : kind_(Kind::String), text_(text) {}
    Value(std::string text) : kind_(Kind::String), text_(std::move(text)) {}
    Value(std::string_view text) : kind_(Kind::String), text_(text) {}
    Value(std::initializer_list<double> numbers) : kind_(Kind::Array) {
        for (double n : numbers) items_.emplace_back(n);
    }
    Value(std::vector<Value> items) : kind_(Kind::Array), items_(std::move(items)) {}
    Value(Table table) : kind_(Kind::Table), table_(std::move(table)) {}

    Kind kind() const { return kind_; }
    double number() const { return kind_ == Kind::Integer ? double(integer_) : number_; }
    int64_t integer() const { return integer_; }
    bool boolean() const { return boolean_; }
    const std::string& text() const { return text_; }
    const std::vector<Value>& items() const { return items_; }
    const Table& table() const { return table_; }

private:
    Kind kind_;
    double number_ = 0;
    int64_t integer_ = 0;
    bool boolean_ = false;
    std::string text_;
    std::vector<Value> items_;
    Table table_;
};

// A triangle mesh in object space, for Scene::add_mesh. Vertex i has position positions[3i..3i+2],
// and, where given, normal normals[3i..], texture coordinate texcoords[2i..] (OBJ's
// convention: (0, 0) the image's bottom-left corner) and linear RGB colour colors[3i..] (which
// multiplies the object's diffuse and ambient colours, as a mesh file's vertex colours do;
// finite and >= 0); triangle t is indices[3t..3t+2], counter-clockwise seen from its front.
// Without normals they are computed as for a mesh file (the object's `normals` and `crease` keys).
struct MeshData {
    std::vector<float> positions;
    std::vector<float> normals;
    std::vector<float> texcoords;
    std::vector<uint32_t> indices;
    std::vector<float> colors;  // last, so that {positions, normals, texcoords, indices} still builds one
};

class SENCA_API Scene {
public:
    // An empty scene document: no lights, no objects; the camera framed on the objects.
    Scene();
    // A scene file (.toml), a mesh (.obj, .ply, .stl, .dae, .fbx, .3ds, .off and every other
    // format assimp reads) or a glTF model (.gltf, .glb), as `senca render FILE` takes it.
    static Scene load(const std::string& path);
    // A scene file's text; relative file names in it are resolved against `folder`, and its
    // errors name `name`.
    static Scene parse(std::string_view toml_text, const std::string& folder = ".", const std::string& name = "<scene>");

    Scene(const Scene&);
    Scene& operator=(const Scene&);
    Scene(Scene&&) noexcept;
    Scene& operator=(Scene&&) noexcept;
    ~Scene();

    // Sets a section or one key of it by the scene file's names: "camera" (a table), "camera.fov_y",
    // "shading.method", "light[0].diffuse", "material[1].shininess", "material[\"red\"].diffuse" (by
    // name), "object[2].translate". On a mesh or glTF model loaded by Scene::load, keys of its
    // sections (e.g. "light[0].diffuse", "camera.fov_y") as `senca view` edits them.
    void set(std::string_view path, const Value& value);
    // Appends a [[light]], [[material]] or [[object]] table; returns its index among its kind.
    size_t add(std::string_view kind, const Table& table);
    // Gives a mesh a name that `[[object]] mesh = NAME` takes (before primitives and files).
    void add_mesh(const std::string& name, MeshData mesh);
    // The scene file's text (TOML) of a scene document; meshes given in memory appear by name.
    std::string toml() const;

    // The scene as it renders, each as senca checks it (an InputError for anything wrong):
    // counts, the image size.
    struct Summary {
        int width, height;
        size_t lights, materials, triangles, vertices;
        std::vector<std::string> warnings;  // things the loaders let pass, e.g. a missing texture
    };
    Summary summary() const;

    struct Document;  // the implementation's

private:
    explicit Scene(std::unique_ptr<Document> document);
    std::unique_ptr<Document> document_;
    friend struct Access;
};

// Linear RGB radiance, row-major, row 0 at the top: pixel (x, y) is pixels[3 (y width + x) ..].
struct Image {
    int width = 0, height = 0;
    std::vector<float> pixels;
};

// 8-bit code values, 3 per pixel in the same order.
struct Image8 {
    int width = 0, height = 0;
    std::vector<uint8_t> pixels;
};

// What a render is asked for beside the scene; unset fields keep the scene's values.
struct RenderSettings {
    std::string backend = "raster";    // "raster", "trace" or "gl"
    std::optional<std::string> shading;   // "flat", "gouraud", "phong"
    std::optional<std::string> specular;  // "phong", "blinn"
    std::optional<int> width, height;  // the image size (a framed camera is framed again)
    std::optional<int> samples;        // supersamples per pixel of raster and gl: 1, 4 or 16
    int spp = 64;                      // trace: samples per pixel
    int max_depth = 8;                 // trace: most bounces of a path
    uint32_t seed = 0;                 // trace: the random numbers' seed
    std::string filter = "box";        // trace: pixel filter, "box" or "gaussian"
    int threads = 0;                   // 0: one per core
    bool passes = false;               // also the lighting terms (raster and gl)
    int gpu = -1;                      // gl: the EGL device (-1: the first that works)
};

struct RenderResult {
    Image color;  // linear, fogged, the background where nothing was drawn
    // With passes: "ambient", "diffuse", "specular", "emission", "reflection", "background", which add
    // up to color where fog and the classic clamp are off (README, "Passes").
    std::map<std::string, Image> passes;
    double milliseconds = 0;  // the render's wall time
};

SENCA_API RenderResult render(const Scene& scene, const RenderSettings& settings = {});

// The comparison sheet of `senca compare`: with no backends the three surface rendering methods
// (flat, Gouraud, Phong) by the rasterizer, else one panel per backend; each panel labelled, and
// tone mapped as the scene's output says (the sheet is ready to encode). The settings' backend
// and shading are not used.
SENCA_API Image compare(const Scene& scene, const std::vector<std::string>& backends = {}, const RenderSettings& settings = {});

// Writes text into the image with its top-left corner at (x, y), letters `pixel_height` tall, in
// the colour (linear RGB): how compare labels its panels, for figures of one's own.
SENCA_API void draw_label(Image& image, int x, int y, const std::string& text, float pixel_height,
                float red = 1, float green = 1, float blue = 1);

// Tone mapping and encoding as an 8-bit file shows an image: "srgb" or "linear" code values, after
// exposure (stops) and a tone map ("clamp", "reinhard", "reinhard-white", "aces", "filmic").
struct Encoding {
    std::string transfer = "srgb";
    float exposure = 0;
    std::string tone_map = "clamp";
};
SENCA_API Image8 encode(const Image& image, const Encoding& encoding = {});
// The scene's [output] encoding, exposure and tone map.
SENCA_API Encoding output_encoding(const Scene& scene);

// A PNG file's bytes of an encoded image (the Python module shows a picture in a notebook so).
SENCA_API std::vector<uint8_t> png_bytes(const Image8& image);

// Writes .png, .ppm (8-bit, encoded), .exr or .hdr (linear) by the extension.
SENCA_API void write_image(const std::string& path, const Image& image, const Encoding& encoding = {});
SENCA_API void write_image(const std::string& path, const Image& image, const Scene& scene);
// Reads .png, .jpg, .tga, .bmp (decoded from sRGB), .ppm, .hdr or .exr as linear RGB.
SENCA_API Image read_image(const std::string& path);

}  // namespace senca::api
