#include "scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "core/color.h"
#include "core/error.h"
#include "core/image_file.h"
#include "core/memory_budget.h"
#include "scene/gltf_json.h"
#include "scene/scene_check.h"
#include "scene/tangents.h"
#include "texture/node.h"

namespace senca {
namespace {

namespace fs = std::filesystem;

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;
// Bounds a malformed file cannot push past (a glTF of a billion triangles is a mistake here).
constexpr size_t kMaxElements = size_t(1) << 28;

std::string lowercase_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// The alpha channel of an image texture as a grey value, read through the same sampler and uv
// map as its colour (ImageNode's own evaluate gives RGB only): glTF's base colour alpha.
class ImageAlphaNode final : public TextureNode {
public:
    explicit ImageAlphaNode(std::shared_ptr<const ImageNode> image) : image_(std::move(image)) {}
    Color evaluate(const ShadingPoint& point) const override { return Color(evaluate_scalar(point)); }
    float evaluate_scalar(const ShadingPoint& point) const override {
        return image_->texture().sample(image_->transform().apply(point.lookup)).w;
    }

private:
    std::shared_ptr<const ImageNode> image_;
};

// Keeps encoded images as they are (decoded later, when a renderer binds the texture), so that
// loading a model does not decode images nobody draws. tinygltf calls this for every image with
// its encoded bytes, from a URI or a buffer view.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

class GltfReader {
public:
    GltfReader(const std::string& path, const tinygltf::Model& model, const GltfPose& pose)
        : path_(path), model_(model), pose_(pose) {}

    GltfModel read() {
        read_animations();
        for (const tinygltf::Material& m : model_.materials) out_.materials.push_back(material(m));
        const int scene_index = model_.defaultScene >= 0 ? model_.defaultScene : 0;
        if (model_.scenes.empty()) {
            // No scene: glTF allows a file of bare nodes; draw every root node.
            std::vector<bool> is_child(model_.nodes.size(), false);
            for (const tinygltf::Node& n : model_.nodes)
                for (int c : n.children)
                    if (c >= 0 && size_t(c) < is_child.size()) is_child[size_t(c)] = true;
            for (size_t i = 0; i < model_.nodes.size(); ++i)
                if (!is_child[i]) visit(int(i), Mat4::identity(), 0);
        } else {
            if (size_t(scene_index) >= model_.scenes.size()) fail("the default scene " + std::to_string(scene_index) + " does not exist");
            for (int root : model_.scenes[size_t(scene_index)].nodes) visit(root, Mat4::identity(), 0);
        }
        if (out_.mesh.triangle_count() == 0) fail("the default scene has no triangles to draw");
        if (needs_default_material_) {
            Material m;
            m.name = "gltf-default";
            m.bsdf = ScatteringModel::MetallicRoughness;
            m.diffuse = m.ambient = Color(1.0f);  // glTF's default material: white, metallic 1, roughness 1
            m.metallic = 1.0f;
            m.roughness = 1.0f;
            const uint32_t id = uint32_t(out_.materials.size());
            out_.materials.push_back(m);
            for (uint32_t& mid : out_.mesh.material_ids)
                if (mid == kDefaultMaterial) mid = id;
        }
        if (out_.mesh.has_texcoords()) compute_tangents(out_.mesh);
        return std::move(out_);
    }

private:
    static constexpr uint32_t kDefaultMaterial = 0xffffffffu;

    [[noreturn]] void fail(const std::string& message) const { throw InputError(path_, 0, message); }
    void warn(const std::string& message) {
        if (std::find(out_.warnings.begin(), out_.warnings.end(), message) == out_.warnings.end())
            out_.warnings.push_back(message);
    }

    // The file's animations, checked; the one posed (pose_.time) chosen and its channels kept by
    // node. A broken animation that is not played is only a warning.
    void read_animations() {
        for (size_t a = 0; a < model_.animations.size(); ++a) {
            try {
                out_.animations.push_back(animation(int(a)));
            } catch (const InputError& e) {
                if (pose_.time) throw;
                warn(e.message() + " (the animation is not played, so it is skipped)");
                out_.animations.push_back({});  // keeps the indices of the others
                out_.animations.back().name = "animation " + std::to_string(a);
            }
        }
        if (!pose_.time) return;
        if (!std::isfinite(*pose_.time)) fail("the animation time is not a finite number");
        if (out_.animations.empty()) fail("the file has no animations to play");
        int chosen = pose_.animation_index;
        if (!pose_.animation_name.empty()) {
            chosen = -1;
            for (size_t a = 0; a < out_.animations.size(); ++a)
                if (out_.animations[a].name == pose_.animation_name) chosen = int(a);
        }
        if (chosen < 0 || size_t(chosen) >= out_.animations.size()) {
            std::string names;
            for (const GltfAnimation& a : out_.animations) names += (names.empty() ? "'" : ", '") + a.name + "'";
            fail("no animation " + (pose_.animation_name.empty() ? std::to_string(chosen) : "'" + pose_.animation_name + "'") +
                 " (the file's animations: " + names + ")");
        }
        for (const GltfChannel& c : out_.animations[size_t(chosen)].channels) {
            const std::array<double, 4> v = sample_channel(c, *pose_.time);
            NodePose& p = posed_[c.node];
            if (c.path == GltfChannelPath::Translation) p.translation.assign(v.begin(), v.begin() + 3);
            if (c.path == GltfChannelPath::Rotation) p.rotation.assign(v.begin(), v.end());
            if (c.path == GltfChannelPath::Scale) p.scale.assign(v.begin(), v.begin() + 3);
        }
    }

