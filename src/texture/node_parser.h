// Texture nodes from TOML: a material parameter's value in a scene file, or a node file of
// `senca texture`. See docs/textures.md for every kind and its keys.
//
//   diffuse = { texture = "checker", scale = 8, a = [0.9, 0.9, 0.9], b = { texture = "marble", scale = 4 } }
//
// A value is a number (a grey constant), an array of 3 numbers (a colour constant) or a table
// with `texture = KIND` and the kind's keys, whose inputs are values again.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include <toml++/toml.h>

#include "texture/node.h"

namespace senca {

// Image files read once: pyramids shared by every node that names the same file (by its
// canonical path) in the same colour space.
class TextureCache {
public:
    // The pyramid of the file; InputError(scene_file, line, ...) when it cannot be read.
    std::shared_ptr<const MipPyramid> get(const std::filesystem::path& path, TextureColorSpace space,
                                          const std::string& scene_file, int line);
    size_t size() const;

private:
    mutable std::mutex mutex_;
    std::map<std::pair<std::string, TextureColorSpace>, std::shared_ptr<const MipPyramid>> pyramids_;
};

struct TextureParseContext {
    std::string file;                 // for messages: "FILE:LINE: ..."
    std::filesystem::path base_dir;   // relative image paths start here (the scene file's folder)
    TextureCache* cache = nullptr;    // required
};

// The node a TOML value describes; `label` names it in messages as it is, quotes included
// ("'diffuse' in [[material]] 'red'"), e.g. "unknown texture 'chekcer' in 'diffuse' in ...".
TextureNodePtr parse_texture_node(const toml::node& value, const std::string& label, const TextureParseContext& context);

// A node file: the whole file is one node table (`texture = "marble"`, ...).
TextureNodePtr load_texture_node_file(const std::string& path, TextureCache& cache);

// The kinds `texture = ...` accepts, in the order of docs/textures.md.
std::span<const std::string_view> texture_node_kinds();

}  // namespace senca
