// Image files: PNG/PPM/EXR round trips, the 8-bit encodings, format names and atomic writes;
// reading JPEG, Radiance HDR and alpha.
#include "core/image_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/error.h"
#include "core/image.h"
#include "test_support.h"

#include <stb/stb_image_write.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>

using namespace senca;
namespace fs = std::filesystem;

namespace {

using test::files_in;
using test::read_bytes;

// A 5x3 image of code values k / 255 with every pixel different.
Image code_image() {
    Image image(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            int k = 17 * (y * 5 + x);  // 0, 17, ..., 238
            image.at(x, y) = Color(k / 255.0f, (255 - k) / 255.0f, ((k * 7) % 256) / 255.0f);
        }
    return image;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// encode_8bit and the sRGB transfer function

TEST(Encode8bit, KnownValues) {
    EXPECT_EQ(encode_8bit(0.5f, OutputEncoding::Srgb), 188);
    EXPECT_EQ(encode_8bit(0.5f, OutputEncoding::Linear), 128);
    EXPECT_EQ(encode_8bit(0.0f, OutputEncoding::Srgb), 0);
    EXPECT_EQ(encode_8bit(0.0f, OutputEncoding::Linear), 0);
    EXPECT_EQ(encode_8bit(1.0f, OutputEncoding::Srgb), 255);
    EXPECT_EQ(encode_8bit(1.0f, OutputEncoding::Linear), 255);
    EXPECT_EQ(encode_8bit(0.25f, OutputEncoding::Linear), 64);   // 63.75
    EXPECT_EQ(encode_8bit(0.75f, OutputEncoding::Linear), 191);  // 191.25
    EXPECT_EQ(encode_8bit(0.25f, OutputEncoding::Srgb), 137);    // 255 * 0.5371 = 136.96
    EXPECT_EQ(encode_8bit(0.75f, OutputEncoding::Srgb), 225);    // 255 * 0.8808 = 224.61
    // Linear 0.0031308 is where the sRGB curve's linear segment ends: 12.92 * it = 0.04045.
    EXPECT_EQ(encode_8bit(0.0031308f, OutputEncoding::Srgb), 10);  // 255 * 0.04045 = 10.31
    EXPECT_EQ(encode_8bit(0.001f, OutputEncoding::Srgb), 3);       // 255 * 0.01292 = 3.29
}

TEST(Encode8bit, ClampsOutOfRange) {
    for (OutputEncoding e : {OutputEncoding::Srgb, OutputEncoding::Linear}) {
        EXPECT_EQ(encode_8bit(1.0001f, e), 255);
        EXPECT_EQ(encode_8bit(2.0f, e), 255);
        EXPECT_EQ(encode_8bit(1e30f, e), 255);
        EXPECT_EQ(encode_8bit(-0.5f, e), 0);
        EXPECT_EQ(encode_8bit(-1e30f, e), 0);
    }
}

TEST(Encode8bit, LinearIsRound255TimesTheValue) {
    for (int i = 0; i <= 1000; ++i) {
        float v = i / 1000.0f;
        double exact = 255.0 * v;  // encode_8bit multiplies in double: exact even near halves (0.7f)
        EXPECT_EQ(encode_8bit(v, OutputEncoding::Linear), int(std::lround(exact))) << v;
    }
    for (int k = 0; k <= 255; ++k) EXPECT_EQ(encode_8bit(k / 255.0f, OutputEncoding::Linear), k);
}

TEST(Encode8bit, SrgbIsMonotonicAndMatchesTheFormula) {
    int previous = 0;
    for (int i = 0; i <= 2000; ++i) {
        double v = i / 2000.0;
        double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
        int code = encode_8bit(float(v), OutputEncoding::Srgb);
        EXPECT_NEAR(code, 255.0 * s, 0.5 + 1e-3) << v;
        EXPECT_GE(code, previous) << v;
        previous = code;
    }
}

TEST(Srgb, TransferFunctionValues) {
    EXPECT_FLOAT_EQ(linear_to_srgb(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(linear_to_srgb(1.0f), 1.0f);
    EXPECT_NEAR(linear_to_srgb(0.5f), 0.735357f, 1e-5);
    EXPECT_NEAR(linear_to_srgb(0.002f), 12.92f * 0.002f, 1e-7);
    EXPECT_NEAR(linear_to_srgb(0.18f), 0.461356f, 1e-5);  // middle grey
    EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5);
    EXPECT_NEAR(srgb_to_linear(0.04f), 0.04f / 12.92f, 1e-7);
    EXPECT_NEAR(srgb_to_linear(188 / 255.0f), 0.502886f, 1e-5);
    // Both clamp their input to [0, 1].
    EXPECT_FLOAT_EQ(linear_to_srgb(3.0f), 1.0f);
    EXPECT_FLOAT_EQ(linear_to_srgb(-1.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(3.0f), 1.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(-1.0f), 0.0f);
}

TEST(Srgb, DecodeInvertsEncode) {
    for (int i = 0; i <= 1000; ++i) {
        float v = i / 1000.0f;
        EXPECT_NEAR(srgb_to_linear(linear_to_srgb(v)), v, 2e-6) << v;
        EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 2e-6) << v;
    }
    // The curve is continuous where its two pieces meet.
    // (the slope there is 12.92, so a step of 1e-7 moves it by 1.3e-6)
    EXPECT_NEAR(linear_to_srgb(0.0031308f), linear_to_srgb(0.0031309f), 2e-6);
    EXPECT_NEAR(srgb_to_linear(0.04045f), srgb_to_linear(0.040451f), 2e-7);
}

// ---------------------------------------------------------------------------------------------
// image_format_for

TEST(ImageFormat, ByExtensionInAnyCase) {
    EXPECT_EQ(image_format_for("out.png"), ImageFormat::Png);
    EXPECT_EQ(image_format_for("out.PNG"), ImageFormat::Png);
    EXPECT_EQ(image_format_for("a/b.c/out.Png"), ImageFormat::Png);
    EXPECT_EQ(image_format_for("out.ppm"), ImageFormat::Ppm);
    EXPECT_EQ(image_format_for("OUT.PPM"), ImageFormat::Ppm);
    EXPECT_EQ(image_format_for("/tmp/x.exr"), ImageFormat::Exr);
    EXPECT_EQ(image_format_for("x.ExR"), ImageFormat::Exr);
    EXPECT_EQ(image_format_for("x.tar.png"), ImageFormat::Png);
}

TEST(ImageFormat, UnknownExtensionsAreInputErrors) {
    struct Case {
        std::string path, ext;
    };
    for (const Case& c : {Case{"out.jpg", ".jpg"}, Case{"out.png.jpg", ".jpg"}, Case{"dir/out.tiff", ".tiff"},
                          Case{"out.", "."}, Case{"out", ""}, Case{"dir.png/out", ""}, Case{"out.pngx", ".pngx"}}) {
        SCOPED_TRACE(c.path);
        try {
            image_format_for(c.path);
            ADD_FAILURE() << "no error for " << c.path;
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), c.path);
            EXPECT_EQ(e.line(), 0);
            EXPECT_EQ(e.message(), "unknown output format '" + c.ext + "' (use .png, .ppm, .exr or .hdr)");
            EXPECT_EQ(std::string(e.what()), c.path + ": " + e.message());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// round trips

TEST(ImageRoundTrip, PngLinearIsExactForCodeValues) {
    std::string dir = test::scratch_dir();
    Image image = code_image();
    write_image(dir + "/a.png", image, OutputEncoding::Linear);
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"a.png"});
    EXPECT_EQ(read_bytes(dir + "/a.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    Image back = read_image(dir + "/a.png", OutputEncoding::Linear);
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            EXPECT_EQ(back.at(x, y).x, image.at(x, y).x) << x << "," << y;
            EXPECT_EQ(back.at(x, y).y, image.at(x, y).y) << x << "," << y;
            EXPECT_EQ(back.at(x, y).z, image.at(x, y).z) << x << "," << y;
        }
}

TEST(ImageRoundTrip, PngSrgbDecodesBackToLinear) {
    std::string dir = test::scratch_dir();
    Image image(4, 2);
    const float values[8] = {0.0f, 0.001f, 0.05f, 0.18f, 0.5f, 0.75f, 0.99f, 1.0f};
    for (int i = 0; i < 8; ++i) image.pixels[i] = Color(values[i], values[7 - i], 0.5f);
    write_image(dir + "/s.png", image, OutputEncoding::Srgb);
    Image back = read_image(dir + "/s.png", OutputEncoding::Srgb);
    Image raw = read_image(dir + "/s.png", OutputEncoding::Linear);
    ASSERT_EQ(back.width, 4);
    ASSERT_EQ(back.height, 2);
    for (int i = 0; i < 8; ++i) {
        // The file holds the sRGB code; reading it back with Srgb undoes the curve.
        EXPECT_EQ(int(std::lround(raw.pixels[i].x * 255)), encode_8bit(values[i], OutputEncoding::Srgb)) << i;
        EXPECT_FLOAT_EQ(back.pixels[i].x, srgb_to_linear(encode_8bit(values[i], OutputEncoding::Srgb) / 255.0f)) << i;
        EXPECT_EQ(encode_8bit(back.pixels[i].x, OutputEncoding::Srgb), encode_8bit(values[i], OutputEncoding::Srgb)) << i;
        EXPECT_NEAR(back.pixels[i].x, values[i], 0.01f) << i;
    }
    EXPECT_EQ(int(std::lround(raw.pixels[0].z * 255)), 188);  // linear 0.5
}

TEST(ImageRoundTrip, PpmHeaderAndBytes) {
    std::string dir = test::scratch_dir();
    Image image = code_image();
    write_image(dir + "/a.ppm", image, OutputEncoding::Linear);
    std::string bytes = read_bytes(dir + "/a.ppm");
    const std::string header = "P6\n5 3\n255\n";
    ASSERT_EQ(bytes.size(), header.size() + 5 * 3 * 3);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    for (int i = 0; i < 15; ++i) {
        int k = 17 * i;
        EXPECT_EQ(uint8_t(bytes[header.size() + 3 * i + 0]), k) << i;
        EXPECT_EQ(uint8_t(bytes[header.size() + 3 * i + 1]), 255 - k) << i;
        EXPECT_EQ(uint8_t(bytes[header.size() + 3 * i + 2]), (k * 7) % 256) << i;
    }
    Image back = read_image(dir + "/a.ppm", OutputEncoding::Linear);
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    for (size_t i = 0; i < back.pixels.size(); ++i) {
        EXPECT_EQ(back.pixels[i].x, image.pixels[i].x) << i;
        EXPECT_EQ(back.pixels[i].y, image.pixels[i].y) << i;
        EXPECT_EQ(back.pixels[i].z, image.pixels[i].z) << i;
    }
}

TEST(ImageRoundTrip, PpmSrgbBytes) {
    std::string dir = test::scratch_dir();
    Image image(2, 1);
    image.at(0, 0) = Color(0.5f, 0.25f, 2.0f);
    image.at(1, 0) = Color(0.0f, 1.0f, -1.0f);
    write_image(dir + "/s.ppm", image, OutputEncoding::Srgb);
    EXPECT_EQ(read_bytes(dir + "/s.ppm"), std::string("P6\n2 1\n255\n\xbc\x89\xff\x00\xff\x00", 17));
    write_image(dir + "/l.ppm", image, OutputEncoding::Linear);
    EXPECT_EQ(read_bytes(dir + "/l.ppm"), std::string("P6\n2 1\n255\n\x80\x40\xff\x00\xff\x00", 17));
}

TEST(ImageRoundTrip, ExrKeepsLinearFloatsExactly) {
    std::string dir = test::scratch_dir();
    Image image(7, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 7; ++x)
            image.at(x, y) = Color(0.1f * x + 0.013f * y, 2.5f * y + 1e-4f, x == 3 ? 1000.0f : 1.0f / (1 + x + y));
    // Encoding applies to 8-bit files only: EXR is always the linear floats.
    for (OutputEncoding e : {OutputEncoding::Srgb, OutputEncoding::Linear}) {
        write_image(dir + "/a.exr", image, e);
        EXPECT_EQ(files_in(dir), std::vector<std::string>{"a.exr"});
        for (OutputEncoding read_as : {OutputEncoding::Srgb, OutputEncoding::Linear}) {
            Image back = read_image(dir + "/a.exr", read_as);
            ASSERT_EQ(back.width, 7);
            ASSERT_EQ(back.height, 4);
            for (int y = 0; y < 4; ++y)
                for (int x = 0; x < 7; ++x) {
                    EXPECT_EQ(back.at(x, y).x, image.at(x, y).x) << x << "," << y;
                    EXPECT_EQ(back.at(x, y).y, image.at(x, y).y) << x << "," << y;
                    EXPECT_EQ(back.at(x, y).z, image.at(x, y).z) << x << "," << y;
                }
        }
    }
}

TEST(ImageRoundTrip, OnePixelAndWideImages) {
    std::string dir = test::scratch_dir();
    Image dot(1, 1, Color(1, 0, 0.5f));
    Image wide(300, 1);
    for (int x = 0; x < 300; ++x) wide.at(x, 0) = Color((x % 256) / 255.0f, 0, 1);
    for (const char* ext : {".png", ".ppm", ".exr"}) {
        SCOPED_TRACE(ext);
        write_image(dir + "/dot" + ext, dot, OutputEncoding::Linear);
        Image a = read_image(dir + "/dot" + ext, OutputEncoding::Linear);
        ASSERT_EQ(a.width, 1);
        ASSERT_EQ(a.height, 1);
        EXPECT_EQ(a.at(0, 0).x, 1.0f);
        EXPECT_EQ(a.at(0, 0).y, 0.0f);
        EXPECT_NEAR(a.at(0, 0).z, 0.5f, 0.51f / 255);  // 128 / 255 for PNG and PPM
        write_image(dir + "/wide" + ext, wide, OutputEncoding::Linear);
        Image b = read_image(dir + "/wide" + ext, OutputEncoding::Linear);
        ASSERT_EQ(b.width, 300);
        ASSERT_EQ(b.height, 1);
        for (int x = 0; x < 300; ++x) ASSERT_EQ(b.at(x, 0).x, wide.at(x, 0).x) << x;
    }
}

// ---------------------------------------------------------------------------------------------
// read_image errors

TEST(ReadImage, MissingOrCorruptFilesAreInputErrors) {
    std::string dir = test::scratch_dir();
    test::write_file(dir, "junk.png", "this is not a PNG file");
    test::write_file(dir, "junk.exr", "this is not an EXR file");
    test::write_file(dir, "junk.ppm", "this is not a PPM file");
    for (const std::string name : {"missing.png", "missing.ppm", "missing.exr", "junk.png", "junk.exr", "junk.ppm"}) {
        std::string path = dir + "/" + name;
        SCOPED_TRACE(path);
        try {
            read_image(path, OutputEncoding::Linear);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), path);
            EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot read", 0), 0u) << e.what();
        }
    }
    EXPECT_THROW(read_image(dir + "/junk.jpg", OutputEncoding::Linear), InputError);
}

TEST(ReadImage, MalformedPpmIsAnInputError) {
    std::string dir = test::scratch_dir();
    test::write_file(dir, "header.ppm", "P6\nwidth height\n");
    test::write_file(dir, "short.ppm", "P6\n4 4\n255\nxx");
    EXPECT_THROW(read_image(dir + "/header.ppm", OutputEncoding::Linear), InputError);
    EXPECT_THROW(read_image(dir + "/short.ppm", OutputEncoding::Linear), InputError);
}

// ---------------------------------------------------------------------------------------------
// atomic writes

TEST(WriteImage, ReplacesAnExistingFileAndLeavesNoTemporary) {
    std::string dir = test::scratch_dir();
    for (const char* ext : {".png", ".ppm", ".exr"}) {
        SCOPED_TRACE(ext);
        std::string path = dir + "/out" + ext;
        write_image(path, Image(2, 2, Color(1, 1, 1)), OutputEncoding::Linear);
        write_image(path, Image(3, 1, Color(0, 0.5f, 1)), OutputEncoding::Linear);
        Image back = read_image(path, OutputEncoding::Linear);
        EXPECT_EQ(back.width, 3);
        EXPECT_EQ(back.height, 1);
        EXPECT_EQ(back.at(2, 0).x, 0.0f);
        EXPECT_EQ(back.at(2, 0).z, 1.0f);
    }
    EXPECT_EQ(files_in(dir), (std::vector<std::string>{"out.exr", "out.png", "out.ppm"}));
}

TEST(WriteImage, ReplacesAFileOfAnyContent) {
    std::string dir = test::scratch_dir();
    std::string path = test::write_file(dir, "x.png", std::string(100000, 'z'));
    write_image(path, Image(1, 1), OutputEncoding::Srgb);
    std::string bytes = read_bytes(path);
    EXPECT_LT(bytes.size(), 1000u);
    EXPECT_EQ(bytes.substr(0, 4), "\x89PNG");
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"x.png"});
}