    // animations[a]: its samplers' key times and values, its channels' target nodes and paths
    // (glTF 2.0 section 5.2-5.5).
    GltfAnimation animation(int a) {
        const tinygltf::Animation& g = model_.animations[size_t(a)];
        const std::string at = "animations[" + std::to_string(a) + "]";
        GltfAnimation out;
        out.name = g.name.empty() ? "animation " + std::to_string(a) : g.name;
        for (size_t ci = 0; ci < g.channels.size(); ++ci) {
            const tinygltf::AnimationChannel& channel = g.channels[ci];
            const std::string at_channel = at + ".channels[" + std::to_string(ci) + "]";
            GltfChannel c;
            if (channel.target_path == "translation") c.path = GltfChannelPath::Translation;
            else if (channel.target_path == "rotation") c.path = GltfChannelPath::Rotation;
            else if (channel.target_path == "scale") c.path = GltfChannelPath::Scale;
            else if (channel.target_path == "weights") {
                if (pose_.time) warn(at_channel + ": morph target weights are not animated by senca (the channel is skipped)");
                continue;
            } else {
                if (pose_.time) warn(at_channel + ": target path '" + channel.target_path + "' is not animated by senca (the channel is skipped)");
                continue;
            }
            if (channel.target_node < 0) continue;  // no node: an extension's target (glTF 2.0 5.5.1)
            if (size_t(channel.target_node) >= model_.nodes.size())
                fail(at_channel + ".target.node " + std::to_string(channel.target_node) + " does not exist");
            c.node = channel.target_node;
            if (channel.sampler < 0 || size_t(channel.sampler) >= g.samplers.size())
                fail(at_channel + ".sampler " + std::to_string(channel.sampler) + " does not exist");
            const tinygltf::AnimationSampler& sampler = g.samplers[size_t(channel.sampler)];
            const std::string at_sampler = at + ".samplers[" + std::to_string(channel.sampler) + "]";
            const std::string method = sampler.interpolation.empty() ? "LINEAR" : sampler.interpolation;
            if (method == "STEP") c.interpolation = GltfInterpolation::Step;
            else if (method == "LINEAR") c.interpolation = GltfInterpolation::Linear;
            else if (method == "CUBICSPLINE") c.interpolation = GltfInterpolation::CubicSpline;
            else fail(at_sampler + ".interpolation '" + method + "' is not STEP, LINEAR or CUBICSPLINE");
            const std::string input_what = at_sampler + ".input", output_what = at_sampler + ".output";
            const tinygltf::Accessor& input = accessor(sampler.input, input_what.c_str());
            if (input.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
                fail(input_what + ": accessor " + std::to_string(sampler.input) + " is not of floats (key times in seconds)");
            c.times = floats(sampler.input, 1, input_what.c_str());
            if (c.times.empty()) fail(input_what + ": the sampler has no keys");
            for (size_t k = 1; k < c.times.size(); ++k)
                if (!(c.times[k] > c.times[k - 1]))
                    fail(input_what + ": key times must increase strictly (key " + std::to_string(k) + " at " +
                         std::to_string(c.times[k]) + " s after " + std::to_string(c.times[k - 1]) + " s)");
            c.values = floats(sampler.output, c.width(), output_what.c_str());
            const size_t per_key = c.interpolation == GltfInterpolation::CubicSpline ? 3 : 1;
            const size_t expected = c.times.size() * per_key * size_t(c.width());
            if (c.values.size() != expected)
                fail(output_what + ": " + std::to_string(c.values.size() / size_t(c.width())) + " values for " +
                     std::to_string(c.times.size()) + " keys (" + method + " needs " + std::to_string(per_key) + " per key)");
            if (c.path == GltfChannelPath::Rotation)
                for (size_t k = 0; k < c.values.size(); k += 4) {
                    const double n = std::sqrt(double(c.values[k]) * c.values[k] + double(c.values[k + 1]) * c.values[k + 1] +
                                               double(c.values[k + 2]) * c.values[k + 2] + double(c.values[k + 3]) * c.values[k + 3]);
                    // A cubic spline's tangents are not unit quaternions; its values must be.
                    const bool tangent = per_key == 3 && (k / 4) % 3 != 1;
                    if (!tangent && !(n > 0)) fail(output_what + ": rotation " + std::to_string(k / 4) + " is not a quaternion (zero)");
                }
            if (model_.nodes[size_t(c.node)].matrix.size() == 16)
                fail(at_channel + ": node " + std::to_string(c.node) +
                     " is animated but has a 'matrix' (an animated node must give translation, rotation and scale; glTF 2.0 section 3.5.3)");
            out.channels.push_back(std::move(c));
        }
        return out;
    }

    // The node's local transform: its matrix (column-major) or T R S, the animated parts of T R S
    // taken from the pose.
    Mat4 local_transform(const tinygltf::Node& node, int index) const {
        const NodePose* pose = nullptr;
        if (auto it = posed_.find(index); it != posed_.end()) pose = &it->second;
        auto posed = [&](const std::vector<double> NodePose::*part, const std::vector<double>& written) -> const std::vector<double>& {
            return pose && !(pose->*part).empty() ? pose->*part : written;
        };
        const std::vector<double>& translation = posed(&NodePose::translation, node.translation);
        const std::vector<double>& rotation = posed(&NodePose::rotation, node.rotation);
        const std::vector<double>& scale = posed(&NodePose::scale, node.scale);
        for (const auto& [name, values] : {std::pair<const char*, const std::vector<double>*>{"matrix", &node.matrix},
                                           {"translation", &translation},
                                           {"rotation", &rotation},
                                           {"scale", &scale}})
            for (size_t i = 0; i < values->size(); ++i)
                if (!std::isfinite(float((*values)[i])))
                    fail("nodes[" + std::to_string(index) + "]." + name + "[" + std::to_string(i) + "] is " +
                         (std::isnan((*values)[i]) ? "NaN" : "beyond float range"));
        Mat4 m;
        if (node.matrix.size() == 16) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) m.m[r][c] = float(node.matrix[size_t(c * 4 + r)]);
            return m;
        }
        if (!node.matrix.empty()) fail("node " + std::to_string(index) + ": 'matrix' needs 16 numbers");
        Mat4 t = Mat4::identity(), r = Mat4::identity(), s = Mat4::identity();
        if (translation.size() == 3)
            t = Mat4::translate({float(translation[0]), float(translation[1]), float(translation[2])});
        if (scale.size() == 3) s = Mat4::scale({float(scale[0]), float(scale[1]), float(scale[2])});
        if (rotation.size() == 4) {
            // A unit quaternion (x, y, z, w) as a rotation matrix (glTF 2.0 section 3.5.2).
            double x = rotation[0], y = rotation[1], z = rotation[2], w = rotation[3];
            const double len = std::sqrt(x * x + y * y + z * z + w * w);
            if (!(len > 0) || !std::isfinite(len)) fail("node " + std::to_string(index) + ": its rotation is not a quaternion");
            x /= len, y /= len, z /= len, w /= len;
            const double rows[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                                       {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                                       {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) r.m[i][j] = float(rows[i][j]);
        }
        return t * r * s;
    }

    void visit(int index, const Mat4& parent, int depth) {
        if (index < 0 || size_t(index) >= model_.nodes.size()) fail("a node index " + std::to_string(index) + " is out of range");
        if (depth > 256) fail("the node hierarchy is deeper than 256 (a cycle?)");
        const tinygltf::Node& node = model_.nodes[size_t(index)];
        const Mat4 world = parent * local_transform(node, index);
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model_.meshes.size()) fail("node " + std::to_string(index) + ": mesh " + std::to_string(node.mesh) + " does not exist");
            add_mesh(model_.meshes[size_t(node.mesh)], node.mesh, index, world);
        }
        if (node.camera >= 0 && !out_.camera) camera(node, world);
        if (auto it = node.extensions.find("KHR_lights_punctual"); it != node.extensions.end()) light(it->second, world);
        if (node.skin >= 0) warn("skins are ignored (the bind pose is drawn)");
        for (int child : node.children) visit(child, world, depth + 1);
    }

