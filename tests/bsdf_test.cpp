// The path tracer's BSDFs and sampling routines against numbers: reciprocity, energy (two
// independent albedo estimators), sampling against the pdf (chi-square), the delta lobes'
// directions and throughputs, and NaN-freedom at the edges of the domain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "trace/bsdf.h"
#include "trace/sampling.h"

using namespace senca;
using namespace senca::trace;

namespace {

// Uniform in [0, 1): 24 random bits, so never 1 (std::uniform_real_distribution<float> may be).
struct Rng {
    std::mt19937 engine;
    explicit Rng(std::uint32_t seed) : engine(seed) {}
    float next() { return static_cast<float>(engine() >> 8) * 0x1p-24f; }
    Vec2 next2() { return {next(), next()}; }
};

Vec3 spherical(float theta, float phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

bool finite(const Color& c) { return is_finite(c); }

// Relative comparison with an absolute floor for values near zero.
bool close_rel(float a, float b, float rel, float abs_floor = 1e-30f) {
    return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + abs_floor;
}

struct Named {
    std::string name;
    Bsdf bsdf;
};

Bsdf lambert(Color pd) {
    Bsdf b;
    b.type = BsdfType::Lambert;
    b.diffuse = pd;
    return b;
}
Bsdf phong(Color pd, Color ps, float n) {
    Bsdf b;
    b.type = BsdfType::Phong;
    b.diffuse = pd;
    b.specular = ps;
    b.exponent = n;
    return b;
}
Bsdf conductor(Color f0, float roughness) {
    Bsdf b;
    b.type = BsdfType::GgxConductor;
    b.specular = f0;
    b.roughness = roughness;
    return b;
}
Bsdf plastic(Color pd, Color f0, float roughness) {
    Bsdf b;
    b.type = BsdfType::GgxPlastic;
    b.diffuse = pd;
    b.specular = f0;
    b.roughness = roughness;
    return b;
}
Bsdf oren_nayar(Color pd, float sigma) {
    Bsdf b;
    b.type = BsdfType::OrenNayar;
    b.diffuse = pd;
    b.roughness = sigma;
    return b;
}
Bsdf mirror(Color r) {
    Bsdf b;
    b.type = BsdfType::Mirror;
    b.specular = r;
    return b;
}
Bsdf dielectric(float eta) {
    Bsdf b;
    b.type = BsdfType::Dielectric;
    b.eta = eta;
    return b;
}

// The non-delta BSDFs the statistical tests cover, with colours whose channels differ.
std::vector<Named> non_delta_bsdfs() {
    std::vector<Named> v;
    v.push_back({"lambert", lambert({0.9f, 0.5f, 0.2f})});
    for (float sigma : {0.0f, 0.3f, 1.0f})
        v.push_back({"oren-nayar sigma=" + std::to_string(sigma), oren_nayar({0.9f, 0.5f, 0.2f}, sigma)});
    for (float n : {0.0f, 1.0f, 20.0f, 200.0f})
        v.push_back({"phong n=" + std::to_string(n), phong({0.3f, 0.2f, 0.1f}, {0.6f, 0.7f, 0.8f}, n)});
    for (float r : {0.0f, 0.1f, 0.5f, 1.0f}) {
        v.push_back({"conductor r=" + std::to_string(r), conductor({0.95f, 0.64f, 0.54f}, r)});
        v.push_back({"plastic r=" + std::to_string(r), plastic({0.5f, 0.3f, 0.1f}, {0.04f, 0.04f, 0.04f}, r)});
    }
    return v;
}

// ---- Chi-square machinery -----------------------------------------------------------------

// Bins on the sphere in a frame around a lobe axis a: theta' (angle from a) through
// x = theta' / (theta' + w), w the lobe's angular width, so a narrow peak spreads over the
// x bins instead of landing in one; phi' uniform. Bins are fixed before sampling, so the
// chi-square test is valid for any such choice.
struct LobeBinning {
    static constexpr int kTheta = 10, kPhi = 20;
    Frame frame;
    float w;
    float x_max;

    LobeBinning(const Vec3& axis, float width)
        : frame(Frame::from_normal(axis)), w(width), x_max(kPi / (kPi + width)) {}

    int bin(const Vec3& wi) const {
        Vec3 l = frame.to_local(wi);
        float theta = std::acos(std::clamp(l.z, -1.0f, 1.0f));
        float phi = std::atan2(l.y, l.x);
        if (phi < 0) phi += 2 * kPi;
        int ix = std::min(static_cast<int>(theta / (theta + w) / x_max * kTheta), kTheta - 1);
        int ip = std::min(static_cast<int>(phi / (2 * kPi) * kPhi), kPhi - 1);
        return ix * kPhi + ip;
    }

    double theta_edge(int ix) const {
        double x = x_max * ix / kTheta;
        return ix == kTheta ? kPi : w * x / (1 - x);
    }
    Vec3 direction(double theta, double phi) const {
        return normalize(frame.to_world(spherical(static_cast<float>(theta), static_cast<float>(phi))));
    }

    // Whether the horizon (wi.z = 0, where the reflection pdfs jump to 0) crosses bin (ix, ip):
    // a great circle that enters a bin crosses its boundary, so the boundary is searched.
    bool straddles_horizon(int ix, int ip) const {
        double t0 = theta_edge(ix), t1 = theta_edge(ix + 1);
        double p0 = 2 * kPi * ip / kPhi, p1 = 2 * kPi * (ip + 1) / kPhi;
        bool above = false, below = false;
        constexpr int kEdge = 256;
        for (int i = 0; i <= kEdge; ++i) {
            double a = static_cast<double>(i) / kEdge;
            for (Vec3 d : {direction(t0 + a * (t1 - t0), p0), direction(t0 + a * (t1 - t0), p1),
                           direction(t0, p0 + a * (p1 - p0)), direction(t1, p0 + a * (p1 - p0))})
                (d.z > 0 ? above : below) = true;
        }
        return above && below;
    }

    // The pdf integrated over bin (ix, ip) by the midpoint rule on an st x sp grid,
    // d omega = sin(theta') dtheta' dphi'. The first ring is uniform in theta'; the others are
    // uniform in log(theta') (dtheta' = theta' du), which follows the lobes' power-law tails
    // across the wide outer rings.
    double integrate(const Bsdf& b, const Vec3& wo, int ix, int ip, int st, int sp) const {
        double t0 = theta_edge(ix), t1 = theta_edge(ix + 1);
        bool log_spaced = ix > 0;
        double u0 = log_spaced ? std::log(t0) : t0, du = ((log_spaced ? std::log(t1) : t1) - u0) / st;
        double p0 = 2 * kPi * ip / kPhi, dp = 2 * kPi / kPhi / sp;
        double sum = 0;
        for (int i = 0; i < st; ++i) {
            double u = u0 + (i + 0.5) * du;
            double theta = log_spaced ? std::exp(u) : u;
            double row = 0;
            for (int j = 0; j < sp; ++j) row += b.pdf(wo, direction(theta, p0 + (j + 0.5) * dp));
            sum += row * std::sin(theta) * (log_spaced ? theta : 1.0);
        }
        return sum * du * dp;
    }
};

// The chi-square quantile by Wilson and Hilferty 1931: (X/k)^(1/3) is nearly normal with mean
// 1 - 2/(9k) and variance 2/(9k).
double chi2_quantile(int dof, double z) {
    double k = dof, v = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - v + z * std::sqrt(v), 3.0);
}
constexpr double kZ9999 = 3.7190;  // the standard normal's 0.9999 quantile

struct Chi2Result {
    double statistic = 0;
    int dof = 0;
    double threshold = 0;
    long below_surface = 0;  // samples returned with wi.z <= 0 (must be none)
    double fail_fraction = 0, expected_fail_fraction = 0;
};

// 1e6 samples from b.sample binned against the integrated pdf. Failed samples (nullopt: the
// mass the pdf leaves below the surface) are checked on their own against 1 - integral of the
// pdf, and the chi-square compares the shape of the returned samples: expected counts are
// scaled to the number returned (one constraint, so dof = bins - 1). Bins expecting fewer
// than 5 are pooled (as PBRT's chi2 test does). BSDF_DUMP=1 prints each case's statistic and
// the bins more than 4 sigma off.
Chi2Result chi_square(const Bsdf& b, const Vec3& wo, const LobeBinning& binning, std::uint32_t seed) {
    constexpr int kSamples = 1000000;
    constexpr int kBins = LobeBinning::kTheta * LobeBinning::kPhi;
    std::vector<double> observed(kBins, 0), expected(kBins, 0);
    Chi2Result r;
    Rng rng(seed);
    double failed = 0;
    for (int i = 0; i < kSamples; ++i) {
        Vec2 u2 = rng.next2();
        float u1 = rng.next();
        auto s = b.sample(wo, u2, u1);
        if (!s) {
            failed += 1;
            continue;
        }
        if (s->wi.z <= 0) ++r.below_surface;
        observed[binning.bin(s->wi)] += 1;
    }
    double total = 0;
    for (int ix = 0; ix < LobeBinning::kTheta; ++ix)
        for (int ip = 0; ip < LobeBinning::kPhi; ++ip) {
            // Where the horizon cuts the bin the pdf jumps: a much finer grid there.
            bool cut = binning.straddles_horizon(ix, ip);
            double p = binning.integrate(b, wo, ix, ip, cut ? 400 : 48, cut ? 100 : 16);
            expected[ix * LobeBinning::kPhi + ip] = p;
            total += p;
        }
    r.fail_fraction = failed / kSamples;
    r.expected_fail_fraction = 1 - total;
    double returned = kSamples - failed;
    for (double& e : expected) e *= returned / total;
    if (std::getenv("BSDF_DUMP"))
        for (int i = 0; i < kBins; ++i)
            if ((observed[i] - expected[i]) * (observed[i] - expected[i]) > 16 * std::max(expected[i], 1.0))
                std::printf("wo %g %g %g bin %d (%d,%d): observed %.0f expected %.1f\n", wo.x, wo.y, wo.z, i,
                            i / LobeBinning::kPhi, i % LobeBinning::kPhi, observed[i], expected[i]);

    double pooled_o = 0, pooled_e = 0;
    int bins = 0;
    for (int i = 0; i < kBins; ++i) {
        if (expected[i] < 5) {
            pooled_o += observed[i];
            pooled_e += expected[i];
            continue;
        }
        r.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++bins;
    }
    if (pooled_e > 0 || pooled_o > 0) {
        // Observations where (nearly) nothing is expected must fail: a floor of 1e-3.
        double e = std::max(pooled_e, 1e-3);
        r.statistic += (pooled_o - e) * (pooled_o - e) / e;
        ++bins;
    }
    r.dof = bins - 1;
    r.threshold = chi2_quantile(r.dof, kZ9999);
    return r;
}

// ---- Albedo estimators --------------------------------------------------------------------

struct Estimate {
    double mean = 0, se = 0;  // of the red channel
};

// Mean of f cos / pdf with wi from the BSDF's own sample (failed samples count 0).
Estimate albedo_importance(const Bsdf& b, const Vec3& wo, int n, std::uint32_t seed) {
    Rng rng(seed);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        Vec2 u2 = rng.next2();
        float u1 = rng.next();
        double v = 0;
        if (auto s = b.sample(wo, u2, u1)) v = s->f.x * std::abs(s->wi.z) / s->pdf;
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1))};
}

