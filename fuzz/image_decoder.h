// The image decoders' fuzz targets (image_*_fuzz.cpp), one per format senca reads: the bytes as
// a file of that extension, read as senca reads textures (core/image_file.h: with alpha, and
// with an EXR's header attributes) and made into a mip pyramid (texture/texture_image.h); the
// formats stb decodes are also read from memory, as an image embedded in a glTF file is.
#pragma once

#include "core/image_file.h"
#include "fuzz/fuzz_support.h"
#include "texture/texture_image.h"

namespace senca::fuzz {

inline void decode_image(const uint8_t* data, size_t size, const std::string& extension) {
    limit_memory_budget();
    const std::string path = write_input_file(as_text(data, size), "input." + extension);
    refuse_bad_input([&] {
        ImageWithAlpha image = read_image_with_alpha(path, OutputEncoding::Srgb);
        MipPyramid pyramid(image.color, &image.alpha);
    });
    if (extension == "exr") {
        refuse_bad_input([&] {
            ImageMetadata metadata;
            read_image(path, OutputEncoding::Linear, &metadata);
        });
    } else {
        refuse_bad_input([&] { read_image_with_alpha_from_memory({data, size}, "input", OutputEncoding::Linear); });
    }
}

}  // namespace senca::fuzz