    // Reads an accessor as floats, `components` per element (glTF 2.0 section 3.6.2): any
    // component type, normalized integers mapped to [0, 1] or [-1, 1], strided buffer views.
    std::vector<float> floats(int accessor_index, int components, const char* what) const {
        const tinygltf::Accessor& a = accessor(accessor_index, what);
        if (tinygltf::GetNumComponentsInType(uint32_t(a.type)) != components)
            fail(std::string(what) + ": accessor " + std::to_string(accessor_index) + " has " +
                 std::to_string(tinygltf::GetNumComponentsInType(uint32_t(a.type))) + " components, expected " +
                 std::to_string(components));
        std::vector<float> out(a.count * size_t(components));
        for_each_component(a, accessor_index, what, [&](size_t i, const unsigned char* p) {
            float v = 0;
            switch (a.componentType) {
                case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&v, p, 4); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = a.normalized ? *p / 255.0f : float(*p); break;
                case TINYGLTF_COMPONENT_TYPE_BYTE: {
                    const float s = float(static_cast<int8_t>(*p));
                    v = a.normalized ? std::max(s / 127.0f, -1.0f) : s;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    uint16_t u;
                    std::memcpy(&u, p, 2);
                    v = a.normalized ? u / 65535.0f : float(u);
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_SHORT: {
                    int16_t s;
                    std::memcpy(&s, p, 2);
                    v = a.normalized ? std::max(s / 32767.0f, -1.0f) : float(s);
                    break;
                }
                default: fail(std::string(what) + ": accessor " + std::to_string(accessor_index) + " has an unsupported component type");
            }
            if (!std::isfinite(v))
                fail("accessor " + std::to_string(accessor_index) + " (" + what + "): value " + std::to_string(i) +
                     (std::isnan(v) ? " is NaN" : " is infinite"));
            out[i] = v;
        });
        return out;
    }

    std::vector<uint32_t> indices(int accessor_index) const {
        const tinygltf::Accessor& a = accessor(accessor_index, "indices");
        if (a.type != TINYGLTF_TYPE_SCALAR) fail("indices: accessor " + std::to_string(accessor_index) + " is not scalar");
        std::vector<uint32_t> out(a.count);
        for_each_component(a, accessor_index, "indices", [&](size_t i, const unsigned char* p) {
            switch (a.componentType) {
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out[i] = *p; break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    uint16_t u;
                    std::memcpy(&u, p, 2);
                    out[i] = u;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&out[i], p, 4); break;
                default: fail("indices: accessor " + std::to_string(accessor_index) + " is not of unsigned integers");
            }
        });
        return out;
    }