// Mean of f cos / (1 / 2 pi) with wi uniform on the upper hemisphere.
Estimate albedo_uniform(const Bsdf& b, const Vec3& wo, int n, std::uint32_t seed) {
    Rng rng(seed);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        Vec3 wi = sample_uniform_hemisphere(rng.next2());
        double v = b.f(wo, wi).x * wi.z / uniform_hemisphere_pdf();
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1))};
}

}  // namespace

// ---- Sampling utilities -------------------------------------------------------------------

TEST(Sampling, CosineHemisphereMeanCosineIsTwoThirds) {
    // E[cos] = int cos * cos/pi = 2/3; Var = 1/2 - 4/9 = 1/18, so SE = 0.2357 / sqrt(N).
    constexpr int kN = 1000000;
    Rng rng(1);
    double sum = 0;
    for (int i = 0; i < kN; ++i) {
        Vec3 w = sample_cosine_hemisphere(rng.next2());
        ASSERT_GE(w.z, 0.0f);
        ASSERT_NEAR(length(w), 1.0f, 1e-5f);
        sum += w.z;
    }
    EXPECT_NEAR(sum / kN, 2.0 / 3.0, 4 * std::sqrt(1.0 / 18.0 / kN));
    EXPECT_FLOAT_EQ(cosine_hemisphere_pdf(1.0f), kInvPi);
    EXPECT_EQ(cosine_hemisphere_pdf(-0.5f), 0.0f);
}