// A folder that does not exist is bad input (the command's exit status 2), found before writing.
TEST(WriteImage, IntoAMissingFolderThrowsInputErrorAndLeavesNothing) {
    std::string dir = test::scratch_dir();
    for (const char* ext : {".png", ".ppm", ".exr"}) {
        SCOPED_TRACE(ext);
        std::string path = dir + "/missing/out" + ext;
        try {
            write_image(path, Image(4, 4, Color(0.5f)), OutputEncoding::Srgb);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()), path + ": cannot write file: folder " + dir + "/missing does not exist");
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not an InputError: " << e.what();
        }
        EXPECT_FALSE(fs::exists(dir + "/missing"));
    }
    EXPECT_EQ(files_in(dir), std::vector<std::string>{});
}

// A write that fails (here the name is a folder's) is a RenderError naming the output, not its temporary file.
TEST(WriteImage, FailedWriteMessageNamesTheOutputFile) {
    std::string dir = test::scratch_dir();
    for (const char* ext : {".png", ".ppm", ".exr"}) {
        std::string path = dir + "/out" + ext;
        fs::create_directory(path);
        try {
            write_image(path, Image(4, 4), OutputEncoding::Srgb);
            ADD_FAILURE() << "no error";
        } catch (const RenderError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot write", 0), 0u) << e.what();
            EXPECT_EQ(std::string(e.what()).find(".tmp-"), std::string::npos) << e.what();
        }
    }
}

