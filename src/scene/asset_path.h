// Finding the files a model names as other tools find them: models made on Windows name their
// textures ".\SpiderTex.jpg" or "textures\wood.JPG", on a file system that ignores case.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace senca {

struct FoundAsset {
    std::filesystem::path path;  // the file, lexically normal
    std::string note;            // non-empty when the name matched in another case: what was taken
};

// `name` (a relative name is relative to `folder`; backslashes count as separators) if that file
// exists, else the one file in its folder whose name equals it ignoring case (several or none:
// nullopt). `looked_for` gets the path tried first.
std::optional<FoundAsset> find_asset(const std::filesystem::path& folder, std::string name,
                                     std::string* looked_for = nullptr);

}  // namespace senca
