// Texture nodes: a small graph whose every node gives a colour (or a scalar) at a shading
// point. A material parameter is one node: a constant, a texture, or a combination of
// other nodes (scale, mix, ramp). Nodes are immutable once built and safe to evaluate from
// many threads at once.
//
// A node is also data: description() gives its kind, its parameters (the very structs its
// evaluate reads) and its named inputs. Evaluating on the CPU (evaluate, the virtual calls
// below) and writing the graph as GLSL (texture/glsl_emitter.h) are two walks over one graph.
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "core/color.h"
#include "texture/lookup.h"
#include "texture/noise.h"
#include "texture/procedural.h"
#include "texture/solid.h"
#include "texture/texture_image.h"

namespace senca {

class TextureNode;
using TextureNodePtr = std::shared_ptr<const TextureNode>;

// A 2-D affine map of texture coordinates, uv' = A uv + t (A a 2x2 matrix): the general form
// of a scale, a rotation and an offset, and of their change into another convention (glTF's
// v-down coordinates, gltf_loader.cpp). The derivatives are differences of uv, so they go
// through the linear part A alone: the footprint, and with it the mip level, follows a rotated,
// scaled or sheared map.
struct UvAffine {
    // The rows of [A | t]: u' = m[0][0] u + m[0][1] v + m[0][2], v' = m[1][0] u + m[1][1] v + m[1][2].
    float m[2][3] = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};

    static UvAffine translation(Vec2 offset);
    static UvAffine scaling(Vec2 scale);
    // Counter-clockwise by `radians` in a frame whose v axis is 90 degrees counter-clockwise
    // from its u axis (senca's u right, v up): A = [cos -sin; sin cos].
    static UvAffine rotation(double radians);

    Vec2 point(Vec2 uv) const;          // A uv + t
    Vec2 direction(Vec2 duv) const;     // A duv
    TextureLookup apply(const TextureLookup& lookup) const;
};

// a after b: (a * b)(uv) = a(b(uv)).
UvAffine operator*(const UvAffine& a, const UvAffine& b);

// The 2-D kinds' transform as written: uv' = T(offset) R(rotation) S(scale) uv, the order of
// KHR_texture_transform, with R counter-clockwise by rotation_degrees in senca's v-up uv space
// (UvAffine::rotation). Without a rotation, uv' = uv * scale + offset.
struct UvTransform {
    Vec2 scale{1.0f, 1.0f};
    Vec2 offset{0.0f, 0.0f};
    float rotation_degrees = 0.0f;
    UvAffine affine() const;
};

// p' = p * scale + offset (component-wise); the footprint scales by the largest |scale|.
struct SolidTransform {
    Vec3 scale{1.0f, 1.0f, 1.0f};
    Vec3 offset{0.0f, 0.0f, 0.0f};
    Vec3 point(const ShadingPoint& p) const { return p.object_position * scale + offset; }
    float footprint(const ShadingPoint& p) const;
    float footprint_scale() const;  // the largest |scale|: footprint = object_footprint * footprint_scale()
};

// ---- The node kinds and their parameters -------------------------------------------------

// Every kind of node: those a node table names (docs/textures.md, in its order), the channel
// and image-alpha nodes the model loaders build, and Custom, a node class defined outside this
// library, which only the CPU can evaluate (its description has no parameters or inputs).
enum class TextureNodeKind {
    Constant, Image, Checker, Stripes, Grid, Bricks, Noise, Fbm, Turbulence, Marble, Wood, Granite,
    Scale, Mix, Ramp, Channel, ImageAlpha, VertexColor, Custom
};
// The kind's name: the `texture = ...` of a node table ("checker"), or "channel", "image-alpha",
// "vertex-color", "custom".
std::string_view texture_node_kind_name(TextureNodeKind kind);

struct ConstantParameters {
    Color value;
};

// An image texture (its pyramid and sampler) and the affine map its lookup goes through.
struct ImageParameters {
    ImageTexture texture;
    UvAffine transform;
};

enum class PatternKind2D { Checker, Stripes, Grid, Bricks };

// checker, stripes, grid and bricks over uv' (procedural.h).
struct Pattern2DParameters {
    PatternKind2D kind = PatternKind2D::Checker;
    UvTransform transform;
    float width = 0.5f;          // stripes: the fraction of a period that is b; grid: line width
    bool along_v = false;        // stripes: bands of constant v instead of u
    BrickLayout bricks;
};

enum class SolidKind { Noise, Fbm, Turbulence, Marble, Wood, Granite };

// The solid kinds (noise.h, solid.h); each reads the fields of its kind: fbm and turbulence
// `octaves`, marble `marble`, wood `wood`, granite `granite`, noise none.
struct SolidParameters {
    SolidKind kind = SolidKind::Noise;
    SolidTransform transform;
    OctaveParameters octaves;
    MarbleParameters marble;
    WoodParameters wood;
    GraniteParameters granite;
};

