#include "texture/glsl_emitter.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <variant>

namespace senca {

std::string glsl_float(float value) {
    if (!std::isfinite(value)) throw GlslEmitError("a texture parameter is not finite: GLSL has no literal for it");
    // The shortest text that reads back as the value, unless a reader that goes through double
    // (strtod, then rounding to float) would read another float: then all 9 significant digits.
    char text[64];
    auto [end, ec] = std::to_chars(text, text + sizeof text, value);
    std::string s(text, end);
    if (float(std::strtod(s.c_str(), nullptr)) != value) {
        std::snprintf(text, sizeof text, "%.9g", double(value));
        s = text;
    }
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

namespace {

// ---- The library: one function per kind, the CPU's formulas -------------------------------

// Pieces of the library, emitted once each and in this order (each uses only earlier ones).
enum Piece {
    kCommon, kAffine, kPulseTrain, kChecker, kStripes, kGrid, kBricks, kNoise, kOctaves, kFbm, kTurbulence,
    kMarble, kWood, kGranite, kImage, kPieceCount
};

// The shading point and the helpers every program has.
constexpr std::string_view kCommonSource = R"(// texture/lookup.h ShadingPoint: uv with its per-pixel differences, the object-space point
// and its footprint width (0: a point sample), the interpolated vertex colour (white: none).
struct SencaShadingPoint {
    vec2 uv;
    vec2 duv_dx;
    vec2 duv_dy;
    vec3 object_position;
    float object_footprint;
    vec3 vertex_color;
};

// std::clamp(x, 0, 1), NaN passing through as there.
float senca_clamp01(float x) { return x < 0.0 ? 0.0 : (1.0 < x ? 1.0 : x); }

// TextureNode::evaluate_scalar: the mean of the channels.
float senca_scalar(vec3 c) { return (c.x + c.y + c.z) / 3.0; }

// The point a bump map's finite differences read (shading/surface.cpp, perturbed_normal): uv
// moved by duv, the object-space point along dp/du and dp/dv with it, the footprint kept.
SencaShadingPoint senca_shifted(SencaShadingPoint p, vec2 duv, vec3 dp_du, vec3 dp_dv) {
    SencaShadingPoint q = p;
    q.uv = vec2(p.uv.x + duv.x, p.uv.y + duv.y);
    q.object_position = p.object_position + dp_du * duv.x + dp_dv * duv.y;
    return q;
}
)";

// The C++ constants kPi (core/math.h) and kMeanAbsNoise (noise.h), written exactly.
std::string constants_source() {
    return "const float senca_pi = " + glsl_float(kPi) + ";\nconst float senca_mean_abs_noise = " +
           glsl_float(kMeanAbsNoise) + ";\n";
}

// node.cpp UvAffine: rows (m00, m01, m02) and (m10, m11, m12) of [A | t].
constexpr std::string_view kAffineSource = R"(
// UvAffine::point and UvAffine::direction.
vec2 senca_affine_point(vec2 uv, vec3 r0, vec3 r1) {
    return vec2(r0.x * uv.x + r0.y * uv.y + r0.z, r1.x * uv.x + r1.y * uv.y + r1.z);
}
vec2 senca_affine_direction(vec2 d, vec3 r0, vec3 r1) { return vec2(r0.x * d.x + r0.y * d.y, r1.x * d.x + r1.y * d.y); }
)";

// procedural.cpp.
constexpr std::string_view kPulseTrainSource = R"(
// procedural.cpp: the footprint's extent along u and v, and the box-filtered pulse train.
vec2 senca_footprint_width(vec2 duv_dx, vec2 duv_dy) {
    return vec2(max(abs(duv_dx.x), abs(duv_dy.x)), max(abs(duv_dx.y), abs(duv_dy.y)));
}
float senca_pulse_integral(float x, float duty) {
    float whole = floor(x);
    return whole * duty + min(x - whole, duty);
}
float senca_filtered_pulse_train(float x, float period, float duty, float w) {
    float xs = x / period, ws = w / period;
    if (ws < 1e-6) return xs - floor(xs) < duty ? 1.0 : 0.0;
    if (ws > 1e4) return duty;
    float lo = xs - 0.5 * ws, hi = xs + 0.5 * ws;
    return clamp((senca_pulse_integral(hi, duty) - senca_pulse_integral(lo, duty)) / ws, 0.0, 1.0);
}
)";

