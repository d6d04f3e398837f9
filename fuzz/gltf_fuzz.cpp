// glTF 2.0 as JSON, buffers and images in data URIs (scene/gltf_loader.h), and the scene made of it.
#include "fuzz/fuzz_support.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    senca::fuzz::limit_memory_budget();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = senca::fuzz::write_input_file(senca::fuzz::as_text(data, size), "input.gltf");
    senca::fuzz::refuse_bad_input([&] { senca::load_scene(path); });
    // Posed by its first animation (a frame of a bare model), where the animations are read as
    // errors, not warnings.
    senca::LoadOptions frame;
    frame.frame = 5;
    senca::fuzz::refuse_bad_input([&] { senca::load_scene(path, frame); });
    return 0;
}