struct ChannelParameters {
    int channel = 0;  // 0 red, 1 green, 2 blue
};

// A colour stop of a ramp.
struct RampStop {
    float position = 0.0f;
    Color color;
};
struct RampParameters {
    std::vector<RampStop> stops;  // at least one, sorted by position
};

// What a node reads besides its inputs: std::monostate for scale, mix and custom nodes.
using TextureNodeParameters = std::variant<std::monostate, ConstantParameters, ImageParameters, Pattern2DParameters,
                                           SolidParameters, ChannelParameters, RampParameters>;

// An input of a node: its name in the node table ("a", "b", "factor", "input") and the child.
struct TextureNodeInput {
    std::string_view name;
    TextureNodePtr node;
};

// A node as data. Why a description (a value: kind, a std::variant of parameter structs, named
// inputs) rather than a visitor interface: walks that do not care about the kind (a structural
// key, a topological order, the list of images, a graph's depth) step through `inputs` with no
// per-kind code at all, and the walks that do (the GLSL emitter) std::visit the parameters, where
// a kind left out fails to compile. A new kind is one parameter struct, one enum value and one
// description() override; nodes defined outside the library (as a loader may) are Custom by the
// default description() instead of failing to compile, and every walk can say what it met.
struct TextureNodeDescription {
    TextureNodeKind kind = TextureNodeKind::Custom;
    TextureNodeParameters parameters;
    std::vector<TextureNodeInput> inputs;  // in the order of the node table's keys: a, b, factor; input
};

// ---- The nodes ----------------------------------------------------------------------------

// The classes of this file, as TextureNode::node_class() names them; Other for any class defined
// elsewhere.
enum class TextureNodeClass { Constant, Image, ImageAlpha, Pattern2D, Solid, Scale, Channel, VertexColor, Mix, Ramp, Other };

class TextureNode {
public:
    explicit TextureNode(TextureNodeClass node_class = TextureNodeClass::Other) : node_class_(node_class) {}
    virtual ~TextureNode() = default;
    virtual Color evaluate(const ShadingPoint& point) const = 0;
    // The node as a number (a mix factor, a ramp's input): the mean of its three channels.
    virtual float evaluate_scalar(const ShadingPoint& point) const;
    // The value of a node that does not vary, so a renderer can skip evaluating it.
    virtual std::optional<Color> constant_value() const { return std::nullopt; }
    // The node's kind, parameters and inputs (see TextureNodeDescription); Custom by default.
    virtual TextureNodeDescription description() const { return {}; }
    TextureNodeClass node_class() const { return node_class_; }

private:
    TextureNodeClass node_class_;
};

// node.evaluate(point) and node.evaluate_scalar(point), with the classes of this file called
// directly rather than through their virtual functions (any other class through them): what
// the renderers call. A virtual call goes to the copy of the code that built the node, the
// loaders' baseline copy, while a direct call here stays within the calling copy of
// SENCA_SIMD_SOURCES (core/simd_path.h), compiled for the processor's wider instructions.
Color evaluate_node(const TextureNode& node, const ShadingPoint& point);
float evaluate_node_scalar(const TextureNode& node, const ShadingPoint& point);

class ConstantNode final : public TextureNode {
public:
    explicit ConstantNode(Color value) : TextureNode(TextureNodeClass::Constant), value_(value) {}
    Color evaluate(const ShadingPoint&) const override { return value_; }
    std::optional<Color> constant_value() const override { return value_; }
    TextureNodeDescription description() const override;

private:
    Color value_;
};

// An image texture's RGB (its alpha is not part of a colour).
// The lookup goes through the affine map first (its derivatives through the linear part).
class ImageNode final : public TextureNode {
public:
    ImageNode(ImageTexture texture, const UvAffine& transform)
        : TextureNode(TextureNodeClass::Image), p_{std::move(texture), transform} {}
    ImageNode(ImageTexture texture, const UvTransform& transform) : ImageNode(std::move(texture), transform.affine()) {}
    Color evaluate(const ShadingPoint& point) const override;
    TextureNodeDescription description() const override;
    const ImageTexture& texture() const { return p_.texture; }
    const UvAffine& transform() const { return p_.transform; }

private:
    ImageParameters p_;
};

// The alpha channel of an image texture as a grey value, read through the same sampler and uv
// map as its colour (glTF's base colour alpha, for a mask).
class ImageAlphaChannelNode final : public TextureNode {
public:
    explicit ImageAlphaChannelNode(std::shared_ptr<const ImageNode> image)
        : TextureNode(TextureNodeClass::ImageAlpha), image_(std::move(image)) {}
    Color evaluate(const ShadingPoint& point) const override { return Color(evaluate_scalar(point)); }
    float evaluate_scalar(const ShadingPoint& point) const override;
    TextureNodeDescription description() const override;

private:
    std::shared_ptr<const ImageNode> image_;
};

