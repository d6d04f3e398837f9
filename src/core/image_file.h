// Image files: PNG (8-bit), PPM (binary P6, 8-bit) and EXR (32-bit float, linear), written atomically.
#pragma once

#include <map>
#include <string>

#include "core/image.h"

namespace senca {

enum class ImageFormat { Png, Ppm, Exr };

// The format named by a path's extension (.png, .ppm, .exr; any case); InputError otherwise.
ImageFormat image_format_for(const std::string& path);

// The format of an output path whose folder exists: InputError for an unknown extension,
// RenderError for a missing folder. Lets a command fail before a long render, not after.
ImageFormat check_output_path(const std::string& path);

// Named values stored with an EXR image as header attributes: ints as Imf::IntAttribute,
// strings as Imf::StringAttribute (e.g. "senca.samples" = 16). EXR only: PNG and PPM have none.
struct ImageMetadata {
    std::map<std::string, int> ints;
    std::map<std::string, std::string> strings;
    bool empty() const { return ints.empty() && strings.empty(); }
};

// Writes the image to path: 8-bit formats with the given encoding, EXR as linear floats (with
// the metadata's attributes; non-empty metadata for PNG or PPM is an InputError).
// The file appears whole or not at all (a temporary file renamed into place); RenderError on failure.
void write_image(const std::string& path, const Image& image, OutputEncoding encoding,
                 const ImageMetadata& metadata = {});

// Reads an 8-bit PNG or PPM (decoded with the given encoding back to linear) or an EXR.
// With metadata, an EXR's int and string header attributes are stored there (a PNG or PPM
// leaves it empty). For tests and tools; InputError on failure.
Image read_image(const std::string& path, OutputEncoding encoding, ImageMetadata* metadata = nullptr);

}  // namespace senca
