// The EXR part headers of `senca merge` (render/sample_parts.h): one part from arbitrary bytes,
// merged alone and with itself (which must be refused: the same samples twice).
#include "fuzz/fuzz_support.h"
#include "render/sample_parts.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    senca::fuzz::limit_memory_budget();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace senca;
    const std::string path = fuzz::write_input_file(fuzz::as_text(data, size), "part.exr");
    fuzz::refuse_bad_input([&] {
        ImageMetadata metadata;
        merge_sample_parts({path}, metadata);
        bool refused = false;
        try {
            merge_sample_parts({path, path}, metadata);
        } catch (const InputError&) {
            refused = true;
        }
        if (!refused) __builtin_trap();  // a part merged with itself counts its samples twice
    });
    return 0;
}
