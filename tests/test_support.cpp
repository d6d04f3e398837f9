#include "test_support.h"

#include <algorithm>
#include <array>
#include <iterator>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace senca::test {

namespace {
// Folders handed out by scratch_dir(), removed when the test program exits.
std::vector<fs::path>& scratch_dirs() {
    static std::vector<fs::path> dirs;
    return dirs;
}
}  // namespace

std::string scratch_dir() {
    static int counter = 0;
    fs::path dir = fs::temp_directory_path() /
                   ("senca-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    if (scratch_dirs().empty())
        std::atexit([] {
            std::error_code ec;
            for (auto& d : scratch_dirs()) fs::remove_all(d, ec);
        });
    scratch_dirs().push_back(dir);
    return dir.string();
}

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
    fs::path p = fs::path(dir) / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

bool file_exists(const std::string& path) { return fs::exists(path); }

CommandResult run_command(const std::string& command) {
    CommandResult result;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer;
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
    int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

CommandResult run_senca(const std::string& args) { return run_command(std::string("'") + SENCA_EXECUTABLE + "' " + args); }

std::string refusal_by_both_backends(const std::string& input, const std::string& line) {
    const std::string out = scratch_dir() + "/refused.png";
    std::string problems;
    for (const std::string backend : {"raster", "trace --spp 2"}) {
        const CommandResult r = run_senca("render '" + input + "' -o '" + out + "' --size 32x24 --quiet --backend " + backend);
        const std::string expected = "senca: " + line + "\n";
        if (r.exit_code != 2) problems += backend + ": exit status " + std::to_string(r.exit_code) + "; ";
        if (r.output != expected) problems += backend + ": printed \"" + r.output + "\", expected \"" + expected + "\"; ";
        if (file_exists(out)) problems += backend + ": wrote " + out + "; ";
    }
    return problems;  // empty when both refused it as they should
}

std::vector<std::string> files_in(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string source_dir() { return SENCA_SOURCE_DIR; }
std::string bunny_obj() { return std::string(SENCA_BINARY_DIR) + "/assets/bunny.obj"; }

Camera looking_down(float height) {
    Camera c;
    c.projection = Projection::Orthographic;
    c.position = {0, 5, 0};
    c.look_at = {0, 0, 0};
    c.up = {0, 0, -1};
    c.ortho_height = height;
    c.near = 0.1f;
    c.far = 100;
    return c;
}

}  // namespace senca::test