    const tinygltf::Accessor& accessor(int index, const char* what) const {
        if (index < 0 || size_t(index) >= model_.accessors.size())
            fail(std::string(what) + ": accessor " + std::to_string(index) + " does not exist");
        const tinygltf::Accessor& a = model_.accessors[size_t(index)];
        if (a.sparse.isSparse) fail(std::string(what) + ": accessor " + std::to_string(index) + " is sparse, which senca does not read");
        if (a.count > kMaxElements) fail(std::string(what) + ": accessor " + std::to_string(index) + " has an absurd count");
        return a;
    }

    // Calls f(flat component index, pointer to its bytes) for every component, with bounds checked.
    template <class F>
    void for_each_component(const tinygltf::Accessor& a, int index, const char* what, F&& f) const {
        if (a.bufferView < 0 || size_t(a.bufferView) >= model_.bufferViews.size())
            fail(std::string(what) + ": accessor " + std::to_string(index) + " has no buffer view");
        const tinygltf::BufferView& view = model_.bufferViews[size_t(a.bufferView)];
        if (view.buffer < 0 || size_t(view.buffer) >= model_.buffers.size())
            fail(std::string(what) + ": buffer view " + std::to_string(a.bufferView) + " names no buffer");
        const std::vector<unsigned char>& data = model_.buffers[size_t(view.buffer)].data;
        const int components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
        const int component_size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
        if (components <= 0 || component_size <= 0)
            fail(std::string(what) + ": accessor " + std::to_string(index) + " has an unknown type");
        const size_t element_size = size_t(components) * size_t(component_size);
        const size_t stride = view.byteStride > 0 ? view.byteStride : element_size;
        const size_t start = view.byteOffset + a.byteOffset;
        if (a.count > 0) {
            const size_t end = start + (a.count - 1) * stride + element_size;
            if (end > view.byteOffset + view.byteLength || end > data.size())
                fail(std::string(what) + ": accessor " + std::to_string(index) + " reads past the end of its buffer");
        }
        for (size_t e = 0; e < a.count; ++e)
            for (int c = 0; c < components; ++c)
                f(e * size_t(components) + size_t(c), data.data() + start + e * stride + size_t(c) * size_t(component_size));
    }