constexpr std::string_view kCheckerSource = R"(
float senca_checker(vec2 uv, vec2 fw) {
    float a = senca_filtered_pulse_train(uv.x - 1.0, 2.0, 0.5, fw.x);
    float b = senca_filtered_pulse_train(uv.y - 1.0, 2.0, 0.5, fw.y);
    return a + b - 2.0 * a * b;
}
)";

constexpr std::string_view kStripesSource = R"(
float senca_stripes(float u, float duty, float fw) { return senca_filtered_pulse_train(u, 1.0, duty, fw); }
)";

constexpr std::string_view kGridSource = R"(
float senca_grid(vec2 uv, float line_width, vec2 fw) {
    float w = clamp(line_width, 0.0, 1.0);
    float lu = senca_filtered_pulse_train(uv.x + 0.5 * w, 1.0, w, fw.x);
    float lv = senca_filtered_pulse_train(uv.y + 0.5 * w, 1.0, w, fw.y);
    return 1.0 - (1.0 - lu) * (1.0 - lv);
}
)";

// std::fmod(|row|, 2) == 1 is mod(|row|, 2) == 1 for a whole row number below 2^24 (both exact).
constexpr std::string_view kBricksSource = R"(
float senca_bricks(vec2 uv, vec2 brick_size, float mortar, float row_offset, vec2 fw) {
    float bw = brick_size.x, bh = brick_size.y;
    float m = mortar;
    float bed = senca_filtered_pulse_train(uv.y + 0.5 * m, bh, min(1.0, m / bh), fw.y);
    float row = floor(uv.y / bh);
    float shift = mod(abs(row), 2.0) == 1.0 ? row_offset * bw : 0.0;
    float head = senca_filtered_pulse_train(uv.x - shift + 0.5 * m, bw, min(1.0, m / bw), fw.x);
    return 1.0 - (1.0 - bed) * (1.0 - head);
}
)";

// noise.cpp; the permutation is appended from the C++ table (noise_source()).
constexpr std::string_view kNoiseSource = R"(
// noise.cpp: Perlin's improved noise (SIGGRAPH 2002), its 12 gradients padded to 16.
const vec3 senca_gradients[16] = vec3[16](
    vec3(1, 1, 0), vec3(-1, 1, 0), vec3(1, -1, 0), vec3(-1, -1, 0), vec3(1, 0, 1), vec3(-1, 0, 1),
    vec3(1, 0, -1), vec3(-1, 0, -1), vec3(0, 1, 1), vec3(0, -1, 1), vec3(0, 1, -1), vec3(0, -1, -1),
    vec3(1, 1, 0), vec3(-1, 1, 0), vec3(0, -1, 1), vec3(0, -1, -1));
int senca_perm(int i) { return senca_permutation[i & 255]; }
float senca_fade(float t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
float senca_noise(vec3 p) {
    vec3 f = floor(p);
    int X = int(f.x) & 255, Y = int(f.y) & 255, Z = int(f.z) & 255;
    vec3 d = p - f;
    vec3 s = vec3(senca_fade(d.x), senca_fade(d.y), senca_fade(d.z));
    float value = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        ivec3 c = ivec3(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        int hash = senca_perm(senca_perm(senca_perm(X + c.x) + Y + c.y) + Z + c.z);
        vec3 g = senca_gradients[hash & 15];
        vec3 o = vec3(d.x - float(c.x), d.y - float(c.y), d.z - float(c.z));
        float plane = g.x * o.x + g.y * o.y + g.z * o.z;
        float wx = c.x != 0 ? s.x : 1.0 - s.x;
        float wy = c.y != 0 ? s.y : 1.0 - s.y;
        float wz = c.z != 0 ? s.z : 1.0 - s.z;
        value += wx * wy * wz * plane;
    }
    return value;
}
)";

constexpr std::string_view kOctavesSource = R"(
// noise.cpp: smoothstep, the octave fade and the sum of the octave amplitudes.
float senca_smoothstep(float e0, float e1, float x) {
    float t = senca_clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
}
float senca_octave_fade(float width) { return 1.0 - senca_smoothstep(0.2, 0.75, width); }
float senca_octave_amplitude_sum(int octaves, float gain) {
    float sum = 0.0, amplitude = 1.0;
    for (int i = 0; i < octaves; ++i, amplitude *= gain) sum += amplitude;
    return sum;
}
)";

