// The PNG decoder (fuzz/image_decoder.h).
#include "fuzz/image_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    senca::fuzz::decode_image(data, size, "png");
    return 0;
}