    void add_mesh(const tinygltf::Mesh& gltf_mesh, int mesh_index, int node_index, const Mat4& world) {
        const std::string of_mesh = " of mesh " + std::to_string(mesh_index);
        for (size_t prim_index = 0; prim_index < gltf_mesh.primitives.size(); ++prim_index) {
            const tinygltf::Primitive& prim = gltf_mesh.primitives[prim_index];
            const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                warn("points and lines are not drawn (mesh '" + gltf_mesh.name + "')");
                continue;
            }
            auto attribute = [&](const char* name) {
                auto it = prim.attributes.find(name);
                return it == prim.attributes.end() ? -1 : it->second;
            };
            const int position_accessor = attribute("POSITION");
            if (position_accessor < 0) fail("mesh '" + gltf_mesh.name + "': a primitive has no POSITION");
            // The triangles, from the accessors' counts, against the memory budget before any is read.
            const size_t corners = accessor(prim.indices >= 0 ? prim.indices : position_accessor,
                                            prim.indices >= 0 ? "indices" : "POSITION").count;
            triangles_ += mode == TINYGLTF_MODE_TRIANGLES ? corners / 3 : (corners > 2 ? corners - 2 : 0);
            if (auto over = over_memory_budget(int64_t(triangles_) * kBytesPerTriangle,
                                               "the meshes of " + std::to_string(triangles_) + " triangles",
                                               "use a coarser model"))
                fail(*over);
            Mesh part;
            const std::vector<float> p = floats(position_accessor, 3, ("POSITION" + of_mesh).c_str());
            const size_t n = p.size() / 3;
            for (size_t i = 0; i < n; ++i) part.positions.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2]});
            if (const int a = attribute("NORMAL"); a >= 0) {
                const std::vector<float> v = floats(a, 3, ("NORMAL" + of_mesh).c_str());
                if (v.size() != p.size()) fail("mesh '" + gltf_mesh.name + "': NORMAL and POSITION counts differ");
                for (size_t i = 0; i < n; ++i) {
                    Vec3 nv{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
                    part.normals.push_back(length(nv) > 0 ? normalize(nv) : Vec3{0, 0, 1});
                }
            }
            // A Mesh has one set of texture coordinates: the one its material's textures read.
            const int set = prim.material >= 0 && size_t(prim.material) < material_texcoord_sets_.size()
                                ? material_texcoord_sets_[size_t(prim.material)]
                                : 0;
            const std::string texcoord_name = "TEXCOORD_" + std::to_string(set);
            if (const int a = attribute(texcoord_name.c_str()); a >= 0) {
                const std::vector<float> v = floats(a, 2, (texcoord_name + of_mesh).c_str());
                if (v.size() / 2 != n) fail("mesh '" + gltf_mesh.name + "': " + texcoord_name + " and POSITION counts differ");
                // glTF's (0, 0) is the image's top-left corner, senca's (OBJ's) its bottom-left.
                for (size_t i = 0; i < n; ++i) part.texcoords.push_back({v[2 * i], 1.0f - v[2 * i + 1]});
            } else if (set != 0) {
                warn("mesh '" + gltf_mesh.name + "': a primitive lacks the " + texcoord_name + " its material '" +
                     out_.materials[size_t(prim.material)].name + "' reads (drawn without texture coordinates)");
            }
            // COLOR_0 (glTF 2.0 section 3.7.2.1): linear RGB, VEC3 or VEC4 (its alpha is not read),
            // float or normalized unsigned byte or short; it multiplies the base colour.
            if (const int a = attribute("COLOR_0"); a >= 0) {
                const tinygltf::Accessor& c = accessor(a, ("COLOR_0" + of_mesh).c_str());
                const int components = c.type == TINYGLTF_TYPE_VEC4 ? 4 : 3;
                if (c.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !c.normalized)
                    fail("COLOR_0" + of_mesh + ": accessor " + std::to_string(a) +
                         " is of integers that are not normalized (the specification requires float or normalized unsigned byte or short)");
                const std::vector<float> v = floats(a, components, ("COLOR_0" + of_mesh).c_str());
                if (v.size() / size_t(components) != n) fail("mesh '" + gltf_mesh.name + "': COLOR_0 and POSITION counts differ");
                for (size_t i = 0; i < n; ++i)
                    part.colors.push_back({v[components * i], v[components * i + 1], v[components * i + 2]});
            }
            std::vector<uint32_t> order;
            if (prim.indices >= 0) {
                order = indices(prim.indices);
            } else {
                order.resize(n);
                for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
            }
            for (uint32_t i : order)
                if (i >= n) fail("mesh '" + gltf_mesh.name + "': an index (" + std::to_string(i) + ") is past the last vertex");
            // glTF 2.0 section 3.7.2.1: a triangle list's count is a multiple of 3, a strip or fan
            // has at least 3; what is left over draws nothing.
            const size_t left_over = mode == TINYGLTF_MODE_TRIANGLES ? order.size() % 3 : (order.size() < 3 ? order.size() : 0);
            if (left_over > 0)
                warn("meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(prim_index) + "]" +
                     (gltf_mesh.name.empty() ? "" : " ('" + gltf_mesh.name + "')") + ": " + std::to_string(order.size()) +
                     (prim.indices >= 0 ? " indices" : " vertices") +
                     (mode == TINYGLTF_MODE_TRIANGLES ? " in triangle mode are not a multiple of 3"
                                                      : " are too few for a triangle strip or fan") +
                     " (the specification requires it); the last " + std::to_string(left_over) + " are not drawn");
            triangles(order, mode, part.indices);

            uint32_t material = kDefaultMaterial;
            if (prim.material >= 0) {
                if (size_t(prim.material) >= out_.materials.size()) fail("mesh '" + gltf_mesh.name + "': material " + std::to_string(prim.material) + " does not exist");
                material = uint32_t(prim.material);
            } else {
                needs_default_material_ = true;
            }
            part.material_ids.assign(part.triangle_count(), material);
            if (!part.has_normals()) flat_normals(part);
            if (part.triangle_count() == 0) continue;
            transform_mesh(part, world);
            for (size_t i = 0; i < part.positions.size(); ++i)
                if (auto problem = coordinate_problem(part.positions[i]))
                    fail("node " + std::to_string(node_index) + " (mesh " + std::to_string(mesh_index) +
                         "): its world transform takes vertex " + std::to_string(i) + " of a primitive out of range: it " +
                         *problem);
            append_mesh(out_.mesh, part);
        }
    }

    // Triangle lists from lists, strips and fans (glTF 2.0 section 3.7.2.1), keeping the winding.
    static void triangles(const std::vector<uint32_t>& v, int mode, std::vector<uint32_t>& out) {
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            for (size_t i = 0; i + 2 < v.size(); i += 3) out.insert(out.end(), {v[i], v[i + 1], v[i + 2]});
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (size_t i = 0; i + 2 < v.size(); ++i) {
                if (i % 2 == 0) out.insert(out.end(), {v[i], v[i + 1], v[i + 2]});
                else out.insert(out.end(), {v[i + 1], v[i], v[i + 2]});
            }
        } else {  // fan
            for (size_t i = 1; i + 1 < v.size(); ++i) out.insert(out.end(), {v[0], v[i], v[i + 1]});
        }
    }

    // glTF: "When normals are not specified, client implementations MUST calculate flat normals."
    // Every triangle gets its own three vertices with its face normal.
    static void flat_normals(Mesh& m) {
        Mesh flat;
        const bool uv = m.has_texcoords(), colors = m.has_colors();
        for (size_t t = 0; t < m.triangle_count(); ++t) {
            const uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
            Vec3 n = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
            n = length(n) > 0 ? normalize(n) : Vec3{0, 0, 1};
            for (uint32_t v : {a, b, c}) {
                flat.indices.push_back(uint32_t(flat.positions.size()));
                flat.positions.push_back(m.positions[v]);
                flat.normals.push_back(n);
                if (uv) flat.texcoords.push_back(m.texcoords[v]);
                if (colors) flat.colors.push_back(m.colors[v]);
            }
        }
        flat.material_ids = m.material_ids;
        m = std::move(flat);
    }

    Color factor3(const std::vector<double>& v, Color fallback) const {
        if (v.size() < 3) return fallback;
        return {float(v[0]), float(v[1]), float(v[2])};
    }

    Material material(const tinygltf::Material& g) {
        Material m;
        m.name = g.name.empty() ? "gltf-material-" + std::to_string(out_.materials.size()) : g.name;
        m.bsdf = ScatteringModel::MetallicRoughness;
        const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
        m.diffuse = factor3(pbr.baseColorFactor, Color(1.0f));
        m.ambient = m.diffuse;  // the classic ambient term lights the base colour
        if (pbr.baseColorFactor.size() == 4) m.opacity = std::clamp(float(pbr.baseColorFactor[3]), 0.0f, 1.0f);
        m.metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
        m.roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
        float strength = 1.0f;
        if (auto it = g.extensions.find("KHR_materials_emissive_strength"); it != g.extensions.end() &&
                                                                             it->second.Has("emissiveStrength"))
            strength = float(it->second.Get("emissiveStrength").GetNumberAsDouble());
        m.emission = factor3(g.emissiveFactor, Color(0.0f)) * std::max(0.0f, strength);
        // Textures multiply their factors (glTF 2.0 section 3.9.2); colour textures are sRGB,
        // the metallic-roughness texture linear data (roughness in green, metalness in blue).
        std::set<int> sets;  // the texture coordinate sets the textures read
        if (TextureNodePtr base = texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                          pbr.baseColorTexture.extensions, TextureColorSpace::Srgb, sets)) {
            m.textures.diffuse = std::make_shared<ScaleNode>(base, std::make_shared<ConstantNode>(m.diffuse));
            m.textures.ambient = m.textures.diffuse;
            // Alpha: baseColorFactor's alpha times the texture's (section 3.9.2), used by a mask.
            if (auto image = std::dynamic_pointer_cast<const ImageNode>(base); image && g.alphaMode != "OPAQUE")
                m.textures.opacity = std::make_shared<ScaleNode>(std::make_shared<ImageAlphaNode>(image),
                                                                 std::make_shared<ConstantNode>(Color(m.opacity)));
        }
        if (TextureNodePtr mr = texture(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                                        pbr.metallicRoughnessTexture.extensions, TextureColorSpace::Linear, sets)) {
            m.textures.roughness = std::make_shared<ScaleNode>(std::make_shared<ChannelNode>(mr, 1),
                                                               std::make_shared<ConstantNode>(Color(m.roughness)));
            m.textures.metallic = std::make_shared<ScaleNode>(std::make_shared<ChannelNode>(mr, 2),
                                                              std::make_shared<ConstantNode>(Color(m.metallic)));
        }
        if (TextureNodePtr emissive = texture(g.emissiveTexture.index, g.emissiveTexture.texCoord,
                                              g.emissiveTexture.extensions, TextureColorSpace::Srgb, sets))
            m.textures.emission = std::make_shared<ScaleNode>(emissive, std::make_shared<ConstantNode>(m.emission));
        if (TextureNodePtr normal = texture(g.normalTexture.index, g.normalTexture.texCoord, g.normalTexture.extensions,
                                            TextureColorSpace::Linear, sets)) {
            m.textures.normal = normal;  // tangent space, MikkTSpace convention (glTF 2.0 section 3.9.3)
            m.textures.normal_scale = float(g.normalTexture.scale);
        }
        if (g.occlusionTexture.index >= 0) warn("occlusion textures are ignored");
        // Primitives of this material read the one set all its textures use; a material that
        // mixes sets gets TEXCOORD_0 for all of them.
        if (sets.size() > 1) {
            std::string list;
            for (int set : sets) list += (list.empty() ? "" : ", ") + std::to_string(set);
            warn("material '" + m.name + "' reads texture coordinate sets " + list +
                 ": only TEXCOORD_0 is read; textures on other sets use it instead");
        }
        material_texcoord_sets_.push_back(sets.size() == 1 ? *sets.begin() : 0);
        if (g.doubleSided) out_.double_sided = true;
        // Section 3.9.4: MASK draws where alpha >= alphaCutoff (default 0.5); BLEND is drawn as a
        // cut-out at 0.5 (there is no order-independent transparency); OPAQUE ignores alpha.
        if (g.alphaMode == "MASK") {
            m.alpha_cutoff = std::clamp(float(g.alphaCutoff), 0.0f, 1.0f);
        } else if (g.alphaMode == "BLEND") {
            m.alpha_cutoff = 0.5f;
            warn("material '" + m.name +
                 "': alphaMode BLEND is approximated by a cut-out at alpha 0.5 (no order-independent transparency)");
        } else {
            m.textures.opacity = nullptr;
        }
        for (const char* extension : {"KHR_materials_transmission", "KHR_materials_clearcoat", "KHR_materials_sheen",
                                      "KHR_materials_volume", "KHR_materials_pbrSpecularGlossiness"})
            if (g.extensions.count(extension)) warn(std::string(extension) + " is ignored");
        return m;
    }

    // Cameras look down their node's -z with +y up (glTF 2.0 section 3.10).
    void camera(const tinygltf::Node& node, const Mat4& world) {
        if (size_t(node.camera) >= model_.cameras.size()) fail("camera " + std::to_string(node.camera) + " does not exist");
        const tinygltf::Camera& g = model_.cameras[size_t(node.camera)];
        Camera c;
        c.position = transform_point(world, {0, 0, 0});
        if (auto problem = coordinate_problem(c.position))
            fail("camera " + std::to_string(node.camera) + ": its node places it out of range: its position " + *problem);
        const Vec3 forward = transform_direction(world, {0, 0, -1}), up = transform_direction(world, {0, 1, 0});
        if (!(length(forward) > 0) || !(length(up) > 0)) fail("camera " + std::to_string(node.camera) + ": its node's transform is degenerate");
        c.look_at = c.position + normalize(forward);
        c.up = normalize(up);
        if (g.type == "orthographic") {
            c.projection = Projection::Orthographic;
            c.ortho_height = float(2.0 * g.orthographic.ymag);
            c.near = float(g.orthographic.znear);
            c.far = float(g.orthographic.zfar);
            if (g.orthographic.ymag > 0 && g.orthographic.xmag > 0) out_.aspect = float(g.orthographic.xmag / g.orthographic.ymag);
        } else {
            c.fov_y_degrees = float(g.perspective.yfov * kDegreesPerRadian);
            c.near = float(g.perspective.znear);
            // An infinite projection (no zfar): far enough for the model.
            c.far = g.perspective.zfar > 0 ? float(g.perspective.zfar) : c.near * 1e5f;
            if (g.perspective.aspectRatio > 0) out_.aspect = float(g.perspective.aspectRatio);
        }
        if (!(c.near > 0) || !(c.far > c.near) || !(c.fov_y_degrees > 0 && c.fov_y_degrees < 180) || !(c.ortho_height > 0))
            fail("camera " + std::to_string(node.camera) + " has an invalid projection");
        out_.camera = c;
    }

    void light(const tinygltf::Value& extension, const Mat4& world) {
        if (!extension.Has("light")) return;
        const int index = extension.Get("light").GetNumberAsInt();
        if (index < 0 || size_t(index) >= model_.lights.size()) fail("light " + std::to_string(index) + " does not exist");
        const tinygltf::Light& g = model_.lights[size_t(index)];
        Light l;
        const Color colour = factor3(g.color, Color(1.0f)) * float(std::max(0.0, g.intensity));
        l.diffuse = l.specular = colour;
        l.ambient = Color(0.0f);
        const Vec3 axis = transform_direction(world, {0, 0, -1});
        if (g.type == "directional") {
            l.type = LightType::Directional;
        } else {
            l.type = g.type == "spot" ? LightType::Spot : LightType::Point;
            if (g.type != "spot" && g.type != "point") fail("light " + std::to_string(index) + " has an unknown type '" + g.type + "'");
            l.position = transform_point(world, {0, 0, 0});
            if (auto problem = coordinate_problem(l.position))
                fail("light " + std::to_string(index) + ": its node places it out of range: its position " + *problem);
            l.constant_attenuation = 0, l.linear_attenuation = 0, l.quadratic_attenuation = 1;  // 1/d^2
            if (g.range > 0) warn("light ranges are ignored (the falloff is 1/d^2 everywhere)");
        }
        if (l.type != LightType::Point) {
            if (!(length(axis) > 0)) fail("light " + std::to_string(index) + ": its node's transform is degenerate");
            l.direction = normalize(axis);
        }
        if (l.type == LightType::Spot) {
            const double outer = std::clamp(g.spot.outerConeAngle, 0.0, 3.14159265358979 / 2);
            const double inner = std::clamp(g.spot.innerConeAngle, 0.0, outer);
            l.cutoff_degrees = float(outer * kDegreesPerRadian);
            if (inner < outer) l.inner_cutoff_degrees = float(inner * kDegreesPerRadian);
        }
        out_.lights.push_back(l);
    }

    // The texture node of a glTF texture reference (or null for index -1): its image decoded once
    // per colour space, its sampler's wrap modes, KHR_texture_transform's offset, rotation and
    // scale. The texture coordinate set it reads goes into `sets`.
    TextureNodePtr texture(int index, int texcoord, const tinygltf::ExtensionMap& extensions, TextureColorSpace space,
                           std::set<int>& sets) {
        if (index < 0) return nullptr;
        if (size_t(index) >= model_.textures.size()) fail("texture " + std::to_string(index) + " does not exist");
        const tinygltf::Texture& t = model_.textures[size_t(index)];
        if (t.source < 0 || size_t(t.source) >= model_.images.size()) {
            warn("texture " + std::to_string(index) + " has no image (ignored)");
            return nullptr;
        }
        ImageSampler sampler;
        sampler.filter = TextureFilter::Trilinear;
        if (t.sampler >= 0 && size_t(t.sampler) < model_.samplers.size()) {
            const tinygltf::Sampler& gs = model_.samplers[size_t(t.sampler)];
            sampler.wrap_u = wrap_mode(gs.wrapS);
            sampler.wrap_v = wrap_mode(gs.wrapT);
        }
        // v is already flipped into senca's v-up convention (see add_mesh), so the image is read
        // as stored, row 0 at the top = v 1.
        UvAffine transform;
        if (auto it = extensions.find("KHR_texture_transform"); it != extensions.end()) {
            const tinygltf::Value& x = it->second;
            Vec2 offset{0, 0}, scale{1, 1};
            auto pair = [&](const char* key, Vec2& out) {
                if (!x.Has(key)) return;
                const tinygltf::Value& v = x.Get(key);
                if (v.IsArray() && v.ArrayLen() == 2)
                    out = {float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble())};
            };
            pair("offset", offset);
            pair("scale", scale);
            const double rotation = x.Has("rotation") ? x.Get("rotation").GetNumberAsDouble() : 0.0;
            if (!std::isfinite(rotation) || !std::isfinite(offset.x + offset.y + scale.x + scale.y))
                fail("texture " + std::to_string(index) + ": KHR_texture_transform holds a NaN or infinity");
            if (x.Has("texCoord")) texcoord = x.Get("texCoord").GetNumberAsInt();
            // KHR_texture_transform: uv' = T(offset) R(rotation) S(scale) uv in glTF's v-down
            // coordinates, R turning the UVs counter-clockwise there: u' = u cos r + v sin r,
            // v' = -u sin r + v cos r. That is the matrix of the extension's example (offset
            // [0, 1], rotation pi/2, scale 0.5 reads the lower-left quadrant), of the
            // TextureTransformTest sample model and of Babylon.js, Blender and three.js; the
            // extension's GLSL listing has it transposed (KhronosGroup/glTF issue 1563).
            const UvAffine in_gltf =
                UvAffine::translation(offset) * UvAffine::rotation(-rotation) * UvAffine::scaling(scale);
            // senca's uv is F(glTF's), F(u, v) = (u, 1 - v), its own inverse, so the map in senca's
            // coordinates is F M F: the same rotation, counter-clockwise by r in v-up coordinates,
            // with v' = v s + (1 - s - o) when there is none.
            UvAffine flip_v;
            flip_v.m[1][1] = -1.0f;
            flip_v.m[1][2] = 1.0f;
            transform = flip_v * in_gltf * flip_v;
        }
        if (texcoord < 0) fail("texture " + std::to_string(index) + ": texCoord " + std::to_string(texcoord) + " is not a set");
        sets.insert(texcoord);
        return std::make_shared<ImageNode>(ImageTexture(pyramid(t.source, space), sampler), transform);
    }

    static WrapMode wrap_mode(int gl_wrap) {
        switch (gl_wrap) {
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return WrapMode::Clamp;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return WrapMode::Mirror;
            default: return WrapMode::Repeat;
        }
    }

    // The image's pyramid, decoded from its encoded bytes (a file, a data URI or a buffer view).
    std::shared_ptr<const MipPyramid> pyramid(int image, TextureColorSpace space) {
        auto key = std::make_pair(image, space);
        if (auto it = pyramids_.find(key); it != pyramids_.end()) return it->second;
        const tinygltf::Image& g = model_.images[size_t(image)];
        std::vector<unsigned char> bytes = g.image;
        if (bytes.empty() && g.bufferView >= 0 && size_t(g.bufferView) < model_.bufferViews.size()) {
            const tinygltf::BufferView& view = model_.bufferViews[size_t(g.bufferView)];
            if (view.buffer >= 0 && size_t(view.buffer) < model_.buffers.size()) {
                const std::vector<unsigned char>& data = model_.buffers[size_t(view.buffer)].data;
                if (view.byteOffset + view.byteLength <= data.size())
                    bytes.assign(data.begin() + long(view.byteOffset), data.begin() + long(view.byteOffset + view.byteLength));
            }
        }
        const std::string name = "image " + std::to_string(image) + (g.uri.empty() ? "" : " ('" + g.uri + "')");
        if (bytes.empty()) fail(name + " has no data");
        ImageWithAlpha decoded;
        try {
            decoded = read_image_with_alpha_from_memory(
                bytes, name, space == TextureColorSpace::Srgb ? OutputEncoding::Srgb : OutputEncoding::Linear);
        } catch (const InputError& e) {
            fail(e.what());  // "FILE: image 0 ('logo.png'): cannot read image: ..."
        }
        auto result = std::make_shared<const MipPyramid>(decoded.color, &decoded.alpha);
        pyramids_[key] = result;
        return result;
    }

    static Vec3 transform_point(const Mat4& m, const Vec3& p) {
        Vec4 r = m * Vec4{p.x, p.y, p.z, 1.0f};
        return {r.x, r.y, r.z};
    }
    static Vec3 transform_direction(const Mat4& m, const Vec3& d) {
        Vec4 r = m * Vec4{d.x, d.y, d.z, 0.0f};
        return {r.x, r.y, r.z};
    }

    // A node's animated translation, rotation and scale at the pose's time (empty: as written).
    struct NodePose {
        std::vector<double> translation, rotation, scale;
    };

    std::string path_;
    const tinygltf::Model& model_;
    GltfPose pose_;
    std::map<int, NodePose> posed_;
    GltfModel out_;
    bool needs_default_material_ = false;
    size_t triangles_ = 0;  // drawn so far
    std::map<std::pair<int, TextureColorSpace>, std::shared_ptr<const MipPyramid>> pyramids_;
    std::vector<int> material_texcoord_sets_;  // per material: the texture coordinate set its primitives read
};

}  // namespace