constexpr std::string_view kFbmSource = R"(
float senca_fbm(vec3 p, int octaves, float lacunarity, float gain, float filter_width) {
    float sum = 0.0, frequency = 1.0, amplitude = 1.0;
    for (int i = 0; i < octaves; ++i, frequency *= lacunarity, amplitude *= gain) {
        float weight = amplitude * senca_octave_fade(filter_width * frequency);
        if (weight == 0.0) break;
        sum += weight * senca_noise(p * frequency);
    }
    return sum;
}
)";

constexpr std::string_view kTurbulenceSource = R"(
float senca_turbulence(vec3 p, int octaves, float lacunarity, float gain, float filter_width) {
    float sum = 0.0, frequency = 1.0, amplitude = 1.0;
    for (int i = 0; i < octaves; ++i, frequency *= lacunarity, amplitude *= gain) {
        float fade_weight = senca_octave_fade(filter_width * frequency);
        float detail = fade_weight > 0.0 ? abs(senca_noise(p * frequency)) : 0.0;
        sum += amplitude * (fade_weight * detail + (1.0 - fade_weight) * senca_mean_abs_noise);
    }
    return sum;
}
)";

// solid.cpp.
constexpr std::string_view kMarbleSource = R"(
// solid.cpp
float senca_marble(vec3 p, float frequency, float amount, int octaves, float lacunarity, float gain, float filter_width) {
    float bend = amount * senca_turbulence(p, octaves, lacunarity, gain, filter_width);
    float wave = sin(2.0 * senca_pi * frequency * (p.x + bend));
    return 0.5 + 0.5 * wave * senca_octave_fade(filter_width * frequency);
}
)";

// std::hypot(x, y) is sqrt(x x + y y) here (they may differ in the last bit).
constexpr std::string_view kWoodSource = R"(
float senca_wood(vec3 p, float rings, float amount, int octaves, float lacunarity, float gain, float filter_width) {
    float r = sqrt(p.x * p.x + p.y * p.y);
    float phase = rings * r + amount * senca_fbm(p, octaves, lacunarity, gain, filter_width);
    return 0.5 + 0.5 * cos(2.0 * senca_pi * phase) * senca_octave_fade(filter_width * rings);
}
)";

constexpr std::string_view kGraniteSource = R"(
float senca_granite(vec3 p, float frequency, float threshold, float softness, int octaves, float lacunarity, float gain,
                    float filter_width) {
    float width = filter_width * frequency;
    float t = senca_turbulence(p * frequency, octaves, lacunarity, gain, width) / senca_octave_amplitude_sum(octaves, gain);
    float edge = softness + width;
    return senca_smoothstep(threshold - edge, threshold + edge, t);
}
)";

// texture_image.cpp: the wrap-period reduction, the v flip, and the mip level from derivatives.
constexpr std::string_view kImageSource = R"(
// texture_image.cpp: wrap 0 repeat, 1 clamp, 2 mirror; filter 0 nearest, 1 bilinear, 2 trilinear
// (the sampler object's filters match). The coordinate moves by whole wrap periods first, and v
// flips (rows run down: GL's t = 0 is the image's first row).
float senca_reduce_coordinate(float c, int mode) {
    if (isnan(c) || isinf(c)) return 0.0;
    if (mode == 0) return c - floor(c);
    if (mode == 2) return c - 2.0 * floor(0.5 * c);
    return clamp(c, -1.0, 2.0);
}
vec4 senca_image(sampler2D tex, vec2 uv, vec2 duv_dx, vec2 duv_dy, int wrap_u, int wrap_v, bool flip_v, int filter_mode) {
    vec2 st = vec2(senca_reduce_coordinate(uv.x, wrap_u), senca_reduce_coordinate(flip_v ? uv.y : 1.0 - uv.y, wrap_v));
    if (filter_mode != 2) return textureLod(tex, st, 0.0);
)";
constexpr std::string_view kImageGradientsSource = R"(    float sv = flip_v ? 1.0 : -1.0;
    return textureGrad(tex, st, vec2(duv_dx.x, sv * duv_dx.y), vec2(duv_dy.x, sv * duv_dy.y));
}
)";
// ImageTexture::level_of_detail (std::hypot as length).
constexpr std::string_view kImageComputedSource = R"(    vec2 size = vec2(textureSize(tex, 0));
    float rho = max(length(duv_dx * size), length(duv_dy * size));
    float lod = rho > 1.0 ? min(log2(rho), float(textureQueryLevels(tex) - 1)) : 0.0;
    return textureLod(tex, st, lod);
}
)";

