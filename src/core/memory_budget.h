// The one rule for inputs that ask for memory: every large allocation an input asks for (the
// decoded texels of an image, the triangles of a mesh, the shadow maps of the lights, the film
// of an image size) is estimated from what the input says, before anything is allocated, and
// refused when it is over the memory budget, with a line that says how much it would take and
// which setting to lower. The budget is half of this machine's physical memory, or the number of
// MiB in the environment variable SENCA_MEMORY_BUDGET_MIB when that is set (e.g. on a shared
// machine, or in tests).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace senca {

// Bytes each unit of an input costs, in all the copies senca keeps of it at once (an estimate
// from the data structures, rounded up).
// An image texture texel: stb's RGBA float decode (16), the image and its alpha (16), the RGBA
// mip pyramid (16 x 4/3).
constexpr int64_t kBytesPerTexel = 56;
// A triangle of the world-space mesh: about one vertex per triangle of position, normal, texture
// coordinate and tangent (48), indices and material (16), the renderers' copies (the
// rasterizer's clip and screen positions and colours, Embree's BVH: about 130).
constexpr int64_t kBytesPerTriangle = 192;
// A shadow map texel: one float of depth.
constexpr int64_t kBytesPerShadowTexel = 4;
// A pixel of the output: the film (RGB floats), the path tracer's accumulation (doubles) and the
// 8-bit encoding, with the four --passes images on top when they are asked for.
constexpr int64_t kBytesPerPixel = 48;

// The budget in bytes (read each time: the environment may change between loads in one process).
int64_t memory_budget();

// "1.5 GiB", "12 MiB", "640 KiB": a byte count for messages, rounded up.
std::string bytes_text(int64_t bytes);

// Nothing when `bytes` fits the budget; else the message "WHAT would take N GiB of memory, over
// the budget of M GiB (half of this machine's memory); LOWER" (LOWER says which setting to lower).
std::optional<std::string> over_memory_budget(int64_t bytes, const std::string& what, const std::string& lower);

}  // namespace senca