TEST(Sampling, UniformSphereAndHemisphereMoments) {
    // Sphere: E[z] = 0, E[z^2] = 1/3. Hemisphere: E[z] = 1/2 (SE 0.2887 / sqrt(N)).
    constexpr int kN = 400000;
    Rng rng(2);
    double sz = 0, sz2 = 0, hz = 0;
    for (int i = 0; i < kN; ++i) {
        Vec3 s = sample_uniform_sphere(rng.next2());
        Vec3 h = sample_uniform_hemisphere(rng.next2());
        ASSERT_NEAR(length(s), 1.0f, 1e-5f);
        ASSERT_NEAR(length(h), 1.0f, 1e-5f);
        ASSERT_GE(h.z, 0.0f);
        sz += s.z;
        sz2 += s.z * s.z;
        hz += h.z;
    }
    double se = std::sqrt(1.0 / 3.0 / kN);
    EXPECT_NEAR(sz / kN, 0.0, 4 * se);
    EXPECT_NEAR(sz2 / kN, 1.0 / 3.0, 4 * std::sqrt(4.0 / 45.0 / kN));  // Var z^2 = 1/5 - 1/9
    EXPECT_NEAR(hz / kN, 0.5, 4 * std::sqrt(1.0 / 12.0 / kN));
    EXPECT_FLOAT_EQ(uniform_sphere_pdf(), 1.0f / (4 * kPi));
    EXPECT_FLOAT_EQ(uniform_hemisphere_pdf(), 1.0f / (2 * kPi));
}

