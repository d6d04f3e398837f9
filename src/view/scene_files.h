// The files a loaded scene was made of: the scene file, the meshes and images it names, an OBJ's
// MTL files and the maps they name. The viewer watches them and reloads when one changes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace senca::view {

std::vector<std::filesystem::path> scene_files(const Scene& scene);

// The modification times and sizes of a set of files, compared with a later look.
class FileWatch {
public:
    FileWatch() = default;
    explicit FileWatch(std::vector<std::filesystem::path> files);
    // Whether any file's time or size differs from when the watch was made (or last changed());
    // a file that disappears counts as changed when it comes back.
    bool changed();
    const std::vector<std::filesystem::path>& files() const { return files_; }

private:
    struct Stamp {
        std::filesystem::file_time_type time{};
        uintmax_t size = 0;
        bool exists = false;
        bool operator==(const Stamp&) const = default;
    };
    static Stamp stamp(const std::filesystem::path& file);
    std::vector<std::filesystem::path> files_;
    std::vector<Stamp> stamps_;
};

}  // namespace senca::view
