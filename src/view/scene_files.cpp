#include "view/scene_files.h"

#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace senca::view {

namespace fs = std::filesystem;

namespace {

void add(std::vector<fs::path>& files, std::set<fs::path>& seen, const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return;
    const fs::path normal = fs::absolute(file, ec).lexically_normal();
    if (seen.insert(normal).second) files.push_back(normal);
}

// Strings under the keys that name files (mesh, file, image, cube), anywhere in the document.
void collect(const toml::node& node, std::string_view key, const fs::path& folder, std::vector<fs::path>& files,
             std::set<fs::path>& seen) {
    if (auto s = node.as_string()) {
        if (key == "mesh" || key == "file" || key == "image" || key == "cube") add(files, seen, folder / s->get());
    } else if (auto a = node.as_array()) {
        for (const toml::node& n : *a) collect(n, key, folder, files, seen);
    } else if (auto t = node.as_table()) {
        for (const auto& [k, n] : *t) collect(n, k.str(), folder, files, seen);
    }
}

// An OBJ's `mtllib` files.
void add_mtl_files(const fs::path& obj, std::vector<fs::path>& files, std::set<fs::path>& seen) {
    std::ifstream in(obj);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string word;
        if (!(words >> word) || word != "mtllib") continue;
        std::string name;
        while (words >> name) add(files, seen, obj.parent_path() / name);
    }
}

}  // namespace

std::vector<fs::path> scene_files(const Scene& scene) {
    std::vector<fs::path> files;
    std::set<fs::path> seen;
    const fs::path source(scene.source);
    add(files, seen, source);
    if (source.extension() == ".toml") {
        try {
            const toml::table doc = toml::parse_file(scene.source);
            collect(doc, "", source.parent_path(), files, seen);
        } catch (const toml::parse_error&) {
            // The loader read it a moment ago; a file broken since then is reloaded (and reported) anyway.
        }
    }
    for (size_t i = 0; i < files.size(); ++i)
        if (files[i].extension() == ".obj") add_mtl_files(files[i], files, seen);
    for (const Material& m : scene.materials)
        for (const auto* map : {&m.maps.ambient, &m.maps.diffuse, &m.maps.specular, &m.maps.shininess, &m.maps.emission,
                                &m.maps.opacity, &m.maps.bump, &m.maps.displacement, &m.maps.normal, &m.maps.reflection})
            if (*map) add(files, seen, (*map)->path);
    return files;
}

FileWatch::FileWatch(std::vector<fs::path> files) : files_(std::move(files)) {
    for (const fs::path& f : files_) stamps_.push_back(stamp(f));
}

FileWatch::Stamp FileWatch::stamp(const fs::path& file) {
    Stamp s;
    std::error_code ec;
    s.time = fs::last_write_time(file, ec);
    if (ec) return s;
    s.size = fs::file_size(file, ec);
    s.exists = !ec;
    return s;
}

bool FileWatch::changed() {
    bool any = false;
    for (size_t i = 0; i < files_.size(); ++i) {
        const Stamp now = stamp(files_[i]);
        // A file being rewritten may be missing for a moment: wait for it to come back.
        if (!now.exists) continue;
        if (!(now == stamps_[i])) {
            stamps_[i] = now;
            any = true;
        }
    }
    return any;
}

}  // namespace senca::view
