#include "core/image_file.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <optional>
#include <span>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include "core/error.h"
#include "core/exr_header_check.h"
#include "core/memory_budget.h"
#include "core/radiance_check.h"

namespace senca {

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

std::vector<uint8_t> encode_rgb8(const Image& image, OutputEncoding encoding) {
    std::vector<uint8_t> bytes(image.pixels.size() * 3);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) bytes[3 * i + c] = encode_8bit(image.pixels[i][c], encoding);
    return bytes;
}

void write_png(const std::string& path, const Image& image, OutputEncoding encoding) {
    std::vector<uint8_t> bytes = encode_rgb8(image, encoding);
    if (!stbi_write_png(path.c_str(), image.width, image.height, 3, bytes.data(), image.width * 3))
        throw RenderError("cannot write PNG data");
}

}  // namespace

std::vector<uint8_t> png_file_bytes(int width, int height, std::span<const uint8_t> rgb) {
    std::vector<uint8_t> file;
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<uint8_t>*>(context);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
    };
    if (width <= 0 || height <= 0 || rgb.size() != size_t(width) * size_t(height) * 3 ||
        !stbi_write_png_to_func(append, &file, width, height, 3, rgb.data(), width * 3))
        throw RenderError("cannot encode PNG data");
    return file;
}

namespace {

void write_ppm(const std::string& path, const Image& image, OutputEncoding encoding) {
    std::vector<uint8_t> bytes = encode_rgb8(image, encoding);
    std::ofstream out(path, std::ios::binary);
    out << "P6\n" << image.width << " " << image.height << "\n255\n";
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out) throw RenderError("cannot write PPM data");
}

// Radiance RGBE (stb_image_write's run-length encoded .hdr), linear radiance; negative and
// non-finite values are written as 0 (RGBE has no sign).
void write_hdr(const std::string& path, const Image& image) {
    std::vector<float> rgb(image.pixels.size() * 3);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = (&image.pixels[i].x)[c];
            rgb[3 * i + size_t(c)] = std::isfinite(v) && v > 0 ? v : 0.0f;
        }
    if (!stbi_write_hdr(path.c_str(), image.width, image.height, 3, rgb.data()))
        throw RenderError(path + ": cannot write file");
}

void write_exr(const std::string& path, const Image& image, const ImageMetadata& metadata) {
    try {
        Imf::Header header(image.width, image.height);
        for (const auto& [name, value] : metadata.ints) header.insert(name, Imf::IntAttribute(value));
        for (const auto& [name, value] : metadata.strings) header.insert(name, Imf::StringAttribute(value));
        const char* names[3] = {"R", "G", "B"};
        for (const char* name : names) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(path.c_str(), header);
        Imf::FrameBuffer frame;
        char* base = const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data()));
        for (int c = 0; c < 3; ++c)
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), sizeof(Color),
                                              sizeof(Color) * size_t(image.width)));
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
    } catch (const std::exception& e) {
        throw RenderError(std::string("cannot write EXR data: ") + e.what());
    }
}

// Rejects sizes no real image has, and images over the memory budget, from the size in the
// header, before anything is allocated for them (a small file may claim 65535 x 65535 pixels).
void check_read_size(const std::string& path, long long w, long long h) {
    const std::string size = std::to_string(w) + " x " + std::to_string(h);
    // In double: a PNG header's sides go up to 2^32 - 1 each, and their product times the bytes
    // a texel takes needs more than 64 bits (the double is exact below 2^53 bytes, 8 PiB).
    const double decoded = w > 0 && h > 0 ? double(w) * double(h) * double(kBytesPerTexel) : 0.0;
    constexpr double kLargest = 9e18;  // within int64_t
    const int64_t bytes = int64_t(std::min(decoded, kLargest));
    const std::string bytes_said = (decoded > kLargest ? "over " : "") + bytes_text(bytes);
    if (w <= 0 || h <= 0 || w > kMaxReadSide || h > kMaxReadSide || w * h > kMaxReadPixels)
        throw InputError(path, 0, "cannot read image: its header says " + size + " pixels" +
                                      (bytes > 0 ? ", which would take " + bytes_said + " of memory decoded" : "") +
                                      " (at most " + std::to_string(kMaxReadSide) + " on a side and " +
                                      std::to_string(kMaxReadPixels) + " pixels); use a smaller image");
    if (auto over = over_memory_budget(bytes, "its " + size + " pixels decoded", "use a smaller image"))
        throw InputError(path, 0, "cannot read image: " + *over);
}

