// The JSON of a glTF 2.0 file checked against the specification's schema (glTF 2.0, section 5
// "Properties Reference"), for the properties senca reads: tinygltf skips a property of the
// wrong type as if it were absent (a texture `index` of -1, `pbrMetallicRoughness` as an array,
// a `scale` that is a string), and a file that breaks its format is not silently taken.
#pragma once

#include <string>
#include <vector>

namespace senca {

// Checks the JSON of a .gltf file or of a .glb file's JSON chunk. A wrong value senca would use
// is an InputError(path, 0, "JSON.PATH: expected ...", e.g. "materials[0].pbrMetallicRoughness:
// expected an object, not an array"); a wrong value it can do without (a name, extras, an
// accessor's min and max, morph targets, animations, skins) is a warning naming its path,
// returned. Text that is not JSON at all is left to tinygltf, which reports it.
std::vector<std::string> check_gltf_json(const std::string& path, const std::string& json_text);

// The JSON chunk of a .glb file (glTF 2.0 section 4.4: a 12-byte header, then the JSON chunk),
// read without the binary chunk; an empty string when the file is too short or not a .glb, which
// tinygltf then reports.
std::string glb_json_chunk(const std::string& path);

}  // namespace senca