TEST(Sampling, OrthonormalBasisForEveryNormal) {
    std::vector<Vec3> normals = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                                 normalize(Vec3{1e-6f, 0, -1}), normalize(Vec3{0, 1e-4f, -1}),
                                 normalize(Vec3{1, 1, 1}), normalize(Vec3{-0.3f, 0.2f, -0.9f})};
    Rng rng(3);
    for (int i = 0; i < 1000; ++i) normals.push_back(sample_uniform_sphere(rng.next2()));
    for (const Vec3& n : normals) {
        Frame f = Frame::from_normal(n);
        SCOPED_TRACE(testing::Message() << "n = " << n.x << " " << n.y << " " << n.z);
        EXPECT_NEAR(length(f.t), 1.0f, 1e-5f);
        EXPECT_NEAR(length(f.b), 1.0f, 1e-5f);
        EXPECT_NEAR(dot(f.t, f.b), 0.0f, 1e-5f);
        EXPECT_NEAR(dot(f.t, f.n), 0.0f, 1e-5f);
        EXPECT_NEAR(dot(f.b, f.n), 0.0f, 1e-5f);
        // Right-handed: t x b = n. And to_world inverts to_local.
        Vec3 c = cross(f.t, f.b);
        EXPECT_NEAR(c.x, n.x, 1e-5f);
        EXPECT_NEAR(c.y, n.y, 1e-5f);
        EXPECT_NEAR(c.z, n.z, 1e-5f);
        Vec3 w = normalize(Vec3{0.3f, -0.5f, 0.8f});
        Vec3 back = f.to_world(f.to_local(w));
        EXPECT_NEAR(back.x, w.x, 1e-5f);
        EXPECT_NEAR(back.y, w.y, 1e-5f);
        EXPECT_NEAR(back.z, w.z, 1e-5f);
    }
}

TEST(Sampling, FresnelExactAndSchlick) {
    // Normal incidence: ((eta - 1) / (eta + 1))^2 = (0.5 / 2.5)^2 = 0.04, from either side.
    EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
    EXPECT_NEAR(fresnel_dielectric(-1.0f, 1.5f), 0.04f, 1e-6f);
    // Grazing: total reflection.
    EXPECT_NEAR(fresnel_dielectric(0.0f, 1.5f), 1.0f, 1e-6f);
    // Brewster's angle, tan theta_B = eta: the parallel polarisation vanishes, so F = R_perp / 2.
    float tb = std::atan(1.5f), ci = std::cos(tb), ct = std::cos(std::asin(std::sin(tb) / 1.5f));
    float rs = (ci - 1.5f * ct) / (ci + 1.5f * ct);
    EXPECT_NEAR(fresnel_dielectric(ci, 1.5f), 0.5f * rs * rs, 1e-6f);
    // Beyond the critical angle from inside, asin(1/1.5) = 41.81 degrees: total internal reflection.
    EXPECT_EQ(fresnel_dielectric(-std::cos(radians(42.0f)), 1.5f), 1.0f);
    EXPECT_LT(fresnel_dielectric(-std::cos(radians(41.0f)), 1.5f), 1.0f);
    // Schlick: F0 at normal incidence, 1 at grazing, and clamped outside [0, 1].
    Color f0{0.04f, 0.5f, 0.9f};
    Color a = fresnel_schlick(f0, 1.0f), g = fresnel_schlick(f0, 0.0f), below = fresnel_schlick(f0, -0.3f);
    EXPECT_FLOAT_EQ(a.x, 0.04f);
    EXPECT_FLOAT_EQ(a.z, 0.9f);
    EXPECT_FLOAT_EQ(g.x, 1.0f);
    EXPECT_FLOAT_EQ(below.y, 1.0f);
    // Schlick against exact for eta 1.5 at 60 degrees: 0.070 vs 0.089.
    EXPECT_NEAR(fresnel_schlick(Color(0.04f), 0.5f).x, 0.07f, 1e-6f);
    EXPECT_NEAR(fresnel_dielectric(0.5f, 1.5f), 0.0892f, 1e-4f);
}

