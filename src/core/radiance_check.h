// A check of Radiance HDR (RGBE) data before stb_image decodes it. stb_image 2.27 (Debian 12's
// libstb) loops forever on a run-length encoded scanline that holds a count of 0, which a
// truncated file gives too (stb reads zeros past the end), so such data is refused first; and
// flat data shorter than its pixels (a few bytes claiming millions of pixels, seconds of work).
#pragma once

#include <optional>
#include <span>
#include <string>

namespace senca {

// What is wrong with the run-length data of a Radiance file that stb would not finish reading
// ("scanline 3: a run of length 0 (truncated or corrupt data)"), or nothing. Walks the file as
// stb_image's reader does: the header lines up to an empty one, the resolution line
// "-Y H +X W", then each scanline (run-length encoded when W is in [8, 32767] and the line
// starts 2 2 with a length below 32768, else flat from there on, 4 bytes a pixel, which must
// all be in the file: "the file ends before its 4000 x 3000 pixels do (truncated data)").
std::optional<std::string> radiance_run_length_error(std::span<const unsigned char> file);

}  // namespace senca
