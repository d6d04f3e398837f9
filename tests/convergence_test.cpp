// The path tracer converges: on the Cornell box (indirect light everywhere: the walls bleed
// colour onto the blocks), the error against a high-sample reference halves when the samples
// are quadrupled (the 1/sqrt(N) law of Monte Carlo integration), or faster, as quasi-Monte
// Carlo points allow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/image.h"
#include "scene/scene_loader.h"
#include "test_support.h"
#include "trace/path_tracer.h"

using namespace senca;

namespace {

// Root mean square difference over every channel of every pixel.
double rmse(const Image& a, const Image& b) {
    double sum = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = double(a.pixels[i][c]) - double(b.pixels[i][c]);
            sum += d * d;
        }
    return std::sqrt(sum / double(a.pixels.size() * 3));
}

Image path_trace(const Scene& scene, int spp, uint32_t seed) {
    trace::TraceSettings settings;
    settings.samples_per_pixel = spp;
    settings.seed = seed;
    trace::PathTracer tracer(scene, settings);
    return tracer.render(RenderOptions{}).color;
}

Scene small_cornell_box() {
    Scene scene = load_scene(test::source_dir() + "/scenes/cornell-box.toml");
    scene.output.width = 32;  // the scene's camera has a square image: only the resolution changes
    scene.output.height = 32;
    return scene;
}

// The scene and its reference image, rendered once for all the tests.
class Convergence : public ::testing::Test {
protected:
    // 1024 samples with a seed no estimate uses, so the reference's random numbers are
    // independent of theirs (an estimate with the reference's seed would be the first samples
    // of the reference itself, and its error would look smaller than it is).
    static constexpr int kReferenceSpp = 1024;
    static constexpr uint32_t kReferenceSeed = 1000;
    static void SetUpTestSuite() {
        scene_ = new Scene(small_cornell_box());
        reference_ = new Image(path_trace(*scene_, kReferenceSpp, kReferenceSeed));
    }
    static void TearDownTestSuite() {
        delete reference_;
        delete scene_;
    }
    static Scene* scene_;
    static Image* reference_;
};
Scene* Convergence::scene_ = nullptr;
Image* Convergence::reference_ = nullptr;

}  // namespace

TEST_F(Convergence, QuadruplingTheSamplesCutsTheErrorByAtLeastHalf) {
    // The mean squared error over 4 seeds (each an independent scrambling of the same points),
    // at N and 4N samples per pixel.
    constexpr int kSpp = 16, kSeeds = 4;
    double mse_n = 0, mse_4n = 0;
    for (uint32_t seed = 0; seed < kSeeds; ++seed) {
        const double e_n = rmse(path_trace(*scene_, kSpp, seed), *reference_);
        const double e_4n = rmse(path_trace(*scene_, 4 * kSpp, seed), *reference_);
        std::printf("seed %u: RMSE %d spp %.5f, %d spp %.5f, ratio %.3f\n", seed, kSpp, e_n, 4 * kSpp, e_4n, e_4n / e_n);
        mse_n += e_n * e_n / kSeeds;
        mse_4n += e_4n * e_4n / kSeeds;
    }
    const double ratio = std::sqrt(mse_4n / mse_n);
    std::printf("RMSE ratio %d : %d spp over %d seeds: %.3f (Monte Carlo 0.5, i.e. N^-0.5; this is N^-%.2f)\n",
                4 * kSpp, kSpp, kSeeds, ratio, -std::log(ratio) / std::log(4.0));
    // Plain Monte Carlo halves the RMSE when the samples quadruple: ratio 0.5. The
    // Owen-scrambled Sobol' points do better where the integrand is a low-dimensional one with
    // edges (the pixel area, the first light and BSDF samples: RMSE ~ N^-0.75 for a 2-D
    // integrand with discontinuities, Owen 1997), and the Cornell box's light is mostly such
    // direct and one-bounce light: measured here 0.36 (N^-0.74), and 0.32..0.36 for other
    // sets of 4 seeds (single seeds spread 0.27..0.58: a path that finds the light after
    // several bounces is a rare, large error). Hence the band: above 0.5 + 0.05 the renderer
    // converges slower than Monte Carlo (an error that does not shrink: a bias or broken sampling);
    // below 0.25 (N^-1) it would beat what these integrands allow, which means the estimate
    // and the reference are not independent. The reference's own error (1024 samples, about
    // 1/16 of the 64-sample variance even at the Monte Carlo rate) moves the ratio by < 3 %.
    EXPECT_GE(ratio, 0.25);
    EXPECT_LE(ratio, 0.55);
}

TEST_F(Convergence, TheErrorShrinksAtEverySampleCount) {
    double previous = INFINITY;
    for (int spp : {4, 16, 64}) {
        const double e = rmse(path_trace(*scene_, spp, 3), *reference_);
        EXPECT_LT(e, previous) << spp << " spp";
        previous = e;
    }
}