TEST(WriteImage, FailedRenameRemovesTheTemporary) {
    // The output path is an existing non-empty folder: the temporary file is written, the rename
    // onto the folder fails, and the temporary is removed again.
    std::string dir = test::scratch_dir();
    test::write_file(dir, "taken.png/inside", "x");
    for (const char* name : {"taken.png"}) {
        std::string path = dir + "/" + name;
        EXPECT_THROW(write_image(path, Image(2, 2), OutputEncoding::Linear), RenderError);
    }
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"taken.png"});
    EXPECT_TRUE(fs::is_directory(dir + "/taken.png"));
    EXPECT_EQ(files_in(dir + "/taken.png"), std::vector<std::string>{"inside"});
}

TEST(WriteImage, UnknownExtensionThrowsInputErrorAndWritesNothing) {
    std::string dir = test::scratch_dir();
    EXPECT_THROW(write_image(dir + "/out.jpg", Image(2, 2), OutputEncoding::Linear), InputError);
    EXPECT_THROW(write_image(dir + "/out", Image(2, 2), OutputEncoding::Linear), InputError);
    EXPECT_EQ(files_in(dir), std::vector<std::string>{});
}

TEST(WriteImage, RepeatedWritesUseFreshTemporariesAndLeaveOneFile) {
    std::string dir = test::scratch_dir();
    std::string path = dir + "/frame.png";
    for (int i = 0; i < 20; ++i) write_image(path, Image(2, 1, Color(i / 255.0f)), OutputEncoding::Linear);
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"frame.png"});
    EXPECT_EQ(read_image(path, OutputEncoding::Linear).at(1, 0).x, 19 / 255.0f);
}

