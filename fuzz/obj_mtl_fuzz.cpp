// OBJ with its MTL (scene/obj_loader.h, scene/mtl_textures.h) and the bare-mesh scene made of it.
#include "fuzz/fuzz_support.h"
#include "scene/obj_loader.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    senca::fuzz::limit_memory_budget();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = senca::fuzz::write_obj_with_mtl(senca::fuzz::as_text(data, size));
    senca::fuzz::refuse_bad_input([&] { senca::load_scene(path); });
    return 0;
}