std::string noise_source() {
    // noise.cpp's table itself, so the GLSL cannot drift from the CPU's.
    const std::span<const uint8_t, 256> permutation = perlin_permutation();
    std::string s = "const int senca_permutation[256] = int[256](";
    for (int i = 0; i < 256; ++i) {
        if (i % 16 == 0) s += "\n    ";
        s += std::to_string(int(permutation[size_t(i)]));
        if (i < 255) s += ", ";
    }
    s += ");";
    return s;
}

std::string piece_source(Piece piece, GlslImageLod lod) {
    switch (piece) {
        case kCommon: return std::string(kCommonSource) + constants_source();
        case kAffine: return std::string(kAffineSource);
        case kPulseTrain: return std::string(kPulseTrainSource);
        case kChecker: return std::string(kCheckerSource);
        case kStripes: return std::string(kStripesSource);
        case kGrid: return std::string(kGridSource);
        case kBricks: return std::string(kBricksSource);
        case kNoise: return "\n" + noise_source() + std::string(kNoiseSource);
        case kOctaves: return std::string(kOctavesSource);
        case kFbm: return std::string(kFbmSource);
        case kTurbulence: return std::string(kTurbulenceSource);
        case kMarble: return std::string(kMarbleSource);
        case kWood: return std::string(kWoodSource);
        case kGranite: return std::string(kGraniteSource);
        case kImage:
            return std::string(kImageSource) +
                   std::string(lod == GlslImageLod::Computed ? kImageComputedSource : kImageGradientsSource);
        case kPieceCount: break;
    }
    return {};
}

// ---- The walk ---------------------------------------------------------------------------

std::string vec2_text(Vec2 v) { return "vec2(" + glsl_float(v.x) + ", " + glsl_float(v.y) + ")"; }
std::string vec3_text(const Vec3& v) {
    return "vec3(" + glsl_float(v.x) + ", " + glsl_float(v.y) + ", " + glsl_float(v.z) + ")";
}

bool is_glsl_identifier(std::string_view name) {
    if (name.empty() || name.size() > 64) return false;
    if (!(std::isalpha((unsigned char)name[0]) || name[0] == '_')) return false;
    for (char c : name)
        if (!(std::isalnum((unsigned char)c) || c == '_')) return false;
    return name.find("__") == std::string_view::npos;  // reserved in GLSL
}

int wrap_index(WrapMode mode) { return mode == WrapMode::Repeat ? 0 : mode == WrapMode::Clamp ? 1 : 2; }
int filter_index(TextureFilter f) { return f == TextureFilter::Nearest ? 0 : f == TextureFilter::Bilinear ? 1 : 2; }

class Emitter {
public:
    explicit Emitter(const GlslEmitOptions& options) : options_(options) {}

    // The id of the node's function, emitting it (and its inputs) on first sight.
    int visit(const TextureNode& node) {
        if (auto it = visited_.find(&node); it != visited_.end()) return it->second;
        const TextureNodeDescription d = node.description();
        if (d.kind == TextureNodeKind::Custom)
            throw GlslEmitError("a texture node of a class defined outside the texture library has no GLSL "
                                "(its description() is 'custom'); only the CPU can evaluate it");
        std::vector<int> in;
        for (const TextureNodeInput& input : d.inputs) {
            if (!input.node) throw GlslEmitError(std::string("a '") + std::string(texture_node_kind_name(d.kind)) +
                                                 "' node has no '" + std::string(input.name) + "' input");
            in.push_back(visit(*input.node));
        }
        std::string key_line;  // canonical: kind, parameters, then the inputs by id
        const std::string body = node_body(d, in, key_line);
        key_line += inputs_text(in);
        int id;
        if (auto it = id_of_key_.find(key_line); it != id_of_key_.end()) {
            id = it->second;  // structurally equal to a node already written
        } else {
            id = int(kinds_.size());
            id_of_key_.emplace(key_line, id);
            kinds_.push_back(d.kind);
            key_ += "#" + std::to_string(id) + " = " + key_line + "\n";
            nodes_ += "\nvec3 senca_node_" + std::to_string(id) + "(SencaShadingPoint p) {\n" + body + "}\n";
        }
        visited_.emplace(&node, id);
        return id;
    }