// ---------------------------------------------------------------------------------------------
// reading JPEG, Radiance HDR and alpha

TEST(ReadImage, RadianceHdrKeepsFloatsToRgbePrecision) {
    std::string dir = test::scratch_dir();
    // Values over 1 and a tiny one: RGBE stores an 8-bit mantissa per channel against a shared
    // exponent, so each channel is exact to 1/256 of the pixel's largest channel (rounded down).
    const float pixels[] = {1000, 500, 2, 0.25f, 0.5f, 1, 0.001f, 0.002f, 0.004f, 3, 3, 3, 0, 0, 0, 65, 1, 0.5f};
    ASSERT_TRUE(stbi_write_hdr((dir + "/sky.hdr").c_str(), 3, 2, 3, pixels));
    for (OutputEncoding encoding : {OutputEncoding::Linear, OutputEncoding::Srgb}) {  // floats: no decoding
        Image image = read_image(dir + "/sky.hdr", encoding);
        ASSERT_EQ(image.width, 3);
        ASSERT_EQ(image.height, 2);
        for (int i = 0; i < 6; ++i) {
            const float* p = pixels + 3 * i;
            const float largest = std::max({p[0], p[1], p[2]});
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.pixels[size_t(i)][c], p[c], largest / 128) << i << " " << c;
        }
    }
    // The extension must say what the data is: stb would otherwise convert through a gamma.
    fs::copy_file(dir + "/sky.hdr", dir + "/sky.png");
    try {
        read_image(dir + "/sky.png", OutputEncoding::Linear);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), dir + "/sky.png");
        EXPECT_NE(std::string(e.what()).find("needs the .hdr extension"), std::string::npos) << e.what();
    }
    write_image(dir + "/flat.png", code_image(), OutputEncoding::Linear);
    fs::copy_file(dir + "/flat.png", dir + "/flat.hdr");
    EXPECT_THROW(read_image(dir + "/flat.hdr", OutputEncoding::Linear), InputError);
}

