// Image files: PNG (8-bit), PPM (binary P6, 8-bit), EXR (32-bit float, linear) and Radiance HDR (RGBE:
// an 8-bit mantissa per channel and a shared exponent, linear), written atomically;
// read also JPEG and Radiance HDR (environment maps, textures).
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.h"

namespace senca {

enum class ImageFormat { Png, Ppm, Exr, Hdr };
// Whether a format keeps linear radiance as floats (EXR, Radiance HDR): never tone mapped.
inline bool is_linear_format(ImageFormat format) { return format == ImageFormat::Exr || format == ImageFormat::Hdr; }

// The format named by a path's extension (.png, .ppm, .exr; any case); InputError otherwise.
ImageFormat image_format_for(const std::string& path);

// The format of an output path whose folder exists: InputError (exit status 2) for an unknown
// extension or a missing folder. Lets a command fail before a long render, not after.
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

// A PNG file's bytes in memory of 8-bit RGB code values (3 a pixel, row 0 at the top), for a
// picture shown without a file (the Python module's notebook images).
std::vector<uint8_t> png_file_bytes(int width, int height, std::span<const uint8_t> rgb);

// Reads an image by its extension (any case): 8-bit PNG, JPEG (.jpg, .jpeg) or binary PPM,
// decoded with the given encoding back to linear; Radiance RGBE (.hdr) and EXR as the floats
// they store (the encoding does not apply). With metadata, an EXR's int and string header
// attributes are stored there (other formats leave it empty). InputError naming the file on
// failure: a missing, corrupt or unknown kind of file, or one over kMaxReadPixels pixels.
Image read_image(const std::string& path, OutputEncoding encoding, ImageMetadata* metadata = nullptr);

// An image with its alpha (coverage) channel, e.g. a texture for an OBJ's map_d.
struct ImageWithAlpha {
    Image color;
    std::vector<float> alpha;  // one per pixel, row-major like color; 1 where the file has no alpha
};
// As read_image, keeping the alpha channel: 8-bit alpha is linear (k / 255) whatever the
// colour encoding, as in PNG; an EXR's "A" channel as stored.
ImageWithAlpha read_image_with_alpha(const std::string& path, OutputEncoding encoding);

// An encoded image in memory (e.g. one embedded in a glTF file): PNG or JPEG (8 or 16 bits per
// channel), recognised by its content, decoded as read_image_with_alpha decodes the same file;
// Radiance HDR data as the floats it stores. `name` stands for the file in messages: InputError
// (name, 0, "cannot read image: ...") for empty, corrupt or unknown data or an absurd size.
// `type`, what the container says the data is (assimp's format hint of an embedded texture):
// "tga" or "bmp" reads 8-bit TGA or BMP data too, which have no signature to recognise.
ImageWithAlpha read_image_with_alpha_from_memory(std::span<const unsigned char> bytes, const std::string& name,
                                                 OutputEncoding encoding, std::string_view type = {});

// The largest image read_image accepts: 2^27 pixels (e.g. 16384 x 8192, 1.5 GiB as floats),
// and at most 65536 on a side, so a corrupt or hostile header cannot ask for absurd memory.
constexpr long long kMaxReadPixels = 1ll << 27;
constexpr long long kMaxReadSide = 65536;

}  // namespace senca