// The two-input patterns: the result is a + (b - a) t, t in [0, 1] the pattern's weight.
class PatternNode : public TextureNode {
public:
    PatternNode(TextureNodePtr a, TextureNodePtr b, TextureNodeClass node_class = TextureNodeClass::Other)
        : TextureNode(node_class), a_(std::move(a)), b_(std::move(b)) {}
    Color evaluate(const ShadingPoint& point) const override { return blend(weight(point), point); }
    // The pattern's weight at the point, filtered over its footprint.
    virtual float weight(const ShadingPoint& point) const = 0;
    // The result at weight t: a + (b - a) t.
    Color blend(float t, const ShadingPoint& point) const;

protected:
    TextureNodePtr a_, b_;
};

// checker, stripes, grid and bricks over uv' (procedural.h).
class Pattern2DNode final : public PatternNode {
public:
    using Parameters = Pattern2DParameters;
    Pattern2DNode(Parameters parameters, TextureNodePtr a, TextureNodePtr b)
        : PatternNode(std::move(a), std::move(b), TextureNodeClass::Pattern2D), p_(parameters), uv_(parameters.transform.affine()) {}
    float weight(const ShadingPoint& point) const override;
    TextureNodeDescription description() const override;

private:
    Parameters p_;
    UvAffine uv_;  // p_.transform, composed once
};

// The solid textures of noise.h and solid.h at p'. noise: t = 1/2 + 1/2 noise; fbm:
// t = 1/2 + 1/2 fbm / (sum of amplitudes); turbulence: t = turbulence / (sum of amplitudes);
// marble, wood, granite: their patterns.
class SolidNode final : public PatternNode {
public:
    using Parameters = SolidParameters;
    SolidNode(Parameters parameters, TextureNodePtr a, TextureNodePtr b)
        : PatternNode(std::move(a), std::move(b), TextureNodeClass::Solid), p_(parameters) {}
    float weight(const ShadingPoint& point) const override;
    TextureNodeDescription description() const override;

private:
    Parameters p_;
};

// a * b, channel by channel.
class ScaleNode final : public TextureNode {
public:
    ScaleNode(TextureNodePtr a, TextureNodePtr b) : TextureNode(TextureNodeClass::Scale), a_(std::move(a)), b_(std::move(b)) {}
    Color evaluate(const ShadingPoint& point) const override { return evaluate_node(*a_, point) * evaluate_node(*b_, point); }
    TextureNodeDescription description() const override;

private:
    TextureNodePtr a_, b_;
};

// One channel (0 red, 1 green, 2 blue) of a node, as a grey value: glTF packs roughness in the
// green and metalness in the blue channel of one texture, MTL's -imfchan picks one for a scalar map.
class ChannelNode final : public TextureNode {
public:
    ChannelNode(TextureNodePtr input, int channel) : TextureNode(TextureNodeClass::Channel), input_(std::move(input)), p_{channel} {}
    Color evaluate(const ShadingPoint& point) const override;
    TextureNodeDescription description() const override;

private:
    TextureNodePtr input_;
    ChannelParameters p_;
};

// The mesh's vertex colour at the point (ShadingPoint::vertex_color): white where the mesh has
// none. The loaders build it for meshes with colours (scene/vertex_colors.h); it has no
// parameters and no inputs.
class VertexColorNode final : public TextureNode {
public:
    VertexColorNode() : TextureNode(TextureNodeClass::VertexColor) {}
    Color evaluate(const ShadingPoint& point) const override { return point.vertex_color; }
    TextureNodeDescription description() const override;
};

// a + (b - a) factor, the factor a scalar node (not clamped: a factor outside [0, 1] extrapolates).
class MixNode final : public TextureNode {
public:
    MixNode(TextureNodePtr a, TextureNodePtr b, TextureNodePtr factor)
        : TextureNode(TextureNodeClass::Mix), a_(std::move(a)), b_(std::move(b)), factor_(std::move(factor)) {}
    Color evaluate(const ShadingPoint& point) const override;
    TextureNodeDescription description() const override;

private:
    TextureNodePtr a_, b_, factor_;
};

// A scalar input remapped through colour stops: linear between neighbouring stops, the end
// colours beyond them.
class RampNode final : public TextureNode {
public:
    // stops: at least one, sorted by position.
    RampNode(TextureNodePtr input, std::vector<RampStop> stops)
        : TextureNode(TextureNodeClass::Ramp), input_(std::move(input)), p_{std::move(stops)} {}
    Color evaluate(const ShadingPoint& point) const override;
    TextureNodeDescription description() const override;
    Color at(float t) const;

private:
    TextureNodePtr input_;
    RampParameters p_;
};

}  // namespace senca