    GlslTextureProgram finish(std::span<const GlslTextureRoot> roots, const std::vector<int>& ids) {
        GlslTextureProgram program;
        std::string entries;
        for (size_t i = 0; i < roots.size(); ++i) {
            GlslTextureProgram::Entry e;
            e.name = roots[i].name;
            e.function = "senca_texture_" + e.name;
            e.scalar_function = e.function + "_scalar";
            e.node = ids[i];
            entries += "\nvec3 " + e.function + "(SencaShadingPoint p) { return " + call(e.node) + "; }\n";
            entries += "float " + e.scalar_function + "(SencaShadingPoint p) { return " + scalar(e.node) + "; }\n";
            key_ += e.name + " = #" + std::to_string(e.node) + "\n";
            program.entries.push_back(std::move(e));
        }
        // What else shapes the source: the image units and how images pick their level.
        key_ = "image units from " + std::to_string(options_.first_image_unit) +
               (options_.image_lod == GlslImageLod::Computed ? ", computed lod\n" : ", lod from gradients\n") + key_;
        std::string source = "// senca texture nodes (texture/glsl_emitter.h); key " + hash_text() + "\n";
        for (int piece = 0; piece < kPieceCount; ++piece)
            if (piece == kCommon || used_.count(Piece(piece))) source += piece_source(Piece(piece), options_.image_lod);
        source += ramps_;
        for (const GlslImageBinding& b : images_)
            source += "\nlayout(binding = " + std::to_string(b.unit) + ") uniform sampler2D " + b.uniform + ";";
        if (!images_.empty()) source += "\n";
        source += nodes_ + entries;
        program.source = std::move(source);
        program.key = key_;
        program.key_hash = hash(key_);
        program.images = images_;
        program.node_count = int(kinds_.size());
        return program;
    }

private:
    static uint64_t hash(std::string_view text) {
        uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bits
        for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
        return h;
    }
    std::string hash_text() const {
        char text[17];
        std::snprintf(text, sizeof text, "%016llx", (unsigned long long)hash(key_));
        return text;
    }

    static std::string call(int id) { return "senca_node_" + std::to_string(id) + "(p)"; }
    // evaluate_scalar of node `id`: the mean of its channels, or the grey value itself for an
    // image-alpha node, whose evaluate_scalar is the alpha (its colour the alpha thrice).
    std::string scalar(int id) const {
        if (kinds_[size_t(id)] == TextureNodeKind::ImageAlpha) return call(id) + ".x";
        return "senca_scalar(" + call(id) + ")";
    }

    void use(std::initializer_list<Piece> pieces) {
        for (Piece p : pieces) used_.insert(p);
    }

    // The uniform of an image (one per pyramid and sampler state), registered on first use.
    const GlslImageBinding& image_binding(const ImageTexture& texture) {
        const ImageSampler& s = texture.sampler();
        const auto key = std::make_tuple(&texture.pyramid(), int(s.wrap_u), int(s.wrap_v), int(s.filter), s.flip_v);
        if (auto it = image_index_.find(key); it != image_index_.end()) return images_[it->second];
        GlslImageBinding b{"senca_image_" + std::to_string(images_.size()), options_.first_image_unit + int(images_.size()),
                           texture, texture.pyramid().decoded_from()};
        image_index_.emplace(key, images_.size());
        images_.push_back(std::move(b));
        return images_.back();
    }

    // `vec3 senca_ramp_N(float t, float at[N], vec3 color[N])`: RampNode::at for N stops.
    std::string ramp_function(size_t n) {
        const std::string name = "senca_ramp_" + std::to_string(n);
        if (!ramp_sizes_.insert(n).second) return name;
        const std::string N = std::to_string(n);
        ramps_ += "\n// RampNode::at with " + N + (n == 1 ? " stop" : " stops") + ".\n";
        ramps_ += "vec3 " + name + "(float t, float at[" + N + "], vec3 color[" + N + "]) {\n";
        if (n == 1) {
            ramps_ += "    return color[0];\n}\n";
            return name;
        }
        ramps_ += "    if (!(t > at[0])) return color[0];\n"
                  "    if (t >= at[" + std::to_string(n - 1) + "]) return color[" + std::to_string(n - 1) + "];\n"
                  "    int hi = 1;  // the first stop above t (std::upper_bound)\n"
                  "    while (hi < " + std::to_string(n - 1) + " && !(t < at[hi])) ++hi;\n"
                  "    int lo = hi - 1;\n"
                  "    float span = at[hi] - at[lo];\n"
                  "    return span > 0.0 ? color[lo] + (color[hi] - color[lo]) * ((t - at[lo]) / span) : color[hi];\n"
                  "}\n";
        return name;
    }