// stb_image loops forever on a run-length count of 0, which a truncated file gives (it reads
// zeros past the end): refused, from a file and from memory, while whole run-length files read.
TEST(ReadImage, RadianceRunLengthCountOfZeroIsRefused) {
    std::string dir = test::scratch_dir();
    const std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 9\n";
    std::string row = std::string("\x02\x02\x00\x09", 4);
    for (char component : {'d', '2', '\x19', '\x82'}) row += std::string(1, char(128 + 9)) + component;
    test::write_file(dir, "whole.hdr", header + row + row);
    const Image whole = read_image(dir + "/whole.hdr", OutputEncoding::Linear);
    ASSERT_EQ(whole.width, 9);
    EXPECT_EQ(whole.pixels[17].x, 100.0f / 64);  // mantissa 100 times 2^(130 - 128 - 8)
    for (const std::string& data : {header + row + row.substr(0, 7), header + row + std::string("\x02\x02\x00\x09\x00", 5)}) {
        test::write_file(dir, "cut.hdr", data);
        try {
            read_image(dir + "/cut.hdr", OutputEncoding::Linear);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()), dir + "/cut.hdr: cannot read image: scanline 1: a run-length count of 0 (truncated or corrupt data)");
        }
        const std::vector<unsigned char> bytes(data.begin(), data.end());
        EXPECT_THROW(read_image_with_alpha_from_memory(bytes, "embedded", OutputEncoding::Linear), InputError);
    }
}

// Flat Radiance data is 4 bytes a pixel, which stb reads as zeros past the end: a few bytes
// claiming 2000 x 2000 pixels (the image_hdr fuzz target's timeout) are refused, and so is a
// run-length file whose scanline falls back to flat data it does not have; whole flat files read.
TEST(ReadImage, RadianceFlatDataShorterThanItsPixelsIsRefused) {
    const std::string dir = test::scratch_dir();
    const std::string pixel("\x40\x40\x40\x81", 4);  // RGBE: 0.5 each
    std::string whole_data = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n";
    for (int i = 0; i < 6; ++i) whole_data += pixel;
    test::write_file(dir, "whole.hdr", whole_data);
    const Image whole = read_image(dir + "/whole.hdr", OutputEncoding::Linear);
    ASSERT_EQ(whole.width, 3);
    EXPECT_EQ(whole.pixels[5].x, 0.5f);
    const std::string cases[][2] = {
        {"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2000 +X 2000\n" + pixel + pixel, "2000 x 2000"},
        {whole_data.substr(0, whole_data.size() - 4), "3 x 2"},
        {"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100 +X 1000\n" + pixel, "1000 x 100"},  // RLE width; its first scanline is flat
    };
    for (const auto& [data, size] : cases) {
        test::write_file(dir, "short.hdr", data);
        try {
            read_image(dir + "/short.hdr", OutputEncoding::Linear);
            ADD_FAILURE() << "no error for " << size;
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()),
                      dir + "/short.hdr: cannot read image: the file ends before its " + size + " pixels do (truncated data)");
        }
        const std::vector<unsigned char> bytes(data.begin(), data.end());
        EXPECT_THROW(read_image_with_alpha_from_memory(bytes, "embedded", OutputEncoding::Linear), InputError);
    }
}