GltfModel load_gltf(const std::string& path, const GltfPose& pose) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "cannot open the glTF file");
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keep_encoded_image, nullptr);
    tinygltf::Model model;
    std::string error, warning;
    const std::string ext = lowercase_extension(path);
    // tinygltf takes a property of the wrong type as absent; the JSON is checked first.
    std::vector<std::string> json_warnings;
    if (ext == ".glb") {
        json_warnings = check_gltf_json(path, glb_json_chunk(path));
    } else {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        json_warnings = check_gltf_json(path, text.str());
    }
    bool ok = false;
    try {
        ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &error, &warning, path)
                           : loader.LoadASCIIFromFile(&model, &error, &warning, path);
    } catch (const std::exception& e) {
        throw InputError(path, 0, std::string("malformed glTF: ") + e.what());
    }
    if (!ok) {
        std::string first = error.substr(0, error.find('\n'));
        throw InputError(path, 0, "cannot read the glTF file: " + (first.empty() ? std::string("unknown error") : first));
    }
    for (const std::string& required : model.extensionsRequired)
        if (required != "KHR_lights_punctual" && required != "KHR_materials_emissive_strength" &&
            required != "KHR_texture_transform")
            throw InputError(path, 0, "the file requires the extension " + required + ", which senca does not support");
    GltfModel out = GltfReader(path, model, pose).read();
    out.warnings.insert(out.warnings.begin(), json_warnings.begin(), json_warnings.end());
    return out;
}

}  // namespace senca