    // a + (b - a) t, the weighted pattern's result, skipping the input the weight does not use
    // (PatternNode::evaluate).
    static std::string blend(const std::vector<int>& in) {
        return "    if (t <= 0.0) return " + call(in[0]) + ";\n    if (t >= 1.0) return " + call(in[1]) +
               ";\n    vec3 a = " + call(in[0]) + ";\n    return a + (" + call(in[1]) + " - a) * t;\n";
    }

    static std::string affine_rows(const UvAffine& a) {
        return vec3_text({a.m[0][0], a.m[0][1], a.m[0][2]}) + ", " + vec3_text({a.m[1][0], a.m[1][1], a.m[1][2]});
    }

    static std::string inputs_text(const std::vector<int>& in) {
        std::string s;
        for (int id : in) s += " #" + std::to_string(id);
        return s;
    }

    std::string node_body(const TextureNodeDescription& d, const std::vector<int>& in, std::string& key) {
        const std::string kind(texture_node_kind_name(d.kind));
        std::string body;
        std::visit(
            [&](const auto& parameters) {
                using P = std::decay_t<decltype(parameters)>;
                if constexpr (std::is_same_v<P, std::monostate>) {
                    key = kind;
                    if (d.kind == TextureNodeKind::Scale) {
                        body = "    return " + call(in[0]) + " * " + call(in[1]) + ";\n";
                    } else if (d.kind == TextureNodeKind::VertexColor) {
                        body = "    return p.vertex_color;\n";
                    } else if (d.kind == TextureNodeKind::Mix) {
                        body = "    float t = " + scalar(in[2]) + ";\n    vec3 a = " + call(in[0]) + ";\n    return a + (" +
                               call(in[1]) + " - a) * t;\n";
                    } else {
                        throw GlslEmitError("a '" + kind + "' node without parameters has no GLSL");
                    }
                } else if constexpr (std::is_same_v<P, ConstantParameters>) {
                    key = kind + " " + vec3_text(parameters.value);
                    body = "    return " + vec3_text(parameters.value) + ";\n";
                } else if constexpr (std::is_same_v<P, ImageParameters>) {
                    use({kAffine, kImage});
                    const GlslImageBinding& b = image_binding(parameters.texture);
                    const ImageSampler& s = parameters.texture.sampler();
                    const std::string rows = affine_rows(parameters.transform);
                    const std::string args = std::to_string(wrap_index(s.wrap_u)) + ", " + std::to_string(wrap_index(s.wrap_v)) +
                                             ", " + (s.flip_v ? "true" : "false") + ", " +
                                             std::to_string(filter_index(s.filter));
                    key = kind + " " + b.uniform + " (" + args + ") " + rows;
                    body = "    vec4 c = senca_image(" + b.uniform + ", senca_affine_point(p.uv, " + rows +
                           "), senca_affine_direction(p.duv_dx, " + rows + "), senca_affine_direction(p.duv_dy, " + rows +
                           "), " + args + ");\n";
                    body += d.kind == TextureNodeKind::ImageAlpha ? "    return vec3(c.w);\n" : "    return c.xyz;\n";
                } else if constexpr (std::is_same_v<P, Pattern2DParameters>) {
                    use({kAffine, kPulseTrain});
                    const std::string rows = affine_rows(parameters.transform.affine());
                    body = "    vec2 uv = senca_affine_point(p.uv, " + rows + ");\n    vec2 fw = senca_footprint_width(" +
                           "senca_affine_direction(p.duv_dx, " + rows + "), senca_affine_direction(p.duv_dy, " + rows +
                           "));\n";
                    std::string weight;
                    switch (parameters.kind) {
                        case PatternKind2D::Checker:
                            use({kChecker});
                            weight = "senca_checker(uv, fw)";
                            break;
                        case PatternKind2D::Stripes:
                            use({kStripes});
                            weight = parameters.along_v ? "senca_stripes(uv.y, " + glsl_float(parameters.width) + ", fw.y)"
                                                        : "senca_stripes(uv.x, " + glsl_float(parameters.width) + ", fw.x)";
                            break;
                        case PatternKind2D::Grid:
                            use({kGrid});
                            weight = "senca_grid(uv, " + glsl_float(parameters.width) + ", fw)";
                            break;
                        case PatternKind2D::Bricks:
                            use({kBricks});
                            weight = "senca_bricks(uv, " + vec2_text(parameters.bricks.brick_size) + ", " +
                                     glsl_float(parameters.bricks.mortar) + ", " + glsl_float(parameters.bricks.row_offset) +
                                     ", fw)";
                            break;
                    }
                    body += "    float t = " + weight + ";\n" + blend(in);
                    key = kind + " " + rows + " " + weight;
                } else if constexpr (std::is_same_v<P, SolidParameters>) {
                    use({kNoise, kOctaves});
                    const SolidTransform& x = parameters.transform;
                    body = "    vec3 q = p.object_position * " + vec3_text(x.scale) + " + " + vec3_text(x.offset) +
                           ";\n    float fw = p.object_footprint * " + glsl_float(x.footprint_scale()) + ";\n";
                    const auto octaves = [](const OctaveParameters& o) {
                        return std::to_string(o.octaves) + ", " + glsl_float(o.lacunarity) + ", " + glsl_float(o.gain);
                    };
                    std::string weight;
                    switch (parameters.kind) {
                        case SolidKind::Noise:
                            weight = "senca_clamp01(0.5 + 0.5 * senca_noise(q) * senca_octave_fade(fw))";
                            break;
                        case SolidKind::Fbm:
                            use({kFbm});
                            weight = "senca_clamp01(0.5 + 0.5 * senca_fbm(q, " + octaves(parameters.octaves) +
                                     ", fw) / senca_octave_amplitude_sum(" + std::to_string(parameters.octaves.octaves) +
                                     ", " + glsl_float(parameters.octaves.gain) + "))";
                            break;
                        case SolidKind::Turbulence:
                            use({kTurbulence});
                            weight = "senca_clamp01(senca_turbulence(q, " + octaves(parameters.octaves) +
                                     ", fw) / senca_octave_amplitude_sum(" + std::to_string(parameters.octaves.octaves) +
                                     ", " + glsl_float(parameters.octaves.gain) + "))";
                            break;
                        case SolidKind::Marble: {
                            use({kTurbulence, kMarble});
                            const MarbleParameters& m = parameters.marble;
                            weight = "senca_marble(q, " + glsl_float(m.frequency) + ", " + glsl_float(m.amount) + ", " +
                                     octaves(m.octaves) + ", fw)";
                            break;
                        }
                        case SolidKind::Wood: {
                            use({kFbm, kWood});
                            const WoodParameters& w = parameters.wood;
                            weight = "senca_wood(q, " + glsl_float(w.rings) + ", " + glsl_float(w.amount) + ", " +
                                     octaves(w.octaves) + ", fw)";
                            break;
                        }
                        case SolidKind::Granite: {
                            use({kTurbulence, kGranite});
                            const GraniteParameters& g = parameters.granite;
                            weight = "senca_granite(q, " + glsl_float(g.frequency) + ", " + glsl_float(g.threshold) + ", " +
                                     glsl_float(g.softness) + ", " + octaves(g.octaves) + ", fw)";
                            break;
                        }
                    }
                    body += "    float t = " + weight + ";\n" + blend(in);
                    key = kind + " " + vec3_text(x.scale) + " " + vec3_text(x.offset) + " " + weight;
                } else if constexpr (std::is_same_v<P, ChannelParameters>) {
                    const int c = parameters.channel;
                    if (c < 0 || c > 2) throw GlslEmitError("a channel node reads channel 0, 1 or 2, not " + std::to_string(c));
                    body = "    return vec3(" + call(in[0]) + (c == 0 ? ".x" : c == 1 ? ".y" : ".z") + ");\n";
                    key = kind + " " + std::to_string(c);
                } else if constexpr (std::is_same_v<P, RampParameters>) {
                    const std::vector<RampStop>& stops = parameters.stops;
                    if (stops.empty()) throw GlslEmitError("a ramp node needs at least one stop");
                    const std::string function = ramp_function(stops.size());
                    const std::string N = std::to_string(stops.size());
                    std::string at = "float[" + N + "](", color = "vec3[" + N + "](";
                    for (size_t i = 0; i < stops.size(); ++i) {
                        at += (i ? ", " : "") + glsl_float(stops[i].position);
                        color += (i ? ", " : "") + vec3_text(stops[i].color);
                    }
                    at += ")", color += ")";
                    body = "    return " + function + "(" + scalar(in[0]) + ", " + at + ", " + color + ");\n";
                    key = kind + " " + at + " " + color;
                }
            },
            d.parameters);
        return body;
    }

