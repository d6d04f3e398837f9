#include "trace/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace senca::trace {
namespace {

constexpr double kSigmaPx = GaussianFilter::kSigma, kRadiusPx = GaussianFilter::kRadius;
const double kFloor = std::exp(-kRadiusPx * kRadiusPx / (2 * kSigmaPx * kSigmaPx));  // g's Gaussian at the radius
const double kErfScale = 1.0 / (kSigmaPx * std::sqrt(2.0));
const double kErfAtMinusRadius = std::erf(-kRadiusPx * kErfScale);

}  // namespace

double GaussianFilter::value(double d) {
    if (!(std::abs(d) < kRadiusPx)) return 0.0;
    return std::max(0.0, std::exp(-d * d / (2 * kSigmaPx * kSigmaPx)) - kFloor);
}

// The integral of exp(-t^2 / (2 sigma^2)) from -r to x is sigma sqrt(pi/2) (erf(x / (sigma sqrt 2))
// - erf(-r / (sigma sqrt 2))); the subtracted constant contributes -floor (x + r).
double GaussianFilter::cdf(double x) {
    x = std::clamp(x, -kRadiusPx, kRadiusPx);
    const double gauss = kSigmaPx * std::sqrt(std::numbers::pi / 2.0) * (std::erf(x * kErfScale) - kErfAtMinusRadius);
    return gauss - kFloor * (x + kRadiusPx);
}

namespace {

// Newton's method on cdf(x) = target (cdf' = g > 0 inside), starting at x and kept in the
// bracket [lo, hi] that holds the root by bisecting whenever a step would leave it.
double solve_cdf(double target, double lo, double hi, double x) {
    for (int i = 0; i < 40; ++i) {
        const double f = GaussianFilter::cdf(x) - target;
        if (std::abs(f) < 1e-9) break;  // of a total of 1.2: far below a float's resolution of x
        if (f > 0) hi = x;
        else lo = x;
        const double slope = GaussianFilter::value(x);
        double next = slope > 0 ? x - f / slope : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (next == x) break;
        x = next;
    }
    return x;
}

// The inverse CDF at u = i / kTableSize, solved once: a sample starts from the linear
// interpolation between two entries (which bracket it, the CDF being monotone) and needs one
// or two Newton steps instead of a dozen from the median.
constexpr int kTableSize = 256;
struct InverseCdfTable {
    double x[kTableSize + 1];
    InverseCdfTable() {
        const double total = GaussianFilter::cdf(kRadiusPx);
        x[0] = -kRadiusPx;
        x[kTableSize] = kRadiusPx;
        for (int i = 1; i < kTableSize; ++i) x[i] = solve_cdf(total * i / kTableSize, -kRadiusPx, kRadiusPx, 0.0);
    }
};

}  // namespace

float GaussianFilter::sample(float u) {
    static const InverseCdfTable table;
    static const double total = cdf(kRadiusPx);
    const double t = double(std::clamp(u, 0.0f, 1.0f)) * kTableSize;
    const int i = std::min(int(t), kTableSize - 1);
    const double lo = table.x[i], hi = table.x[i + 1];
    return float(solve_cdf(t / kTableSize * total, lo, hi, lo + (hi - lo) * (t - i)));
}

Vec2 filter_offset(PixelFilter filter, Vec2 u) {
    switch (filter) {
        case PixelFilter::Gaussian: return {GaussianFilter::sample(u.x), GaussianFilter::sample(u.y)};
        case PixelFilter::Box: break;
    }
    return {u.x - 0.5f, u.y - 0.5f};
}

}  // namespace senca::trace