// OpenEXR allocates a header attribute at the size the file claims before reading it: a 38-byte
// file claiming a 1 GiB attribute (the image_exr fuzz target's kind of finding, which took
// seconds and gigabytes) is refused from the header, and whole files still read.
// An EXR's data window may lie anywhere, e.g. left of and above the display window (overscan;
// the exr_parts fuzz target's finding: the reader moved a pointer by the window's origin, out of
// the buffer, which the sanitizer build reports): its pixels read into an image of the window's
// size, pixel (0, 0) its corner.
TEST(ReadImage, ExrDataWindowAwayFromTheOriginReads) {
    const std::string path = test::scratch_dir() + "/overscan.exr";
    const int origin = -4000;
    Imf::Header header(Imath::Box2i({0, 0}, {99, 99}), Imath::Box2i({origin, origin}, {origin + 2, origin + 1}));
    for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    std::vector<float> values(3 * 2 * 3);
    for (size_t i = 0; i < values.size(); ++i) values[i] = float(i);
    {
        Imf::OutputFile file(path.c_str(), header);
        Imf::FrameBuffer frame;
        const Imath::Box2i window = header.dataWindow();
        for (int c = 0; c < 3; ++c)
            frame.insert(std::string(1, "RGB"[c]),
                         Imf::Slice::Make(Imf::FLOAT, &values[size_t(c)], window, 3 * sizeof(float), 9 * sizeof(float)));
        file.setFrameBuffer(frame);
        file.writePixels(2);
    }
    const Image image = read_image(path, OutputEncoding::Linear);
    ASSERT_EQ(image.width, 3);
    ASSERT_EQ(image.height, 2);
    for (size_t i = 0; i < 6; ++i)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(image.pixels[i][c], float(3 * i + size_t(c))) << i << " " << c;
}

TEST(ReadImage, ExrAttributeLargerThanTheFileIsRefused) {
    const std::string dir = test::scratch_dir();
    std::string exr("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
    exr += std::string("channels\0chlist\0", 16) + std::string("\x00\x00\x00\x40", 4) + "RGB";
    test::write_file(dir, "bomb.exr", exr);
    try {
        read_image(dir + "/bomb.exr", OutputEncoding::Linear);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), dir + "/bomb.exr: cannot read image: attribute 'channels' of header 0 claims "
                                                 "1073741824 bytes, more than the 3 left in the file");
    }
    write_image(dir + "/whole.exr", code_image(), OutputEncoding::Linear);
    EXPECT_EQ(read_image(dir + "/whole.exr", OutputEncoding::Linear).width, code_image().width);
}

TEST(ReadImage, JpegDecodesToLinear) {
    std::string dir = test::scratch_dir();
    // A flat 16 x 16 JPEG at quality 100: the DCT keeps a flat block within 1 code value.
    std::vector<uint8_t> bytes(16 * 16 * 3);
    for (size_t i = 0; i < bytes.size(); i += 3) {
        bytes[i] = 200;
        bytes[i + 1] = 100;
        bytes[i + 2] = 30;
    }
    ASSERT_TRUE(stbi_write_jpg((dir + "/flat.jpg").c_str(), 16, 16, 3, bytes.data(), 100));
    Image raw = read_image(dir + "/flat.jpg", OutputEncoding::Linear);
    Image decoded = read_image(dir + "/flat.jpg", OutputEncoding::Srgb);
    ASSERT_EQ(raw.width, 16);
    const float expected[3] = {200, 100, 30};
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(raw.at(7, 9)[c], expected[c] / 255, 1.5f / 255);
        EXPECT_NEAR(decoded.at(7, 9)[c], srgb_to_linear(raw.at(7, 9)[c]), 1e-6f);
    }
    fs::copy_file(dir + "/flat.jpg", dir + "/flat.jpeg");
    EXPECT_EQ(read_image(dir + "/flat.jpeg", OutputEncoding::Linear).at(0, 0).x, raw.at(0, 0).x);
}

TEST(ReadImage, AlphaIsLinearAndOneWhereAbsent) {
    std::string dir = test::scratch_dir();
    const uint8_t rgba[] = {255, 128, 0, 0, 10, 20, 30, 64, 0, 0, 0, 255};
    ASSERT_TRUE(stbi_write_png((dir + "/a.png").c_str(), 3, 1, 4, rgba, 12));
    ImageWithAlpha image = read_image_with_alpha(dir + "/a.png", OutputEncoding::Srgb);
    ASSERT_EQ(image.color.width, 3);
    ASSERT_EQ(image.alpha.size(), 3u);
    EXPECT_EQ(image.alpha[0], 0.0f);
    EXPECT_EQ(image.alpha[1], 64 / 255.0f);  // never sRGB-decoded
    EXPECT_EQ(image.alpha[2], 1.0f);
    EXPECT_NEAR(image.color.at(1, 0).z, srgb_to_linear(30 / 255.0f), 1e-7f);
    // Formats and files without alpha: 1 everywhere.
    for (const char* ext : {".png", ".ppm", ".exr"}) {
        SCOPED_TRACE(ext);
        write_image(dir + "/rgb" + ext, code_image(), OutputEncoding::Linear);
        ImageWithAlpha rgb = read_image_with_alpha(dir + "/rgb" + ext, OutputEncoding::Linear);
        ASSERT_EQ(rgb.alpha.size(), rgb.color.pixels.size());
        for (float a : rgb.alpha) ASSERT_EQ(a, 1.0f);
        EXPECT_EQ(rgb.color.at(2, 1).x, read_image(dir + "/rgb" + ext, OutputEncoding::Linear).at(2, 1).x);
    }
}