// Float formats (EXR, Radiance HDR) can store NaN and infinity, which no renderer can use: the
// first such value is an error naming its pixel (x right, y down from the top-left).
void check_finite_pixels(const std::string& path, const Image& image, const std::vector<float>* alpha) {
    static const char* channels = "RGB";
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const Color& c = image.pixels[i];
        for (int k = 0; k < 4; ++k) {
            if (k == 3 && (!alpha || i >= alpha->size())) break;
            const float v = k < 3 ? c[k] : (*alpha)[i];
            if (std::isfinite(v)) continue;
            throw InputError(path, 0, "pixel (" + std::to_string(i % size_t(image.width)) + ", " +
                                          std::to_string(i / size_t(image.width)) + ") channel " +
                                          (k < 3 ? std::string(1, channels[k]) : std::string("A")) + " is " +
                                          (std::isnan(v) ? "NaN" : "infinite") + " (every value must be finite)");
        }
    }
}

// An EXR's R, G, B (and with alpha, A; 1 where absent) channels as floats.
Image read_exr(const std::string& path, ImageMetadata* metadata, std::vector<float>* alpha) {
    {
        // The headers come first; 16 MiB holds them unless an attribute is that big, and a
        // larger one is only checked for its size against the file's.
        std::error_code ec;
        const uint64_t size = std::filesystem::file_size(path, ec);
        std::vector<unsigned char> head(ec ? 0 : std::min<uint64_t>(size, 16u << 20));
        std::ifstream in(path, std::ios::binary);
        in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
        head.resize(size_t(in.gcount()));
        if (auto error = exr_header_error(head, ec ? head.size() : size))
            throw InputError(path, 0, "cannot read image: " + *error);
    }
    try {
        Imf::InputFile file(path.c_str());
        if (metadata) {
            *metadata = {};
            for (auto it = file.header().begin(); it != file.header().end(); ++it) {
                if (const auto* i = dynamic_cast<const Imf::IntAttribute*>(&it.attribute()))
                    metadata->ints[it.name()] = i->value();
                else if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
                    metadata->strings[it.name()] = s->value();
            }
        }
        Imath::Box2i window = file.header().dataWindow();
        long long w = (long long)window.max.x - window.min.x + 1, h = (long long)window.max.y - window.min.y + 1;
        check_read_size(path, w, h);
        Image image{int(w), int(h)};
        Imf::FrameBuffer frame;
        // Slice::Make addresses pixel (x, y) of the data window from the buffer's first pixel
        // (OpenEXR offsets by the window's origin itself: a pointer moved back by the origin here
        // would leave the buffer, undefined behaviour for an origin far from zero).
        const char* names[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c)
            frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, &image.pixels[0][c], window, sizeof(Color),
                                                    sizeof(Color) * size_t(w)));
        if (alpha) {
            alpha->assign(image.pixels.size(), 1.0f);
            frame.insert("A", Imf::Slice::Make(Imf::FLOAT, alpha->data(), window, sizeof(float),
                                               sizeof(float) * size_t(w), 1, 1, 1.0));
        }
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path, 0, std::string("cannot read EXR file: ") + e.what());
    }
}

// The formats read_image reads, by extension.
enum class ReadFormat { EightBit, Ppm, Hdr, Exr };