TEST(Sampling, GgxNormalisationAndVisibleNormals) {
    for (float alpha : {0.05f, 0.25f, 1.0f}) {
        // int D(m) cos(theta_m) d omega = 1 (Walter et al. 2007, eq. 4), 1-D in theta.
        constexpr int kT = 200000;
        double sum = 0;
        for (int i = 0; i < kT; ++i) {
            double t = (i + 0.5) * (kPi / 2) / kT;
            sum += ggx_d(spherical(static_cast<float>(t), 0), alpha) * std::cos(t) * std::sin(t);
        }
        EXPECT_NEAR(sum * 2 * kPi * (kPi / 2) / kT, 1.0, 1e-3) << "alpha " << alpha;
        // The visible normals integrate to 1 for every wo (Heitz 2014, eq. 20), which is what ties
        // Smith's G1 to D, and VNDF samples have that density (mean of m.z against quadrature).
        for (float theta_o : {0.0f, 1.0f, 1.5f}) {
            Vec3 wo = spherical(theta_o, 0.4f);
            constexpr int kA = 2000, kP = 256;
            double norm = 0, mean_mz = 0;
            for (int i = 0; i < kA; ++i) {
                // theta_m through tan: theta = atan(alpha s / (1 - s)), dense where D is.
                double s = (i + 0.5) / kA;
                double t = std::atan(alpha * s / (1 - s));
                double dt = alpha / ((1 - s) * (1 - s) + alpha * alpha * s * s);
                for (int j = 0; j < kP; ++j) {
                    double phi = (j + 0.5) * 2 * kPi / kP;
                    Vec3 m = spherical(static_cast<float>(t), static_cast<float>(phi));
                    double d = ggx_vndf_pdf(wo, m, alpha) * std::sin(t) * dt;
                    norm += d;
                    mean_mz += d * m.z;
                }
            }
            norm *= (2 * kPi / kP) / kA;
            mean_mz *= (2 * kPi / kP) / kA;
            EXPECT_NEAR(norm, 1.0, 2e-3) << "alpha " << alpha << " theta_o " << theta_o;
            constexpr int kN = 200000;
            Rng rng(4);
            double sampled = 0, sampled2 = 0;
            for (int i = 0; i < kN; ++i) {
                Vec3 m = sample_ggx_vndf(wo, alpha, rng.next2());
                ASSERT_TRUE(is_finite(m));
                ASSERT_GE(dot(m, wo), -1e-5f);
                sampled += m.z;
                sampled2 += m.z * m.z;
            }
            double mean = sampled / kN, se = std::sqrt((sampled2 / kN - mean * mean) / kN);
            EXPECT_NEAR(mean, mean_mz / norm, 4 * se + 1e-4) << "alpha " << alpha << " theta_o " << theta_o;
        }
    }
    // Smith: G1 = 1 at normal incidence, 0 at grazing; height-correlated G2 >= G1 G1.
    EXPECT_FLOAT_EQ(ggx_g1({0, 0, 1}, 0.5f), 1.0f);
    EXPECT_EQ(ggx_g1({1, 0, 0}, 0.5f), 0.0f);
    Vec3 a = spherical(1.2f, 0), b = spherical(0.7f, 2);
    EXPECT_GE(ggx_g2(a, b, 0.6f), ggx_g1(a, 0.6f) * ggx_g1(b, 0.6f));
    EXPECT_EQ(ggx_g2(a, b, 0.6f), ggx_g2(b, a, 0.6f));
}

TEST(Sampling, PowerHeuristic) {
    EXPECT_FLOAT_EQ(power_heuristic(1, 1.0f, 1, 1.0f), 0.5f);
    EXPECT_FLOAT_EQ(power_heuristic(1, 3.0f, 1, 1.0f), 0.9f);
    EXPECT_FLOAT_EQ(power_heuristic(1, 1.0f, 2, 1.0f), 0.2f);
    EXPECT_EQ(power_heuristic(1, 0.0f, 1, 0.0f), 0.0f);
    EXPECT_EQ(power_heuristic(1, INFINITY, 1, 5.0f), 1.0f);
    EXPECT_FLOAT_EQ(power_heuristic(1, 2.0f, 1, 1.0f) + power_heuristic(1, 1.0f, 1, 2.0f), 1.0f);
}

// ---- Non-delta BSDFs ----------------------------------------------------------------------

TEST(Bsdf, Reciprocity) {
    Rng rng(5);
    for (const Named& nb : non_delta_bsdfs()) {
        SCOPED_TRACE(nb.name);
        int nonzero = 0;
        for (int i = 0; i < 20000; ++i) {
            Vec3 wo = sample_uniform_hemisphere(rng.next2());
            // Half the pairs near wo's mirror direction, where the lobes have their values.
            Vec3 wi = i % 2 ? sample_uniform_hemisphere(rng.next2())
                            : normalize(reflect_local(wo) + sample_uniform_sphere(rng.next2()) * 0.05f);
            Color a = nb.bsdf.f(wo, wi), b = nb.bsdf.f(wi, wo);
            ASSERT_TRUE(finite(a));
            for (int c = 0; c < 3; ++c)
                ASSERT_TRUE(close_rel(a[c], b[c], 1e-5f)) << a[c] << " vs " << b[c] << " channel " << c;
            nonzero += a.x > 0;
        }
        EXPECT_GT(nonzero, 1000);
    }
}

TEST(Bsdf, SampleReturnsTheEvaluatedValues) {
    Rng rng(6);
    for (const Named& nb : non_delta_bsdfs()) {
        SCOPED_TRACE(nb.name);
        int returned = 0;
        for (int i = 0; i < 20000; ++i) {
            Vec3 wo = sample_uniform_hemisphere(rng.next2());
            if (wo.z <= 0) continue;
            Vec2 u2 = rng.next2();
            float u1 = rng.next();
            auto s = nb.bsdf.sample(wo, u2, u1);
            if (!s) continue;
            ++returned;
            ASSERT_FALSE(s->delta);
            ASSERT_GT(s->wi.z, 0.0f);
            ASSERT_NEAR(length(s->wi), 1.0f, 1e-4f);
            ASSERT_GT(s->pdf, 0.0f);
            ASSERT_TRUE(std::isfinite(s->pdf));
            ASSERT_TRUE(close_rel(s->pdf, nb.bsdf.pdf(wo, s->wi), 1e-5f));
            Color f = nb.bsdf.f(wo, s->wi);
            for (int c = 0; c < 3; ++c) ASSERT_TRUE(close_rel(s->f[c], f[c], 1e-5f));
        }
        EXPECT_GT(returned, 10000);
    }
}

