// Image files: PNG (8-bit), PPM (binary P6, 8-bit) and EXR (32-bit float, linear), written atomically.
#pragma once

#include <string>

#include "core/image.h"

namespace senca {

enum class ImageFormat { Png, Ppm, Exr };

// The format named by a path's extension (.png, .ppm, .exr; any case); InputError otherwise.
ImageFormat image_format_for(const std::string& path);

// The format of an output path whose folder exists: InputError for an unknown extension,
// RenderError for a missing folder. Lets a command fail before a long render, not after.
ImageFormat check_output_path(const std::string& path);

// Writes the image to path: 8-bit formats with the given encoding, EXR as linear floats.
// The file appears whole or not at all (a temporary file renamed into place); RenderError on failure.
void write_image(const std::string& path, const Image& image, OutputEncoding encoding);

// Reads an 8-bit PNG or PPM (decoded with the given encoding back to linear) or an EXR.
// For tests and tools; InputError on failure.
Image read_image(const std::string& path, OutputEncoding encoding);

}  // namespace senca