ReadFormat read_format_for(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tga" || ext == ".bmp") return ReadFormat::EightBit;
    if (ext == ".ppm") return ReadFormat::Ppm;
    if (ext == ".hdr") return ReadFormat::Hdr;
    if (ext == ".exr") return ReadFormat::Exr;
    throw InputError(path, 0, "cannot read image: unknown image format '" + ext +
                                  "' (readable: .png, .jpg, .jpeg, .tga, .bmp, .ppm, .hdr, .exr)");
}

// Where stb_image reads from: a file by its path, or encoded bytes in memory.
class StbSource {
public:
    explicit StbSource(const std::string& path) : path_(&path) {}
    explicit StbSource(std::span<const unsigned char> bytes) : bytes_(bytes) {}

    bool info(int* w, int* h, int* channels) const {
        return path_ ? stbi_info(path_->c_str(), w, h, channels) : stbi_info_from_memory(data(), size(), w, h, channels);
    }
    bool is_hdr() const { return path_ ? stbi_is_hdr(path_->c_str()) : stbi_is_hdr_from_memory(data(), size()); }
    bool is_16_bit() const { return path_ ? stbi_is_16_bit(path_->c_str()) : stbi_is_16_bit_from_memory(data(), size()); }
    // RGBA, 4 values per pixel.
    float* load_float(int* w, int* h, int* channels) const {
        return path_ ? stbi_loadf(path_->c_str(), w, h, channels, 4) : stbi_loadf_from_memory(data(), size(), w, h, channels, 4);
    }
    stbi_us* load_16(int* w, int* h, int* channels) const {
        return path_ ? stbi_load_16(path_->c_str(), w, h, channels, 4)
                     : stbi_load_16_from_memory(data(), size(), w, h, channels, 4);
    }
    stbi_uc* load_8(int* w, int* h, int* channels) const {
        return path_ ? stbi_load(path_->c_str(), w, h, channels, 4) : stbi_load_from_memory(data(), size(), w, h, channels, 4);
    }
    // The whole encoded data (a file read into memory).
    std::vector<unsigned char> contents() const {
        if (!path_) return {bytes_.begin(), bytes_.end()};
        std::ifstream in(*path_, std::ios::binary);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }

    // The width and height in a PNG's IHDR chunk (PNG spec 11.2.2: big-endian, right after the
    // 8-byte signature and the chunk's length and type), false when it is not a PNG.
    bool png_size(uint32_t* w, uint32_t* h) const {
        unsigned char head[24];
        if (path_) {
            std::ifstream in(*path_, std::ios::binary);
            if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return false;
        } else {
            if (bytes_.size() < sizeof head) return false;
            std::copy(bytes_.begin(), bytes_.begin() + sizeof head, head);
        }
        static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        if (!std::equal(signature, signature + 8, head) || !std::equal(head + 12, head + 16, "IHDR")) return false;
        auto be32 = [&](int at) {
            return uint32_t(head[at]) << 24 | uint32_t(head[at + 1]) << 16 | uint32_t(head[at + 2]) << 8 | head[at + 3];
        };
        *w = be32(16), *h = be32(20);
        return true;
    }

private:
    const stbi_uc* data() const { return bytes_.data(); }
    int size() const { return int(bytes_.size()); }  // bounded by read_image_with_alpha_from_memory
    const std::string* path_ = nullptr;
    std::span<const unsigned char> bytes_;
};