    GlslEmitOptions options_;
    std::unordered_map<const TextureNode*, int> visited_;
    std::map<std::string, int> id_of_key_;
    std::vector<TextureNodeKind> kinds_;
    std::set<Piece> used_;
    std::set<size_t> ramp_sizes_;
    std::map<std::tuple<const MipPyramid*, int, int, int, bool>, size_t> image_index_;
    std::vector<GlslImageBinding> images_;
    std::string key_, nodes_, ramps_;
};

}  // namespace

GlslTextureProgram emit_texture_glsl(std::span<const GlslTextureRoot> roots, const GlslEmitOptions& options) {
    std::set<std::string> names;
    for (const GlslTextureRoot& r : roots) {
        if (!is_glsl_identifier(r.name))
            throw GlslEmitError("'" + r.name + "' is not a GLSL identifier (letters, digits and single '_')");
        if (!names.insert(r.name).second) throw GlslEmitError("two texture roots are named '" + r.name + "'");
        if (!r.node) throw GlslEmitError("the texture root '" + r.name + "' has no node");
    }
    Emitter emitter(options);
    std::vector<int> ids;
    for (const GlslTextureRoot& r : roots) ids.push_back(emitter.visit(*r.node));
    return emitter.finish(roots, ids);
}

GlslTextureProgram emit_texture_glsl(const TextureNode& root, std::string_view name, const GlslEmitOptions& options) {
    const GlslTextureRoot roots[] = {{std::string(name), &root}};
    return emit_texture_glsl(roots, options);
}

