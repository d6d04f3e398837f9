#include "raster/resolve.h"

#include <algorithm>

#include "shading/environment_map.h"

namespace senca::raster {

namespace {

// Fog, and each pixel the mean of its samples; outside the touched rectangle, the background.
template <int kSamples>
void resolve_tile_of(const Frame& frame, const TileRect& rect, const TileBuffers& buffer, RenderOutput& output) {
    const Color background = frame.scene.output.background;
    const float inv_samples = 1.0f / float(kSamples);
    const int tile_w = rect.x1 - rect.x0 + 1, tile_h = rect.y1 - rect.y0 + 1;
    // With an [environment], the background is the sky along each sample's camera ray.
    const EnvironmentMap* sky = frame.scene.environment ? frame.environment : nullptr;
    const CameraRays rays(frame.scene.camera, frame.width, frame.height);
    auto background_at = [&](int px, int py, int i) {
        if (!sky) return background;
        const SampleOffset& o = frame.pattern.offsets[size_t(i)];
        return sky->radiance(rays.direction(float(px) + float(o.x) * (1.0f / kSubpixelScale),
                                            float(py) + float(o.y) * (1.0f / kSubpixelScale)));
    };
    auto fill_background = [&](int py, int lx_begin, int lx_end) {
        if (lx_begin >= lx_end) return;
        if (sky) {
            for (int lx = lx_begin; lx < lx_end; ++lx) {
                Color sum;
                for (int i = 0; i < kSamples; ++i) sum += background_at(rect.x0 + lx, py, i);
                output.color.at(rect.x0 + lx, py) = sum * inv_samples;
            }
        } else {
            std::fill_n(&output.color.at(rect.x0 + lx_begin, py), lx_end - lx_begin, background);
        }
        if (frame.passes) {
            for (Image* pass : {&output.ambient, &output.diffuse, &output.specular, &output.emission, &output.reflection})
                std::fill_n(&pass->at(rect.x0 + lx_begin, py), lx_end - lx_begin, Color{});
            // Nothing drawn: the pixel is all background.
            std::copy_n(&output.color.at(rect.x0 + lx_begin, py), lx_end - lx_begin,
                        &output.background.at(rect.x0 + lx_begin, py));
        }
    };
    for (int ly = 0; ly < tile_h; ++ly) {
        const int py = rect.y0 + ly;
        if (ly < buffer.touched_y0 || ly > buffer.touched_y1) {
            fill_background(py, 0, tile_w);
            continue;
        }
        fill_background(py, 0, buffer.touched_x0);
        fill_background(py, buffer.touched_x1 + 1, tile_w);
        int lx = buffer.touched_x0;
#if defined(__AVX2__)
        if constexpr (kSamples == 1) {
            // The commonest case (one sample, a plain background, no fog, no passes) a
            // register's worth of pixels at a time: the loop below's operations lane by lane.
            // (With AVX2 only: on SSE's registers the selects go lane by lane.)
            if (!sky && !frame.needs_position && !frame.passes) {
                // The background's channels on every lane, as they are (no 0 + x, which turns -0 to +0).
                auto every_lane = [](float v) {
                    float lanes[kLanes];
                    std::fill_n(lanes, kLanes, v);
                    FloatLanes r;
                    __builtin_memcpy(&r, lanes, sizeof r);
                    return r;
                };
                const FloatLanes back[3] = {every_lane(background.x), every_lane(background.y), every_lane(background.z)};
                for (; lx + kLanes - 1 <= buffer.touched_x1; lx += kLanes) {
                    const uint32_t at = uint32_t(ly) * kTileSize + uint32_t(lx);
                    MaskLanes covered;
                    for (int i = 0; i < kLanes; ++i) covered[i] = buffer.triangle[at + uint32_t(i)] == kNoTriangle ? 0 : -1;
                    const Vec3Of<FloatLanes> lit = load_interleaved3(&buffer.color[at].x);
                    // sum = 0 + (the colour or the background), times 1 / samples.
                    const Vec3Of<FloatLanes> pixel{(FloatLanes{} + (covered ? lit.x : back[0])) * inv_samples,
                                                   (FloatLanes{} + (covered ? lit.y : back[1])) * inv_samples,
                                                   (FloatLanes{} + (covered ? lit.z : back[2])) * inv_samples};
                    store_interleaved3(pixel, &output.color.at(rect.x0 + lx, py).x);
                }
            }
        }
#endif
        for (; lx <= buffer.touched_x1; ++lx) {
            const int px = rect.x0 + lx;
            const uint32_t base = (uint32_t(ly) * kTileSize + uint32_t(lx)) * uint32_t(kSamples);
            Color sum, background_sum;
            for (int i = 0; i < kSamples; ++i) {
                const uint32_t at = base + uint32_t(i);
                if (buffer.triangle[at] == kNoTriangle) {
                    const Color b = background_at(px, py, i);
                    sum += b;
                    background_sum += b;
                    continue;
                }
                sum += frame.needs_position ? frame.fog.apply(buffer.color[at], buffer.position[at]) : buffer.color[at];
            }
            output.color.at(px, py) = sum * inv_samples;
            if (!frame.passes) continue;
            LightingTerms terms_sum;
            for (int i = 0; i < kSamples; ++i) {
                const uint32_t at = base + uint32_t(i);
                if (buffer.triangle[at] == kNoTriangle) continue;
                const LightingTerms& terms = buffer.terms[at];
                terms_sum.emission += terms.emission;
                terms_sum.ambient += terms.ambient;
                terms_sum.diffuse += terms.diffuse;
                terms_sum.specular += terms.specular;
                terms_sum.reflection += terms.reflection;
            }
            output.ambient.at(px, py) = terms_sum.ambient * inv_samples;
            output.diffuse.at(px, py) = terms_sum.diffuse * inv_samples;
            output.specular.at(px, py) = terms_sum.specular * inv_samples;
            output.emission.at(px, py) = terms_sum.emission * inv_samples;
            output.reflection.at(px, py) = terms_sum.reflection * inv_samples;
            output.background.at(px, py) = background_sum * inv_samples;
        }
    }
}

}  // namespace

void resolve_tile(const Frame& frame, const TileRect& rect, const TileBuffers& buffer, RenderOutput& output) {
    // The sample count fixed at compile time, so the per-sample loops unroll.
    switch (frame.samples) {
        case 1: resolve_tile_of<1>(frame, rect, buffer, output); break;
        case 4: resolve_tile_of<4>(frame, rect, buffer, output); break;
        default: resolve_tile_of<16>(frame, rect, buffer, output); break;
    }
}

}  // namespace senca::raster