TEST(Bsdf, NanFreeAtTheEdges) {
    std::vector<Bsdf> all;
    for (const Named& nb : non_delta_bsdfs()) all.push_back(nb.bsdf);
    all.push_back(mirror({0.9f, 0.9f, 0.9f}));
    all.push_back(dielectric(1.5f));
    all.push_back(dielectric(1.0f));
    std::vector<Vec3> dirs = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, spherical(kPi / 2, 0.3f),
                              normalize(Vec3{1, 0, 1e-7f}), normalize(Vec3{1, 0, -1e-7f}), spherical(2.0f, 1.0f),
                              spherical(0.3f, 1.0f), spherical(1.5707f, -2.0f), {}};
    std::vector<Vec2> us = {{0, 0}, {0.5f, 0.5f}, {0.99999994f, 0.99999994f}, {0, 0.99999994f}, {0.99999994f, 0}};
    for (const Bsdf& b : all)
        for (const Vec3& wo : dirs) {
            for (const Vec3& wi : dirs) {
                Color f = b.f(wo, wi);
                float p = b.pdf(wo, wi);
                ASSERT_TRUE(finite(f) && std::isfinite(p)) << static_cast<int>(b.type);
                ASSERT_GE(f.x, 0.0f);
                ASSERT_GE(p, 0.0f);
            }
            for (Vec2 u : us)
                for (float u1 : {0.0f, 0.5f, 0.99999994f}) {
                    auto s = b.sample(wo, u, u1);
                    if (!s) continue;
                    ASSERT_TRUE(finite(s->f) && finite(s->wi) && std::isfinite(s->pdf))
                        << static_cast<int>(b.type) << " wo " << wo.x << " " << wo.y << " " << wo.z;
                    ASSERT_GT(s->pdf, 0.0f);
                    ASSERT_GE(s->f.x, 0.0f);
                }
        }
}

TEST(Bsdf, LambertAlbedoIsOneByBothEstimators) {
    Bsdf b = lambert({1, 1, 1});
    for (float theta : {0.0f, 1.0f, 1.55f}) {
        Vec3 wo = spherical(theta, 0.2f);
        Estimate is = albedo_importance(b, wo, 100000, 7);
        Estimate un = albedo_uniform(b, wo, 200000, 8);
        EXPECT_NEAR(is.mean, 1.0, 0.01);  // f cos / pdf = 1 for every sample: exact
        EXPECT_NEAR(un.mean, 1.0, 0.01);  // SE = 0.577 / sqrt(N) = 0.0013
    }
}

// For a grid of wo down to 89.5 degrees, both estimators are <= 1 + 4 SE and agree within
// 4 combined standard errors. The uniform estimator skips the near-delta lobes (roughness 0
// and 0.1, alpha <= 0.01), whose rare hits make its standard error itself unreliable.
TEST(Bsdf, AlbedoAtMostOneAndEstimatorsAgree) {
    struct Case {
        std::string name;
        Bsdf bsdf;
        bool uniform;
    };
    std::vector<Case> cases = {
        {"phong n=1", phong({0.2f, 0, 0}, {0.8f, 0, 0}, 1), true},
        {"phong n=20", phong({0.5f, 0, 0}, {0.5f, 0, 0}, 20), true},
        {"phong n=200", phong({0, 0, 0}, {1, 0, 0}, 200), true},
        {"conductor r=0", conductor({1, 1, 1}, 0), false},
        {"conductor r=0.1", conductor({1, 1, 1}, 0.1f), false},
        {"conductor r=0.3", conductor({1, 1, 1}, 0.3f), true},
        {"conductor r=0.6", conductor({1, 1, 1}, 0.6f), true},
        {"conductor r=1", conductor({1, 1, 1}, 1), true},
        {"plastic r=0", plastic({1, 1, 1}, Color(0.04f), 0), false},
        {"plastic r=0.3", plastic({1, 1, 1}, Color(0.04f), 0.3f), true},
        {"plastic r=1", plastic({1, 1, 1}, Color(0.04f), 1), true},
        {"plastic F0=0.5 r=0.5", plastic({1, 1, 1}, Color(0.5f), 0.5f), true},
    };
    std::uint32_t seed = 100;
    for (const Case& c : cases)
        for (float deg : {0.0f, 30.0f, 60.0f, 80.0f, 89.5f}) {
            Vec3 wo = spherical(radians(deg), 0.7f);
            SCOPED_TRACE(testing::Message() << c.name << " theta_o " << deg);
            Estimate is = albedo_importance(c.bsdf, wo, 100000, ++seed);
            EXPECT_LE(is.mean, 1.0 + 4 * is.se + 1e-6);
            EXPECT_GT(is.mean, 0.0);
            if (!c.uniform) continue;
            Estimate un = albedo_uniform(c.bsdf, wo, 200000, ++seed);
            EXPECT_LE(un.mean, 1.0 + 4 * un.se + 1e-6);
            EXPECT_NEAR(is.mean, un.mean, 4 * std::sqrt(is.se * is.se + un.se * un.se))
                << "importance " << is.mean << " +- " << is.se << ", uniform " << un.mean << " +- " << un.se;
        }
}

