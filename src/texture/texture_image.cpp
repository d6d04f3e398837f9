#include "texture/texture_image.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/image_file.h"

namespace senca {

namespace {

// One axis of the box reduction: out[j] = sum_i overlap([j r, (j + 1) r), [i, i + 1)) / r * in[i].
// `stride` steps between neighbours along the axis, `count` lines are reduced side by side.
struct AxisWeights {
    struct Tap {
        int source;
        float weight;
    };
    std::vector<std::vector<Tap>> taps;  // per destination texel
};

AxisWeights box_weights(int source_size, int destination_size) {
    AxisWeights w;
    w.taps.resize(size_t(destination_size));
    const double r = double(source_size) / double(destination_size);
    for (int j = 0; j < destination_size; ++j) {
        const double lo = j * r, hi = (j + 1) * r;
        for (int i = int(std::floor(lo)); i < int(std::ceil(hi)) && i < source_size; ++i) {
            const double overlap = std::min(hi, double(i + 1)) - std::max(lo, double(i));
            if (overlap > 1e-12) w.taps[size_t(j)].push_back({i, float(overlap / r)});
        }
    }
    return w;
}

TextureLevel reduce(const TextureLevel& src) {
    const int w = std::max(1, src.width / 2), h = std::max(1, src.height / 2);
    const AxisWeights wx = box_weights(src.width, w), wy = box_weights(src.height, h);
    // Rows first: src.width x src.height -> w x src.height.
    TextureLevel rows{w, src.height, std::vector<Vec4>(size_t(w) * size_t(src.height))};
    for (int y = 0; y < src.height; ++y)
        for (int x = 0; x < w; ++x) {
            Vec4 sum;
            for (const auto& tap : wx.taps[size_t(x)]) sum = sum + src.at(tap.source, y) * tap.weight;
            rows.texels[size_t(y) * size_t(w) + size_t(x)] = sum;
        }
    TextureLevel out{w, h, std::vector<Vec4>(size_t(w) * size_t(h))};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Vec4 sum;
            for (const auto& tap : wy.taps[size_t(y)]) sum = sum + rows.at(x, tap.source) * tap.weight;
            out.texels[size_t(y) * size_t(w) + size_t(x)] = sum;
        }
    return out;
}

Vec4 lerp4(const Vec4& a, const Vec4& b, float t) { return a + (b - a) * t; }

// The coordinate moved by whole periods of its wrap mode (1 for repeat, 2 for mirror) into
// a small range, so far-off or huge coordinates address the same texels without overflowing
// the integer texel index; a clamped one only needs to stay just outside [0, 1]. NaN reads 0.
float reduce_coordinate(float c, WrapMode mode) {
    if (!std::isfinite(c)) return 0.0f;
    switch (mode) {
        case WrapMode::Repeat: return c - std::floor(c);
        case WrapMode::Mirror: return c - 2.0f * std::floor(0.5f * c);
        case WrapMode::Clamp: return std::clamp(c, -1.0f, 2.0f);
    }
    return c;
}

}  // namespace

int wrap_texel(int i, int size, WrapMode mode) {
    switch (mode) {
        case WrapMode::Repeat: {
            const int m = i % size;
            return m < 0 ? m + size : m;
        }
        case WrapMode::Clamp: return std::clamp(i, 0, size - 1);
        case WrapMode::Mirror: {
            // Period 2 size: texels 0..size-1, then size-1..0 (GL_MIRRORED_REPEAT).
            int m = i % (2 * size);
            if (m < 0) m += 2 * size;
            return m < size ? m : 2 * size - 1 - m;
        }
    }
    return 0;
}

MipPyramid::MipPyramid(const Image& image, const std::vector<float>* alpha, std::optional<TextureColorSpace> decoded_from)
    : decoded_from_(decoded_from) {
    if (image.width < 1 || image.height < 1) throw InputError("an image texture needs at least one texel");
    TextureLevel base{image.width, image.height, std::vector<Vec4>(image.pixels.size())};
    for (size_t i = 0; i < image.pixels.size(); ++i)
        base.texels[i] = Vec4(image.pixels[i], alpha && i < alpha->size() ? (*alpha)[i] : 1.0f);
    levels_.push_back(std::move(base));
    build();
}

