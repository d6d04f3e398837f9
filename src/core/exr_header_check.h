// A check of an OpenEXR file's header before OpenEXR reads it. OpenEXR 3.1 allocates each header
// attribute at the size the file claims for it before reading it, so a file of a few bytes can
// make it allocate gigabytes (and take seconds); an attribute cannot be larger than the file,
// so such a file is refused first.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace senca {

// What is wrong with the attribute sizes of the EXR header(s) at the start of a file of
// file_size bytes whose first bytes are `file` (the headers, or as much of the file as was read;
// past its end nothing more is checked) ("attribute
// 'K' of header 0 claims 1073741824 bytes, more than the 43 left in the file"), or nothing. Walks
// the headers as the file format defines them (openexr.com, "OpenEXR File Layout"): the magic
// number and version, then per header attributes of a name, a type (each ending in a zero byte),
// a 4-byte little-endian size and that many bytes, up to an empty name; a multi-part file has
// headers up to an empty one. Anything else wrong is left to OpenEXR.
std::optional<std::string> exr_header_error(std::span<const unsigned char> file, uint64_t file_size);

}  // namespace senca
