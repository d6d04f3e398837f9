// The TOML scene loader (scene/scene_loader.h): a scene file from arbitrary bytes.
#include "fuzz/fuzz_support.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    senca::fuzz::limit_memory_budget();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = senca::fuzz::write_input_file(senca::fuzz::as_text(data, size), "input.toml");
    senca::fuzz::refuse_bad_input([&] { senca::load_scene(path); });
    return 0;
}