MipPyramid::MipPyramid(TextureLevel base) {
    if (base.width < 1 || base.height < 1 || base.texels.size() != size_t(base.width) * size_t(base.height))
        throw InputError("an image texture needs width x height texels");
    levels_.push_back(std::move(base));
    build();
}

void MipPyramid::build() {
    while (levels_.back().width > 1 || levels_.back().height > 1) levels_.push_back(reduce(levels_.back()));
}

ImageTexture::ImageTexture(std::shared_ptr<const MipPyramid> pyramid, ImageSampler sampler)
    : pyramid_(std::move(pyramid)), sampler_(sampler) {}

Vec4 ImageTexture::nearest(const TextureLevel& level, Vec2 uv) const {
    // OpenGL 4.6 eq. 8.9: i = floor(u w), the texel whose [i, i + 1) holds u w.
    const float s = reduce_coordinate(uv.x, sampler_.wrap_u);
    const float t = reduce_coordinate(sampler_.flip_v ? uv.y : 1.0f - uv.y, sampler_.wrap_v);  // rows run down
    const int i = wrap_texel(int(std::floor(s * float(level.width))), level.width, sampler_.wrap_u);
    const int j = wrap_texel(int(std::floor(t * float(level.height))), level.height, sampler_.wrap_v);
    return level.at(i, j);
}

Vec4 ImageTexture::bilinear(const TextureLevel& level, Vec2 uv) const {
    // OpenGL 4.6 eq. 8.10-8.11: i0 = floor(u w - 1/2), weights from the fraction.
    const float s = reduce_coordinate(uv.x, sampler_.wrap_u);
    const float t = reduce_coordinate(sampler_.flip_v ? uv.y : 1.0f - uv.y, sampler_.wrap_v);
    const float x = s * float(level.width) - 0.5f, y = t * float(level.height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float a = x - fx, b = y - fy;
    const int i0 = wrap_texel(int(fx), level.width, sampler_.wrap_u);
    const int i1 = wrap_texel(int(fx) + 1, level.width, sampler_.wrap_u);
    const int j0 = wrap_texel(int(fy), level.height, sampler_.wrap_v);
    const int j1 = wrap_texel(int(fy) + 1, level.height, sampler_.wrap_v);
    return lerp4(lerp4(level.at(i0, j0), level.at(i1, j0), a), lerp4(level.at(i0, j1), level.at(i1, j1), a), b);
}

float ImageTexture::level_of_detail(const TextureLookup& lookup) const {
    const float w = float(pyramid_->width()), h = float(pyramid_->height());
    const float dx = std::hypot(lookup.duv_dx.x * w, lookup.duv_dx.y * h);
    const float dy = std::hypot(lookup.duv_dy.x * w, lookup.duv_dy.y * h);
    const float rho = std::max(dx, dy);
    if (!(rho > 1.0f)) return 0.0f;  // magnification (or no footprint): the base level
    return std::min(std::log2(rho), float(pyramid_->levels() - 1));
}

Vec4 ImageTexture::sample_level(Vec2 uv, float level) const {
    const float lod = std::clamp(level, 0.0f, float(pyramid_->levels() - 1));
    if (sampler_.filter == TextureFilter::Nearest) return nearest(pyramid_->level(int(std::lround(lod))), uv);
    const int k0 = int(std::floor(lod));
    const float f = lod - float(k0);
    const Vec4 c0 = bilinear(pyramid_->level(k0), uv);
    if (f == 0.0f) return c0;
    return lerp4(c0, bilinear(pyramid_->level(k0 + 1), uv), f);
}

Vec4 ImageTexture::sample(const TextureLookup& lookup) const {
    switch (sampler_.filter) {
        case TextureFilter::Nearest: return nearest(pyramid_->level(0), lookup.uv);
        case TextureFilter::Bilinear: return bilinear(pyramid_->level(0), lookup.uv);
        case TextureFilter::Trilinear: return sample_level(lookup.uv, level_of_detail(lookup));
    }
    return {};
}

std::shared_ptr<const MipPyramid> load_mip_pyramid(const std::string& path, TextureColorSpace space) {
    const Image image = read_image(path, space == TextureColorSpace::Srgb ? OutputEncoding::Srgb : OutputEncoding::Linear);
    return std::make_shared<const MipPyramid>(image, nullptr, space);
}

}  // namespace senca