// A 1 x 1 PNG whose header (IHDR width and height, big-endian at bytes 16 and 20) is rewritten to
// claim w x h pixels: a decompression bomb's header, which stb_image does not check against its
// data (nor the chunk's CRC) until it decodes.
std::string png_claiming(const std::string& dir, const std::string& name, uint32_t w, uint32_t h) {
    const std::string path = dir + "/" + name;
    write_image(path, Image(1, 1, Color(0.5f)), OutputEncoding::Srgb);
    std::string bytes = test::read_bytes(path);
    for (int i = 0; i < 4; ++i) {
        bytes[size_t(16 + i)] = char((w >> (24 - 8 * i)) & 0xff);
        bytes[size_t(20 + i)] = char((h >> (24 - 8 * i)) & 0xff);
    }
    return test::write_file(dir, name, bytes);
}

TEST(ReadImage, DecompressionBombsAreRefusedFromTheirHeader) {
    const std::string dir = test::scratch_dir();
    const std::string bomb = png_claiming(dir, "bomb.png", 65535, 65535);
    ASSERT_LT(test::read_bytes(bomb).size(), 100u);
    try {
        read_image(bomb, OutputEncoding::Srgb);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  bomb + ": cannot read image: its header says 65535 x 65535 pixels, which would take 224 GiB of memory "
                         "decoded (at most 65536 on a side and 134217728 pixels); use a smaller image");
    }
    // Sides of 2^32 - 1 (found by the image_png fuzz target: their bytes overflowed 64 bits).
    const std::string widest = png_claiming(dir, "widest.png", 0xffffffffu, 0xffffffffu);
    try {
        read_image(widest, OutputEncoding::Srgb);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(widest + ": cannot read image: its header says 4294967295 x 4294967295 pixels, which would "
                                      "take over ", 0), 0u) << what;
        EXPECT_NE(what.find(" EiB of memory decoded (at most 65536 on a side"), std::string::npos) << what;
    }
    // Within the size limits but over the memory budget: 2000 x 2000 x 56 bytes = 214 MiB.
    const std::string big = png_claiming(dir, "big.png", 2000, 2000);
    setenv("SENCA_MEMORY_BUDGET_MIB", "100", 1);
    for (auto read : {+[](const std::string& p) { read_image(p, OutputEncoding::Srgb); },
                      +[](const std::string& p) {
                          const std::string b = test::read_bytes(p);
                          read_image_with_alpha_from_memory(std::span(reinterpret_cast<const unsigned char*>(b.data()), b.size()),
                                                            p, OutputEncoding::Srgb);
                      }}) {
        try {
            read(big);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()),
                      big + ": cannot read image: its 2000 x 2000 pixels decoded would take 214 MiB of memory, over the "
                            "budget of 100 MiB (SENCA_MEMORY_BUDGET_MIB); use a smaller image");
        }
    }
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
    // The command: a texture naming the bomb.
    const std::string scene = test::write_file(dir, "bomb.toml",
                                               "[[material]]\nname = \"m\"\n\ndiffuse = { texture = \"image\", file = "
                                               "\"bomb.png\" }\n[[object]]\nmesh = \"cube\"\n");
    EXPECT_EQ(test::refusal_by_both_backends(scene, scene + ":4: cannot read texture image: " + bomb +
                                                        ": cannot read image: its header says 65535 x 65535 pixels, which "
                                                        "would take 224 GiB of memory decoded (at most 65536 on a side "
                                                        "and 134217728 pixels); use a smaller image"),
              "");
}

TEST(ReadImage, NonFiniteTexelsNameTheirPixel) {
    const std::string dir = test::scratch_dir();
    Image image(3, 2, Color(0.25f));
    image.at(2, 1) = {std::numeric_limits<float>::infinity(), 0, 0};
    write_image(dir + "/inf.exr", image, OutputEncoding::Linear);
    image.at(2, 1) = {0, 0, 0};
    image.at(0, 1) = {0, 0, std::nanf("")};
    write_image(dir + "/nan.exr", image, OutputEncoding::Linear);
    auto message_of = [](const std::string& path, bool alpha) {
        try {
            if (alpha) read_image_with_alpha(path, OutputEncoding::Linear);
            else read_image(path, OutputEncoding::Linear);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    for (bool alpha : {false, true}) {
        EXPECT_EQ(message_of(dir + "/inf.exr", alpha),
                  dir + "/inf.exr: pixel (2, 1) channel R is infinite (every value must be finite)");
        EXPECT_EQ(message_of(dir + "/nan.exr", alpha), dir + "/nan.exr: pixel (0, 1) channel B is NaN (every value must be finite)");
    }
}

TEST(ReadImage, AbsurdSizesAndUnknownFormatsAreRejected) {
    std::string dir = test::scratch_dir();
    // Headers that promise 70000 x 70000 pixels (almost 5e9): rejected before any allocation.
    test::write_file(dir, "huge.ppm", "P6\n70000 70000\n255\n");
    test::write_file(dir, "huge.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 70000 +X 70000\n");
    for (const std::string name : {"huge.ppm", "huge.hdr"}) {
        const std::string path = dir + "/" + name;
        try {
            read_image(path, OutputEncoding::Linear);
            ADD_FAILURE() << name << ": no error";
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), path);
            EXPECT_NE(std::string(e.what()).find("its header says 70000 x 70000 pixels, which would take 256 GiB of memory decoded"), std::string::npos) << e.what();
        }
    }
    test::write_file(dir, "image.gif", "not read");
    try {
        read_image(dir + "/image.gif", OutputEncoding::Linear);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown image format '.gif'"), std::string::npos) << e.what();
    }
    // TGA is read (models' textures are often TGA); a broken one is a one-line error.
    test::write_file(dir, "image.tga", "not read");
    try {
        read_image(dir + "/image.tga", OutputEncoding::Linear);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), dir + "/image.tga: cannot read image: unknown image type");
    }
}