// The (n + 2) / (2 pi) normalisation makes the Phong lobe's albedo exactly 1 at normal
// incidence: the lobe around the normal lies wholly above the horizon. Away from it the lobe
// around the mirror direction r integrates cos(theta_i) to r.z = cos(theta_o) (its mean
// direction is r), plus the negative part the horizon removes, so cos(theta_o) <= albedo <= 1:
// the loss is about 1 - cos(theta_o), most of it for broad lobes at grazing wo.
TEST(Bsdf, PhongSpecularAlbedo) {
    std::uint32_t seed = 200;
    for (float n : {1.0f, 20.0f, 200.0f}) {
        Bsdf b = phong({0, 0, 0}, {1, 1, 1}, n);
        Estimate normal = albedo_importance(b, {0, 0, 1}, 100000, ++seed);
        EXPECT_NEAR(normal.mean, 1.0, 0.01) << "n " << n;
        for (float deg : {30.0f, 60.0f, 85.0f}) {
            Estimate e = albedo_importance(b, spherical(radians(deg), 0), 200000, ++seed);
            EXPECT_GE(e.mean, std::cos(radians(deg)) - 4 * e.se) << "n " << n << " theta_o " << deg;
            EXPECT_LE(e.mean, 1.0 + 4 * e.se) << "n " << n << " theta_o " << deg;
        }
    }
}

TEST(Bsdf, SamplingMatchesPdfChiSquare) {
    struct Case {
        std::string name;
        Bsdf bsdf;
        bool around_normal;  // bin around n (Lambert) instead of wo's mirror direction
        float width;
    };
    std::vector<Case> cases = {{"lambert", lambert({0.5f, 0.5f, 0.5f}), true, 1.0f}};
    for (float n : {1.0f, 20.0f, 200.0f})
        cases.push_back({"phong n=" + std::to_string(n), phong({0.3f, 0.3f, 0.3f}, {0.6f, 0.6f, 0.6f}, n), false,
                         1.0f / std::sqrt(n + 1.0f)});
    for (float r : {0.1f, 0.5f, 1.0f}) {
        float w = std::max(2 * r * r, 0.02f);
        cases.push_back({"conductor r=" + std::to_string(r), conductor({0.9f, 0.9f, 0.9f}, r), false, w});
        cases.push_back({"plastic r=" + std::to_string(r), plastic({0.5f, 0.5f, 0.5f}, Color(0.04f), r), false, w});
    }
    std::uint32_t seed = 300;
    for (const Case& c : cases)
        for (float deg : {5.0f, 45.0f, 80.0f}) {
            if (c.around_normal && deg == 45.0f) continue;
            Vec3 wo = spherical(radians(deg), 0.3f);
            LobeBinning binning(c.around_normal ? Vec3{0, 0, 1} : reflect_local(wo), c.width);
            Chi2Result r = chi_square(c.bsdf, wo, binning, ++seed);
            EXPECT_EQ(r.below_surface, 0);
            if (std::getenv("BSDF_DUMP"))
                std::printf("%s theta_o %g: chi2 %.1f dof %d threshold %.1f fail %.6f expected %.6f\n", c.name.c_str(),
                            deg, r.statistic, r.dof, r.threshold, r.fail_fraction, r.expected_fail_fraction);
            EXPECT_LT(r.statistic, r.threshold)
                << c.name << " theta_o " << deg << ": chi2 " << r.statistic << " dof " << r.dof;
            EXPECT_GT(r.dof, 20) << c.name << " theta_o " << deg;  // the bins did resolve the lobe
            // The lost mass: 4 binomial sigmas plus 2e-4 for the quadrature.
            double sigma = std::sqrt(std::max(r.expected_fail_fraction, 1e-6) / 1e6);
            EXPECT_NEAR(r.fail_fraction, r.expected_fail_fraction, 4 * sigma + 2e-4) << c.name << " theta_o " << deg;
        }
}

// ---- Delta BSDFs --------------------------------------------------------------------------

TEST(Bsdf, MirrorReflectsWithItsReflectance) {
    Bsdf b = mirror({0.9f, 0.5f, 0.1f});
    for (float deg : {0.0f, 30.0f, 70.0f, 89.9f}) {
        Vec3 wo = spherical(radians(deg), 1.1f);
        auto s = b.sample(wo, {0.3f, 0.6f}, 0.2f);
        ASSERT_TRUE(s);
        EXPECT_TRUE(s->delta);
        EXPECT_EQ(s->wi, (Vec3{-wo.x, -wo.y, wo.z}));
        EXPECT_EQ(s->pdf, 1.0f);
        Color t = s->f * std::abs(s->wi.z) / s->pdf;
        EXPECT_NEAR(t.x, 0.9f, 1e-6f);
        EXPECT_NEAR(t.y, 0.5f, 1e-6f);
        EXPECT_NEAR(t.z, 0.1f, 1e-6f);
        EXPECT_EQ(b.f(wo, s->wi), Color{});
        EXPECT_EQ(b.pdf(wo, s->wi), 0.0f);
    }
    EXPECT_FALSE(b.sample({0, 0, -1}, {0.5f, 0.5f}, 0.5f));  // from below: one-sided
    EXPECT_FALSE(b.sample({1, 0, 0}, {0.5f, 0.5f}, 0.5f));   // grazing: no finite f
}

