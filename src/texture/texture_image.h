// Image textures: float RGBA texels, a mip pyramid, wrap modes and OpenGL's filters.
//
// Coordinates follow OpenGL (4.6 core profile, section 8.14): texel i of a level of width w
// has its centre at u = (i + 0.5) / w. v runs up: v = 0 is the image's bottom row and v = 1
// its top, as OBJ's vt and OpenGL with a bottom-up image expect; glTF's v runs down, for
// which ImageSampler::flip_v is true.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/math.h"
#include "texture/lookup.h"

namespace senca {

// What happens outside [0, 1]: OpenGL's GL_REPEAT, GL_CLAMP_TO_EDGE and GL_MIRRORED_REPEAT.
enum class WrapMode { Repeat, Clamp, Mirror };

// GL_NEAREST and GL_LINEAR on the base level, and GL_LINEAR_MIPMAP_LINEAR over the pyramid.
enum class TextureFilter { Nearest, Bilinear, Trilinear };

// What the texels of an 8-bit file mean: colour is sRGB-encoded and decoded to linear; data
// (normals, heights, masks) is taken as it is, code / 255. Float (EXR) files are linear either way.
enum class TextureColorSpace { Srgb, Linear };

// One level of the pyramid: RGBA, row-major, row 0 at the top (as in Image).
struct TextureLevel {
    int width = 0;
    int height = 0;
    std::vector<Vec4> texels;
    const Vec4& at(int x, int y) const { return texels[size_t(y) * size_t(width) + size_t(x)]; }
};

// The mip pyramid of an image, built once and shared by every sampler of the same file.
// Level k + 1 has max(1, floor(size_k / 2)) texels per side, a box filter of level k over
// exactly its area: destination texel j covers the source interval [j r, (j + 1) r) with
// r = size_k / size_k+1, and each source texel weighs its overlap with it / r. At even sizes
// that is 2x2 texels of weight 1/4; at odd sizes three texels per axis with uneven weights
// (e.g. 5 -> 2: 0.4, 0.4, 0.2 and 0.2, 0.4, 0.4). Every level keeps the image's mean. Applied
// separably (rows, then columns).
class MipPyramid {
public:
    // alpha, when given, has the image's size; otherwise alpha is 1. decoded_from: the colour
    // space the file's codes were decoded from, when known (a GPU backend lists it).
    explicit MipPyramid(const Image& image, const std::vector<float>* alpha = nullptr,
                        std::optional<TextureColorSpace> decoded_from = std::nullopt);
    explicit MipPyramid(TextureLevel base);

    int levels() const { return int(levels_.size()); }
    const TextureLevel& level(int k) const { return levels_[size_t(k)]; }
    int width() const { return levels_.front().width; }
    int height() const { return levels_.front().height; }
    std::optional<TextureColorSpace> decoded_from() const { return decoded_from_; }

private:
    void build();
    std::vector<TextureLevel> levels_;
    std::optional<TextureColorSpace> decoded_from_;
};

// How a pyramid is read.
struct ImageSampler {
    WrapMode wrap_u = WrapMode::Repeat;
    WrapMode wrap_v = WrapMode::Repeat;
    TextureFilter filter = TextureFilter::Trilinear;
    bool flip_v = false;  // v runs down (glTF, DirectX) instead of up (OBJ, OpenGL)
};

// An image texture: a shared pyramid and the sampler that reads it.
class ImageTexture {
public:
    ImageTexture(std::shared_ptr<const MipPyramid> pyramid, ImageSampler sampler);

    // Filtered by the sampler's filter; trilinear picks the level of detail from the
    // derivatives (level_of_detail).
    Vec4 sample(const TextureLookup& lookup) const;
    // Bilinear at a fractional level: floor and ceil levels blended linearly (level clamped
    // to [0, levels - 1]); the nearest filter picks the nearest texel of the nearest level.
    Vec4 sample_level(Vec2 uv, float level) const;

    // OpenGL 4.6 eq. 8.7-8.8 (isotropic): rho = max(|d(u,v)/dx|, |d(u,v)/dy|) measured in
    // texels of the base level, lambda = log2(rho), clamped to [0, levels - 1].
    float level_of_detail(const TextureLookup& lookup) const;

    const MipPyramid& pyramid() const { return *pyramid_; }
    const ImageSampler& sampler() const { return sampler_; }

private:
    Vec4 nearest(const TextureLevel& level, Vec2 uv) const;
    Vec4 bilinear(const TextureLevel& level, Vec2 uv) const;
    std::shared_ptr<const MipPyramid> pyramid_;
    ImageSampler sampler_;
};

// A texel index under a wrap mode for a level `size` texels wide (OpenGL 4.6 table 8.20).
int wrap_texel(int i, int size, WrapMode mode);

// Reads an image file (anything read_image reads) into a pyramid; 8-bit files are decoded by
// the colour space. InputError when the file cannot be read.
std::shared_ptr<const MipPyramid> load_mip_pyramid(const std::string& path, TextureColorSpace space);

}  // namespace senca
