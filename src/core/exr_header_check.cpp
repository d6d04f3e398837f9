#include "core/exr_header_check.h"

#include <cstdint>

namespace senca {

std::optional<std::string> exr_header_error(std::span<const unsigned char> file, uint64_t file_size) {
    if (file.size() < 8 || file[0] != 0x76 || file[1] != 0x2f || file[2] != 0x31 || file[3] != 0x01) return std::nullopt;
    const bool multi_part = file[5] & 0x10;  // version field bit 12
    size_t at = 8;
    // A zero-terminated string at `at`; false when the file ends first.
    const auto string = [&](std::string& out) {
        out.clear();
        while (at < file.size() && file[at] != 0) out.push_back(char(file[at++]));
        if (at >= file.size()) return false;
        ++at;
        return true;
    };
    for (int header = 0;; ++header) {
        std::string name, type;
        for (;;) {
            if (!string(name)) return std::nullopt;  // truncated: OpenEXR says so
            if (name.empty()) break;
            if (!string(type) || at + 4 > file.size()) return std::nullopt;
            const int32_t size = int32_t(uint32_t(file[at]) | uint32_t(file[at + 1]) << 8 | uint32_t(file[at + 2]) << 16 |
                                         uint32_t(file[at + 3]) << 24);
            at += 4;
            const uint64_t left = file_size - at;
            if (size < 0 || uint64_t(size) > left)
                return "attribute '" + name + "' of header " + std::to_string(header) + " claims " + std::to_string(size) +
                       " bytes, more than the " + std::to_string(left) + " left in the file";
            at += size_t(size);
        }
        // A multi-part file's header list ends with an empty header (one more zero byte).
        if (!multi_part || at >= file.size() || file[at] == 0) return std::nullopt;
    }
}

}  // namespace senca
