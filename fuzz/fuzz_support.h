// What every fuzz target (fuzz/*_fuzz.cpp) shares. A target gets arbitrary bytes and must either
// take them or refuse them with senca::InputError, the one way senca reports bad input; any other
// exception escapes LLVMFuzzerTestOneInput and is a finding, like a crash, a sanitizer report, a
// hang or running out of memory. The same targets are linked with tests/fuzz_replay.cpp in the
// normal build to replay the regression corpus (tests/corpus/<target>/).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.h"

namespace senca::fuzz {

// This process's own folder for input files (loaders that read paths get the bytes there),
// removed when the process exits.
inline const std::filesystem::path& input_folder() {
    static const std::filesystem::path folder = [] {
        std::filesystem::path p = std::filesystem::temp_directory_path() / ("senca-fuzz-" + std::to_string(getpid()));
        std::filesystem::create_directories(p);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(input_folder(), ec);
        });
        return p;
    }();
    return folder;
}

// Writes bytes to input_folder()/name (replacing the last input's file) and returns its path.
inline std::string write_input_file(std::string_view bytes, const std::string& name) {
    const std::filesystem::path path = input_folder() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    return path.string();
}

inline std::string_view as_text(const uint8_t* data, size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

// An OBJ and its MTL in one input: the MTL is what follows the first line "# MTL" (a comment
// to OBJ, so a plain OBJ file is an input too). Writes input.mtl (empty without one) beside
// input.obj, which names it with `mtllib input.mtl`; returns the OBJ's path.
inline std::string write_obj_with_mtl(std::string_view bytes) {
    constexpr std::string_view kSeparator = "\n# MTL\n";
    const size_t split = bytes.find(kSeparator);
    std::string_view obj = bytes, mtl;
    if (split != std::string_view::npos) {
        obj = bytes.substr(0, split + 1);
        mtl = bytes.substr(split + kSeparator.size());
    }
    write_input_file(mtl, "input.mtl");
    return write_input_file(obj, "input.obj");
}

// Runs f; an InputError is the expected refusal of a bad input.
template <typename F>
void refuse_bad_input(F&& f) {
    try {
        f();
    } catch (const InputError&) {
    }
}

// Loaders check what an input would cost against the memory budget before they allocate; a
// small one here, so an input over it is refused by senca rather than by libFuzzer's RSS limit.
inline void limit_memory_budget() { setenv("SENCA_MEMORY_BUDGET_MIB", "64", 1); }

}  // namespace senca::fuzz