// PNG and JPEG (8 or 16 bits per channel) and Radiance HDR through stb_image, RGB plus alpha.
// `name` is the file in messages. A file's extension says what its data is (`format`); bytes in
// memory have none (no format), and Radiance data there is read as the floats it stores.
Image read_with_stb(const StbSource& source, const std::string& name, std::optional<ReadFormat> format,
                    OutputEncoding encoding, std::vector<float>* alpha) {
    int w = 0, h = 0, channels = 0;
    if (!source.info(&w, &h, &channels)) {
        // stb refuses a PNG header of over 2^30 bytes of pixels as an "unknown image type": the
        // header's own size says what it would take.
        uint32_t png_w = 0, png_h = 0;
        if (source.png_size(&png_w, &png_h)) check_read_size(name, png_w, png_h);
        throw InputError(name, 0, std::string("cannot read image: ") + stbi_failure_reason());
    }
    check_read_size(name, w, h);
    const bool hdr = source.is_hdr();
    // stb would convert either way, through a gamma of 2.2: the extension must say what the data is.
    if (format == ReadFormat::Hdr && !hdr) throw InputError(name, 0, "cannot read image: not a Radiance HDR (RGBE) file");
    if (format && format != ReadFormat::Hdr && hdr)
        throw InputError(name, 0, "cannot read image: a Radiance HDR file needs the .hdr extension");
    if (hdr)
        if (auto error = radiance_run_length_error(source.contents()))
            throw InputError(name, 0, "cannot read image: " + *error);
    Image image(w, h);
    if (alpha) alpha->assign(image.pixels.size(), 1.0f);
    const size_t n = image.pixels.size();
    auto store = [&](auto* data, float divisor, bool decode) {
        if (!data) throw InputError(name, 0, std::string("cannot read image: ") + stbi_failure_reason());
        for (size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) {
                const float v = float(data[4 * i + c]) / divisor;  // k / 255 exactly, as PNG defines
                image.pixels[i][c] = decode && encoding == OutputEncoding::Srgb ? srgb_to_linear(v) : v;
            }
            // Alpha is coverage, never gamma-encoded.
            if (alpha) (*alpha)[i] = float(data[4 * i + 3]) / divisor;
        }
        stbi_image_free(data);
    };
    if (hdr)
        store(source.load_float(&w, &h, &channels), 1.0f, false);
    else if (source.is_16_bit())
        store(source.load_16(&w, &h, &channels), 65535.0f, true);
    else
        store(source.load_8(&w, &h, &channels), 255.0f, true);
    return image;
}

// Whether encoded bytes start as a PNG (its 8-byte signature, PNG spec 5.2), a JPEG (an SOI
// marker and the next marker's FF, ITU T.81 B.1.1.3) or a Radiance file ("#?", its magic line)
// does: the formats read_image reads through stb.
bool has_stb_signature(std::span<const unsigned char> bytes) {
    auto starts_with = [&](std::initializer_list<unsigned char> prefix) {
        return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
    };
    return starts_with({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}) || starts_with({0xff, 0xd8, 0xff}) ||
           starts_with({'#', '?'});
}

}  // namespace

ImageFormat image_format_for(const std::string& path) {
    std::string ext = lower_extension(path);
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".ppm") return ImageFormat::Ppm;
    if (ext == ".exr") return ImageFormat::Exr;
    if (ext == ".hdr") return ImageFormat::Hdr;
    throw InputError(path, 0, "unknown output format '" + ext + "' (use .png, .ppm, .exr or .hdr)");
}

ImageFormat check_output_path(const std::string& path) {
    ImageFormat format = image_format_for(path);
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder))
        throw InputError(path, 0, "cannot write file: folder " + folder.string() + " does not exist");
    return format;
}

void write_image(const std::string& path, const Image& image, OutputEncoding encoding,
                 const ImageMetadata& metadata) {
    ImageFormat format = check_output_path(path);
    if (format != ImageFormat::Exr && !metadata.empty())
        throw InputError(path, 0, "image attributes can only be stored in an .exr file");
    // A unique temporary name in the same folder, so the final rename is atomic.
    static std::atomic<int> counter{0};
    std::string temporary = path + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
    try {
        switch (format) {
            case ImageFormat::Png: write_png(temporary, image, encoding); break;
            case ImageFormat::Ppm: write_ppm(temporary, image, encoding); break;
            case ImageFormat::Exr: write_exr(temporary, image, metadata); break;
            case ImageFormat::Hdr: write_hdr(temporary, image); break;
        }
        std::error_code ec;
        std::filesystem::rename(temporary, path, ec);
        if (ec) throw RenderError(path + ": cannot write file: " + ec.message());
    } catch (const RenderError& e) {
        std::error_code ec;
        std::filesystem::remove(temporary, ec);
        std::string what = e.what();
        if (what.rfind(path, 0) == 0) throw;
        throw RenderError(path + ": " + what);
    }
}

