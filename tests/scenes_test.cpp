// Every scene shipped in scenes/ loads and renders: the examples the README points at stay true.
#include <gtest/gtest.h>

#include <filesystem>

#include "raster/rasterizer.h"
#include "scene/scene_loader.h"
#include "test_support.h"

using namespace senca;
namespace fs = std::filesystem;

TEST(Scenes, EveryShippedSceneLoadsAndRenders) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(test::source_dir() + "/scenes")) {
        if (entry.path().extension() != ".toml") continue;
        SCOPED_TRACE(entry.path().string());
        Scene scene = load_scene(entry.path().string());
        EXPECT_GT(scene.mesh.triangle_count(), 0u);
        EXPECT_FALSE(scene.materials.empty());
        scene.output.width = 64;  // a small frame: this checks the pipeline, not the picture
        scene.output.height = 48;
        scene.output.samples = 1;
        Image image = Rasterizer(scene).render({}).color;
        ASSERT_EQ(image.pixels.size(), size_t(64 * 48));
        // Something other than the background is drawn.
        int drawn = 0;
        for (const Color& c : image.pixels) drawn += !(c == scene.output.background);
        EXPECT_GT(drawn, 0);
        ++count;
    }
    EXPECT_GE(count, 10);
}
