// Pixel reconstruction filters for the path tracer, by filter importance sampling (Ernst,
// Stamminger, Greiner 2006, "Filter Importance Sampling"; PBRT 4th ed., section 8.8.3): each
// camera sample's offset from its pixel's centre is drawn with density proportional to the
// filter, and the pixel is the plain mean of its own samples. Every sample counts for one
// pixel only, so pixels stay independent of each other and of the order they are rendered in.
//
// - box: uniform over the pixel's square [x, x+1) x [y, y+1) (one pixel wide).
// - gaussian: the separable g(dx) g(dy) with g(d) = exp(-d^2 / (2 sigma^2)) - exp(-r^2 / (2 sigma^2))
//   for |d| < r, sigma = 0.5 px, radius r = 1.5 px = 3 sigma: a Gaussian less its value at the
//   radius, so it falls to 0 there without a step (PBRT 3rd ed., section 7.8.1). Each axis is
//   sampled exactly, by Newton's method on its CDF (written with erf) from a table of its inverse.
#pragma once

#include "core/math.h"

namespace senca::trace {

enum class PixelFilter { Box, Gaussian };

struct GaussianFilter {
    static constexpr float kSigma = 0.5f;
    static constexpr float kRadius = 1.5f;

    // g(d), the 1-D filter (0 outside (-r, r)).
    static double value(double d);
    // The integral of g over (-r, x].
    static double cdf(double x);
    // The offset d in (-r, r) whose CDF is u times the whole integral, u in [0, 1).
    static float sample(float u);
};

// The offset from a pixel's centre of a sample drawn by the filter from uniform u in [0, 1)^2.
Vec2 filter_offset(PixelFilter filter, Vec2 u);

}  // namespace senca::trace