TEST(ReadImage, FromMemoryDecodesAsTheSameFile) {
    std::string dir = test::scratch_dir();
    const uint8_t rgba[] = {255, 128, 0, 0, 10, 20, 30, 64, 0, 0, 0, 255, 1, 2, 3, 4, 250, 251, 252, 253, 99, 0, 99, 128};
    ASSERT_TRUE(stbi_write_png((dir + "/a.png").c_str(), 3, 2, 4, rgba, 12));
    std::vector<uint8_t> flat(16 * 16 * 3);
    for (size_t i = 0; i < flat.size(); ++i) flat[i] = uint8_t(37 * i);
    ASSERT_TRUE(stbi_write_jpg((dir + "/b.jpg").c_str(), 16, 16, 3, flat.data(), 90));
    const float sky[] = {1000, 500, 2, 0.25f, 0.5f, 1};
    ASSERT_TRUE(stbi_write_hdr((dir + "/c.hdr").c_str(), 2, 1, 3, sky));
    // The same decoder on the same bytes: every value equal, not merely close.
    for (const char* name : {"a.png", "b.jpg", "c.hdr"})
        for (OutputEncoding encoding : {OutputEncoding::Linear, OutputEncoding::Srgb}) {
            SCOPED_TRACE(name);
            const ImageWithAlpha file = read_image_with_alpha(dir + "/" + name, encoding);
            const std::string bytes = read_bytes(dir + "/" + name);
            const ImageWithAlpha memory = read_image_with_alpha_from_memory(
                std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()), name, encoding);
            ASSERT_EQ(memory.color.width, file.color.width);
            ASSERT_EQ(memory.color.height, file.color.height);
            for (size_t i = 0; i < file.color.pixels.size(); ++i)
                for (int c = 0; c < 3; ++c) ASSERT_EQ(memory.color.pixels[i][c], file.color.pixels[i][c]) << i;
            EXPECT_EQ(memory.alpha, file.alpha);
        }
    // The hand values of the PNG: alpha linear, colour sRGB-decoded.
    const std::string png = read_bytes(dir + "/a.png");
    const ImageWithAlpha a = read_image_with_alpha_from_memory(
        std::span(reinterpret_cast<const unsigned char*>(png.data()), png.size()), "a", OutputEncoding::Srgb);
    EXPECT_EQ(a.alpha[1], 64 / 255.0f);
    EXPECT_NEAR(a.color.at(1, 0).z, srgb_to_linear(30 / 255.0f), 1e-7f);
}

TEST(ReadImage, CorruptBytesInMemoryAreOneLineErrorsNamingThem) {
    std::string dir = test::scratch_dir();
    write_image(dir + "/rgb.png", code_image(), OutputEncoding::Linear);
    const std::string png = read_bytes(dir + "/rgb.png");
    const std::string junk = "this is not an image";
    const std::string truncated = png.substr(0, 40);  // the signature and the header, no pixel data
    struct Case {
        std::string bytes, message;
    };
    for (const Case& c : {Case{junk, "image 3: cannot read image: not PNG, JPEG or Radiance HDR data"},
                          Case{"", "image 3: cannot read image: it has no data"},
                          Case{truncated, "image 3: cannot read image: "}}) {
        SCOPED_TRACE(c.message);
        try {
            read_image_with_alpha_from_memory(std::span(reinterpret_cast<const unsigned char*>(c.bytes.data()), c.bytes.size()),
                                              "image 3", OutputEncoding::Srgb);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), "image 3");
            EXPECT_EQ(std::string(e.what()).rfind(c.message, 0), 0u) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
    }
}

namespace senca {
namespace {

// Radiance HDR output: linear radiance in RGBE, read back within its 8-bit mantissa (a relative
// error below 2^-7 of the largest channel), negative values as 0, never tone mapped.
TEST(WriteImage, RadianceHdrRoundTrips) {
    const std::string path = test::scratch_dir() + "/out.hdr";
    Image image(5, 3);
    for (int i = 0; i < 15; ++i) image.pixels[size_t(i)] = Color(0.01f * float(i + 1), 3.5f * float(i), 1000.0f / float(i + 1));
    image.pixels[7] = Color(-1.0f, 0.5f, 2.0f);
    write_image(path, image, OutputEncoding::Srgb);
    const Image back = read_image(path, OutputEncoding::Srgb);
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    for (size_t i = 0; i < 15; ++i) {
        const Color& a = image.pixels[i];
        const float largest = std::max({a.x, a.y, a.z});
        for (int c = 0; c < 3; ++c) {
            const float want = std::max(0.0f, (&a.x)[c]);
            EXPECT_NEAR((&back.pixels[i].x)[c], want, largest / 128.0f) << i << " " << c;
        }
    }
    EXPECT_EQ(back.pixels[7].x, 0.0f);
}

}  // namespace
}  // namespace senca
