// The texture-node parser (texture/node_parser.h): a node file from arbitrary bytes, then the
// node evaluated over a grid of points and emitted as GLSL. Parameters the parser takes must
// give finite colours everywhere in the range of coordinates senca supports.
#include <cmath>

#include "fuzz/fuzz_support.h"
#include "texture/glsl_emitter.h"
#include "texture/node_parser.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    senca::fuzz::limit_memory_budget();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace senca;
    const std::string path = fuzz::write_input_file(fuzz::as_text(data, size), "input.toml");
    fuzz::refuse_bad_input([&] {
        TextureCache cache;
        const TextureNodePtr node = load_texture_node_file(path, cache);
        for (float t : {-1000.0f, -3.7f, -0.25f, 0.0f, 0.3f, 1.0f, 2.5f, 1000.0f}) {
            ShadingPoint point;
            point.lookup.uv = {t, 0.5f * t + 0.1f};
            point.lookup.duv_dx = {0.01f, 0.0f};
            point.lookup.duv_dy = {0.0f, 0.01f};
            point.object_position = {t, -0.7f * t, 0.3f + t};
            point.object_footprint = 0.01f;
            const Color c = node->evaluate(point);
            if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) __builtin_trap();
        }
        emit_texture_glsl(*node);
    });
    return 0;
}
