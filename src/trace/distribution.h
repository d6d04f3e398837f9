// Piecewise-constant distributions for importance sampling by inversion of the CDF
// (Pharr, Jakob, Humphreys, PBRT 3rd ed., sections 13.3.1 and 13.6.7).
//
// Distribution1D: a non-negative function tabulated on n equal cells of [0, 1), f_i on
// [i/n, (i+1)/n). Its density is p(x) = f_i / I with I = (1/n) sum f_i, the CDF is
// piecewise linear, and a uniform u maps to x = (i + (u - cdf_i) / (cdf_{i+1} - cdf_i)) / n.
//
// Distribution2D: f(u, v) on an nu x nv grid (row-major, v the row). v is drawn from the
// marginal density p(v) = (integral of f over u) / I, then u from the row's conditional
// density p(u | v) = f(u, v) / (integral of f over u); their product is p(u, v) = f(u, v) / I.
//
// A function that is zero everywhere gives the uniform density, so sampling never fails;
// callers check integral() > 0 to know whether there is anything to sample.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/math.h"

namespace senca::trace {

class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(std::vector<float> f) : function_(std::move(f)), cdf_(function_.size() + 1) {
        const size_t n = function_.size();
        // Accumulated in double: a 8192-cell row of very different values keeps its small cells.
        double running = 0;
        std::vector<double> sums(n + 1, 0.0);
        for (size_t i = 0; i < n; ++i) {
            running += double(std::max(0.0f, function_[i])) / double(n);
            sums[i + 1] = running;
        }
        integral_ = float(running);
        for (size_t i = 1; i <= n; ++i) cdf_[i] = running > 0 ? float(sums[i] / running) : float(i) / float(n);
        cdf_[n] = 1.0f;
    }

    size_t size() const { return function_.size(); }
    float integral() const { return integral_; }
    float value(size_t i) const { return function_[i]; }

    // x in [0, 1) with density pdf(x); `cell` receives the cell it lies in.
    float sample(float u, float* pdf, size_t* cell) const {
        // The last CDF entry <= u: cells of zero width (f_i = 0) are never chosen.
        const size_t n = function_.size();
        const size_t i = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
        const size_t k = std::clamp<size_t>(i == 0 ? 0 : i - 1, 0, n - 1);
        *cell = k;
        const float width = cdf_[k + 1] - cdf_[k];
        float t = width > 0 ? (u - cdf_[k]) / width : 0.0f;
        t = std::clamp(t, 0.0f, 1.0f);
        *pdf = density(k);
        // Keep x < 1 and inside cell k despite rounding.
        const float x = (float(k) + t) / float(n);
        return std::min(x, std::nextafter((float(k) + 1.0f) / float(n), 0.0f));
    }

    // The density of cell i: f_i / I (1 for an all-zero function, the uniform fallback).
    float density(size_t i) const {
        return integral_ > 0 ? std::max(0.0f, function_[i]) / integral_ : 1.0f;
    }
    // The cell of x in [0, 1].
    size_t cell_of(float x) const {
        const size_t n = function_.size();
        return std::min(size_t(std::max(0.0f, x) * float(n)), n - 1);
    }

private:
    std::vector<float> function_;
    std::vector<float> cdf_;  // n + 1 entries, 0 .. 1
    float integral_ = 0;
};

class Distribution2D {
public:
    Distribution2D() = default;
    // f has nu * nv values, row v at f[v * nu .. v * nu + nu - 1].
    Distribution2D(const std::vector<float>& f, size_t nu, size_t nv) : nu_(nu), nv_(nv) {
        conditional_.reserve(nv);
        std::vector<float> row_integrals(nv);
        for (size_t v = 0; v < nv; ++v) {
            conditional_.emplace_back(std::vector<float>(f.begin() + long(v * nu), f.begin() + long((v + 1) * nu)));
            row_integrals[v] = conditional_.back().integral();
        }
        marginal_ = Distribution1D(std::move(row_integrals));
    }

    size_t width() const { return nu_; }
    size_t height() const { return nv_; }
    float integral() const { return marginal_.integral(); }

    // (u, v) in [0, 1)^2 with density pdf(u, v) = f / I on the unit square.
    Vec2 sample(Vec2 random, float* pdf) const {
        float pdf_v = 0, pdf_u = 0;
        size_t row = 0, column = 0;
        const float v = marginal_.sample(random.y, &pdf_v, &row);
        const float u = conditional_[row].sample(random.x, &pdf_u, &column);
        *pdf = pdf_u * pdf_v;
        return {u, v};
    }

    // The density at (u, v) in [0, 1]^2: f(cell) / I.
    float pdf(Vec2 uv) const {
        const size_t row = marginal_.cell_of(uv.y);
        const Distribution1D& conditional = conditional_[row];
        return conditional.density(conditional.cell_of(uv.x)) * marginal_.density(row);
    }

private:
    size_t nu_ = 0, nv_ = 0;
    std::vector<Distribution1D> conditional_;  // one per row, over u
    Distribution1D marginal_;                  // over rows
};

}  // namespace senca::trace
