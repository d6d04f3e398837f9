#include "render/frame_pattern.h"

#include <cstdio>
#include <regex>

#include "core/error.h"
#include "scene/scene_loader.h"

namespace senca {

namespace {
const std::regex& pattern() {
    static const std::regex p(R"(%(0[1-9])?d)");
    return p;
}
}  // namespace

FrameRange parse_frame_range(const std::string& text, const std::string& flag) {
    std::smatch m;
    if (!std::regex_match(text, m, std::regex(R"((-?\d{1,7}):(-?\d{1,7}))")))
        throw InputError(flag + ": expected A:B (frames A to B, both included), e.g. 0:47, got '" + text + "'");
    const FrameRange r{std::stoi(m[1]), std::stoi(m[2])};
    if (r.last < r.first) throw InputError(flag + ": " + text + " ends before it starts");
    return r;
}

bool has_frame_pattern(const std::string& path) {
    size_t patterns = 0;
    for (size_t i = path.find('%'); i != std::string::npos; i = path.find('%', i + 1)) {
        std::smatch m;
        const std::string rest = path.substr(i);
        if (!std::regex_search(rest, m, pattern(), std::regex_constants::match_continuous))
            throw InputError(path, 0, "an output name takes one frame-number pattern, %d or %04d, and no other '%'");
        ++patterns;
    }
    if (patterns > 1) throw InputError(path, 0, "an output name takes one frame-number pattern (%d or %04d), not " + std::to_string(patterns));
    return patterns == 1;
}

void check_frames_in_animation(const std::string& scene_path, FrameRange range) {
    const std::optional<Animation> animation = read_scene_animation(scene_path);
    if (!animation) throw InputError(scene_path, 0, "--frames: the scene has no [animation]");
    if (range.first < animation->start || range.last > animation->end)
        throw InputError(scene_path, 0, "--frames " + std::to_string(range.first) + ":" + std::to_string(range.last) +
                                            " is outside the scene's animation (frames " + std::to_string(animation->start) +
                                            ".." + std::to_string(animation->end) + ")");
}

std::string frame_path(const std::string& path, int frame) {
    if (!has_frame_pattern(path)) return path;
    std::smatch m;
    std::regex_search(path, m, pattern());
    char number[32];
    const int width = m[1].matched ? std::stoi(m[1].str().substr(1)) : 0;
    std::snprintf(number, sizeof number, "%0*d", width, frame);
    return m.prefix().str() + number + m.suffix().str();
}

}  // namespace senca