TEST(Bsdf, DielectricFresnelSplitAndThroughput) {
    for (float eta : {1.5f, 1.33f, 2.4f})
        for (float deg : {0.0f, 20.0f, 50.0f, 75.0f, 88.0f})
            for (bool inside : {false, true}) {
                Vec3 wo = spherical(radians(deg), 0.9f);
                if (inside) wo.z = -wo.z;
                Bsdf b = dielectric(eta);
                float fr = fresnel_dielectric(wo.z, eta);
                float eta_rel = inside ? 1 / eta : eta;
                // u1 on a fine grid: the reflection fraction is F, each branch's throughput
                // f |cos| / pdf is 1 (reflection) or 1 / eta_rel^2 (refraction).
                constexpr int kN = 10000;
                int reflected = 0;
                bool checked_snell = false;
                for (int i = 0; i < kN; ++i) {
                    auto s = b.sample(wo, {0.5f, 0.5f}, (i + 0.5f) / kN);
                    ASSERT_TRUE(s);
                    ASSERT_TRUE(s->delta);
                    float throughput = s->f.x * std::abs(s->wi.z) / s->pdf;
                    if (s->wi.z * wo.z > 0) {
                        ++reflected;
                        EXPECT_EQ(s->wi, (Vec3{-wo.x, -wo.y, wo.z}));
                        EXPECT_NEAR(s->pdf, fr, 1e-6f);
                        EXPECT_NEAR(throughput, 1.0f, 1e-5f);
                    } else {
                        EXPECT_NEAR(s->pdf, 1 - fr, 1e-6f);
                        EXPECT_NEAR(throughput, 1 / (eta_rel * eta_rel), 1e-5f);
                        EXPECT_LT(s->wi.z * wo.z, 0.0f);
                    }
                    if (s->wi.z * wo.z < 0 && !checked_snell) {
                        checked_snell = true;
                        // Snell: eta_i sin(theta_i) = eta_t sin(theta_t), in the plane of
                        // incidence on the other side of the normal.
                        float sin_i = std::sqrt(wo.x * wo.x + wo.y * wo.y);
                        float sin_t = std::sqrt(s->wi.x * s->wi.x + s->wi.y * s->wi.y);
                        EXPECT_NEAR(sin_i, eta_rel * sin_t, 1e-5f);
                        EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
                        if (sin_i > 1e-3f) {
                            EXPECT_NEAR(dot(normalize(Vec3{s->wi.x, s->wi.y, 0}), normalize(Vec3{wo.x, wo.y, 0})),
                                        -1.0f, 1e-5f);
                        }
                    }
                    EXPECT_EQ(b.f(wo, s->wi), Color{});
                    EXPECT_EQ(b.pdf(wo, s->wi), 0.0f);
                }
                EXPECT_NEAR(static_cast<double>(reflected) / kN, fr, 1.0 / kN + 1e-6)
                    << "eta " << eta << " theta " << deg << " inside " << inside;
            }
    // Normal incidence for glass: F = 0.04.
    EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
    auto refl = dielectric(1.5f).sample({0, 0, 1}, {0.5f, 0.5f}, 0.01f);
    ASSERT_TRUE(refl);
    EXPECT_NEAR(refl->pdf, 0.04f, 1e-6f);
}

TEST(Bsdf, DielectricTotalInternalReflection) {
    // From inside glass the critical angle is asin(1 / 1.5) = 41.81 degrees.
    Bsdf b = dielectric(1.5f);
    for (float deg : {42.0f, 60.0f, 89.0f}) {
        Vec3 wo = spherical(radians(deg), 0.4f);
        wo.z = -wo.z;
        for (float u1 : {0.0f, 0.5f, 0.99999994f}) {
            auto s = b.sample(wo, {0.5f, 0.5f}, u1);
            ASSERT_TRUE(s);
            EXPECT_EQ(s->wi, (Vec3{-wo.x, -wo.y, wo.z}));
            EXPECT_EQ(s->pdf, 1.0f);
            EXPECT_NEAR(s->f.x * std::abs(s->wi.z) / s->pdf, 1.0f, 1e-6f);
        }
    }
    // Just inside the critical angle light still escapes.
    Vec3 wo = spherical(radians(41.0f), 0.4f);
    wo.z = -wo.z;
    auto s = b.sample(wo, {0.5f, 0.5f}, 0.99f);
    ASSERT_TRUE(s);
    EXPECT_GT(s->wi.z, 0.0f);
}
