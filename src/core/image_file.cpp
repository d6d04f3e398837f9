#include "core/image_file.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

void write_ppm(const std::string& path, const Image& image, OutputEncoding encoding) {
    std::vector<uint8_t> bytes = encode_rgb8(image, encoding);
    std::ofstream out(path, std::ios::binary);
    out << "P6\n" << image.width << " " << image.height << "\n255\n";
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out) throw RenderError("cannot write PPM data");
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

Image read_exr(const std::string& path, ImageMetadata* metadata) {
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
        int w = window.max.x - window.min.x + 1, h = window.max.y - window.min.y + 1;
        Image image(w, h);
        Imf::FrameBuffer frame;
        char* base = reinterpret_cast<char*>(image.pixels.data()) -
                     (size_t(window.min.x) + size_t(window.min.y) * size_t(w)) * sizeof(Color);
        const char* names[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c)
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), sizeof(Color),
                                              sizeof(Color) * size_t(w)));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const std::exception& e) {
        throw InputError(path, 0, std::string("cannot read EXR file: ") + e.what());
    }
}

}  // namespace

ImageFormat image_format_for(const std::string& path) {
    std::string ext = lower_extension(path);
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".ppm") return ImageFormat::Ppm;
    if (ext == ".exr") return ImageFormat::Exr;
    throw InputError(path, 0, "unknown output format '" + ext + "' (use .png, .ppm or .exr)");
}

ImageFormat check_output_path(const std::string& path) {
    ImageFormat format = image_format_for(path);
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder))
        throw RenderError(path + ": cannot write file: folder " + folder.string() + " does not exist");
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
    if (!in || magic != "P6" || w <= 0 || h <= 0 || maxval != 255 || w * h > (1ll << 28))
        throw InputError(path, 0, "cannot read image: not a binary 8-bit PPM file (expected 'P6 WIDTH HEIGHT 255')");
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
    ImageFormat format = image_format_for(path);
    if (format == ImageFormat::Exr) return read_exr(path, metadata);
    if (format == ImageFormat::Ppm) return read_ppm(path, encoding);
    int w = 0, h = 0, channels = 0;
    uint8_t* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
    if (!data) throw InputError(path, 0, std::string("cannot read image: ") + stbi_failure_reason());
    Image image(w, h);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            float v = data[3 * i + c] / 255.0f;
            image.pixels[i][c] = encoding == OutputEncoding::Srgb ? srgb_to_linear(v) : v;
        }
    stbi_image_free(data);
    return image;
}

}  // namespace senca