// Binary PPM (P6, maxval 255), the format write_ppm writes; checked strictly, since stb's
// reader accepts truncated files.
Image read_ppm(const std::string& path, OutputEncoding encoding) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot read image: cannot open file");
    std::string magic;
    long long w = 0, h = 0, maxval = 0;
    in >> magic >> w >> h >> maxval;
    if (!in || magic != "P6" || w <= 0 || h <= 0 || maxval != 255)
        throw InputError(path, 0, "cannot read image: not a binary 8-bit PPM file (expected 'P6 WIDTH HEIGHT 255')");
    check_read_size(path, w, h);
    in.get();  // the single white-space character before the pixels
    std::vector<uint8_t> bytes(size_t(w * h * 3));
    in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
    if (in.gcount() != std::streamsize(bytes.size()))
        throw InputError(path, 0, "cannot read image: PPM pixel data is shorter than " + std::to_string(w) + "x" +
                                      std::to_string(h));
    Image image(static_cast<int>(w), static_cast<int>(h));
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            float v = bytes[3 * i + c] / 255.0f;
            image.pixels[i][c] = encoding == OutputEncoding::Srgb ? srgb_to_linear(v) : v;
        }
    return image;
}

Image read_image(const std::string& path, OutputEncoding encoding, ImageMetadata* metadata) {
    if (metadata) *metadata = {};
    const ReadFormat format = read_format_for(path);
    if (format == ReadFormat::Ppm) return read_ppm(path, encoding);
    Image image = format == ReadFormat::Exr ? read_exr(path, metadata, nullptr)
                                            : read_with_stb(StbSource(path), path, format, encoding, nullptr);
    check_finite_pixels(path, image, nullptr);
    return image;
}

ImageWithAlpha read_image_with_alpha(const std::string& path, OutputEncoding encoding) {
    const ReadFormat format = read_format_for(path);
    ImageWithAlpha result;
    if (format == ReadFormat::Exr) {
        result.color = read_exr(path, nullptr, &result.alpha);
    } else if (format == ReadFormat::Ppm) {
        result.color = read_ppm(path, encoding);
        result.alpha.assign(result.color.pixels.size(), 1.0f);
    } else {
        result.color = read_with_stb(StbSource(path), path, format, encoding, &result.alpha);
    }
    check_finite_pixels(path, result.color, &result.alpha);
    return result;
}

ImageWithAlpha read_image_with_alpha_from_memory(std::span<const unsigned char> bytes, const std::string& name,
                                                 OutputEncoding encoding, std::string_view type) {
    if (bytes.empty()) throw InputError(name, 0, "cannot read image: it has no data");
    // stb counts bytes in an int; no image within kMaxReadPixels needs more than 1 GiB encoded.
    if (bytes.size() > size_t(1) << 30) throw InputError(name, 0, "cannot read image: over 1 GiB of encoded data");
    const bool eight_bit = type == "tga" || type == "bmp";  // no signature of their own: only when named
    if (!eight_bit && !has_stb_signature(bytes))
        throw InputError(name, 0, "cannot read image: not PNG, JPEG or Radiance HDR data");
    ImageWithAlpha result;
    result.color = read_with_stb(StbSource(bytes), name, eight_bit ? std::optional(ReadFormat::EightBit) : std::nullopt, encoding,
                                 &result.alpha);
    check_finite_pixels(name, result.color, &result.alpha);
    return result;
}

}  // namespace senca
