// What one frame is asked for and what it gives back, the same for every backend
// (render/renderer.h): the Scene carries the camera, the image size, the samples and the output
// transform; these carry how the frame is made (threads, passes, progress) and its images.
#pragma once

#include <cstddef>
#include <functional>

#include "core/image.h"

namespace senca {

struct RenderOptions {
    int threads = 0;      // 0: one per core
    bool passes = false;  // also produce the ambient, diffuse, specular and emission images
    // Small triangles take the block path (every sample of a 4x4-pixel block tested at once);
    // false sends every triangle through the general scan, which covers the same samples.
    bool block_path = true;
    // Triangles are set up a SIMD register's worth at a time where a group allows it; false
    // sets every triangle up alone, which makes the same records.
    bool lane_setup = true;
    // Called from worker threads with the fraction of tiles done; must be thread-safe.
    std::function<void(float)> progress;
};

// Where a frame's time went, for benchmarks and profiles.
struct RenderStats {
    double shadow_ms = 0;  // drawing the shadow maps
    double vertex_ms = 0;  // transform, outcodes, Gouraud lighting
    double setup_ms = 0;   // clipping, snapping, culling, flat lighting, binning
    double tiles_ms = 0;   // coverage, depth, shading, resolve
    size_t screen_triangles = 0;  // triangles that reached the tiles (after culling, clipping, and
                                  // dropping tiny ones that cover no sample)
    // The GL backend: the frame's GPU time by timer queries (0 elsewhere), and the read-back.
    double gpu_ms = 0;
    double readback_ms = 0;
    // The rasterizer: the SIMD path that drew the frame (core/simd_path.h), null elsewhere.
    const char* simd_path = nullptr;
};

struct RenderOutput {
    Image color;  // linear, fogged, the background where nothing was drawn
    // With RenderOptions::passes: the lighting terms alone, unclamped and unfogged.
    Image ambient, diffuse, specular, emission;
    RenderStats stats;
    Image reflection, background;  // with passes: the mirrored environment (unfogged), the background alone
};

// With RenderOptions::passes the output's term images add up to the image:
//   color = ambient + diffuse + specular + emission + reflection + background
// per pixel (to float rounding: the image is the mean of each sample's sum, the passes the sums
// of each term's mean) where fog is off and the classic clamp is off. The terms are the lighting
// model's (shading/lighting.h; reflection: the environment as the material mirrors it, already
// weighted), averaged over the pixel's samples that a triangle covers; background is the
// background (or the sky along the sample's camera ray) averaged over the pixel's samples that no
// triangle covers. The passes are never clamped and never fogged: with clamp = true the image
// clamps each sample's sum (each vertex's, for Gouraud) to [0, 1], and with fog each covered
// sample's clamped sum c becomes f c + (1 - f) fog colour, so there the image differs from the
// sum of the passes by exactly those steps; the background is not fogged in the image either.


}  // namespace senca