std::string texture_glsl_fragment_shader(const GlslTextureProgram& program) {
    std::string s = "#version 450 core\n\n" + program.source;
    s += R"(
layout(location = 0) in vec2 senca_uv;
layout(location = 1) in vec3 senca_object_position;
layout(location = 0) out vec4 senca_color;

void main() {
    SencaShadingPoint p;
    p.uv = senca_uv;
    p.duv_dx = dFdx(senca_uv);
    p.duv_dy = dFdy(senca_uv);
    p.object_position = senca_object_position;
    p.object_footprint = max(length(dFdx(senca_object_position)), length(dFdy(senca_object_position)));
    p.vertex_color = vec3(1.0);
    vec3 c = vec3(0.0);
)";
    for (const auto& e : program.entries) s += "    c += " + e.function + "(p) * " + e.scalar_function + "(p);\n";
    s += "    senca_color = vec4(c, 1.0);\n}\n";
    return s;
}

std::string texture_glsl_compute_shader(const GlslTextureProgram& program, std::string_view entry) {
    const GlslTextureProgram::Entry* e = nullptr;
    for (const auto& candidate : program.entries)
        if (candidate.name == entry) e = &candidate;
    if (!e) throw GlslEmitError("the texture program has no entry '" + std::string(entry) + "'");
    std::string s = "#version 450 core\n\nlayout(local_size_x = 64) in;\n\n" + program.source;
    s += R"(
layout(std430, binding = 0) readonly buffer SencaPoints { float senca_points[]; };
layout(std430, binding = 1) writeonly buffer SencaColors { vec4 senca_colors[]; };
layout(location = 0) uniform uint senca_point_count;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= senca_point_count) return;
    uint b = i * )" + std::to_string(kGlslShadingPointFloats) + R"(u;
    SencaShadingPoint p;
    p.uv = vec2(senca_points[b], senca_points[b + 1u]);
    p.duv_dx = vec2(senca_points[b + 2u], senca_points[b + 3u]);
    p.duv_dy = vec2(senca_points[b + 4u], senca_points[b + 5u]);
    p.object_position = vec3(senca_points[b + 6u], senca_points[b + 7u], senca_points[b + 8u]);
    p.object_footprint = senca_points[b + 9u];
    p.vertex_color = vec3(senca_points[b + 10u], senca_points[b + 11u], senca_points[b + 12u]);
)";
    s += "    senca_colors[i] = vec4(" + e->function + "(p), " + e->scalar_function + "(p));\n}\n";
    return s;
}

std::vector<float> pack_glsl_shading_points(std::span<const ShadingPoint> points) {
    std::vector<float> out;
    out.reserve(points.size() * kGlslShadingPointFloats);
    for (const ShadingPoint& p : points) {
        const TextureLookup& l = p.lookup;
        out.insert(out.end(), {l.uv.x, l.uv.y, l.duv_dx.x, l.duv_dx.y, l.duv_dy.x, l.duv_dy.y, p.object_position.x,
                               p.object_position.y, p.object_position.z, p.object_footprint,
                               p.vertex_color.x, p.vertex_color.y, p.vertex_color.z});
    }
    return out;
}

}  // namespace senca
