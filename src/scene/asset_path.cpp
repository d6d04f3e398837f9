#include "scene/asset_path.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace senca {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

}  // namespace

std::optional<FoundAsset> find_asset(const fs::path& folder, std::string name, std::string* looked_for) {
    std::replace(name.begin(), name.end(), '\\', '/');
    const fs::path file(name);
    const fs::path exact = (file.is_absolute() ? file : folder / file).lexically_normal();
    if (looked_for) *looked_for = exact.string();
    std::error_code ec;
    if (fs::is_regular_file(exact, ec)) return FoundAsset{exact, ""};
    const std::string wanted = lower(exact.filename().string());
    std::vector<fs::path> matches;
    for (const auto& entry : fs::directory_iterator(exact.parent_path(), ec))
        if (entry.is_regular_file(ec) && lower(entry.path().filename().string()) == wanted) matches.push_back(entry.path());
    if (matches.size() != 1) return std::nullopt;
    const fs::path found = matches[0].lexically_normal();
    return FoundAsset{found, "'" + name + "' taken as " + found.filename().string() +
                                 " (the only file of that name in another case)"};
}

}  // namespace senca
