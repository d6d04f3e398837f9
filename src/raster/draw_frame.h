// Drawing one frame, the rasterizer's work behind Rasterizer::render: the frame's constants
// (Frame), then the shadow, vertex and setup stages and, tile by tile on the frame's threads,
// raster, shade and resolve.
//
// This file and the stages it calls are compiled once per SIMD path (core/simd_path.h), each
// copy in a namespace of its own and private to it (the other symbols of a path's copy are
// made local to it when the build links it), so a copy's inline functions and templates, whose
// register widths differ from path to path, never mix with another's. What crosses from the
// caller - the scene, FrameInputs, FrameBuffers, the options and the output - has the same
// layout on every path: it holds no SIMD type.
#pragma once

#include <memory>
#include <vector>

#include "raster/material_split.h"
#include "raster/rasterizer.h"
#include "scene/scene.h"
#include "shading/lighting.h"

namespace senca {
class EnvironmentMap;
namespace raster {

struct FrameBuffers;

// What a frame reads besides the scene, taken by the Rasterizer at its start.
struct FrameInputs {
    std::shared_ptr<const MaterialVertexSplit> mesh;
    std::shared_ptr<const VertexDerivatives> vertex_derivatives;
    std::shared_ptr<const EnvironmentMap> environment;
    std::vector<std::shared_ptr<const EnvironmentMap>> material_maps;  // kept alive for the frame
    MaterialEnvironments material_environments;                         // the lighting model's table
};

}  // namespace raster

// The entry points of each path; SENCA_SIMD_NAMESPACE is the path being compiled. A frame's
// buffers are made by the path that draws into them: the shadow maps in them are looked up
// through virtual calls, which go to the copy whose constructor made the object.
#define SENCA_DECLARE_DRAW_FRAME(path)                                                                  \
    namespace simd::path {                                                                              \
    std::unique_ptr<raster::FrameBuffers> make_frame_buffers();                                         \
    void draw_frame(const Scene& scene, const raster::FrameInputs& in, raster::FrameBuffers& buffers,   \
                    const RenderOptions& options, RenderOutput& output);                                 \
    }
SENCA_DECLARE_DRAW_FRAME(sse2)
SENCA_DECLARE_DRAW_FRAME(sse4)
SENCA_DECLARE_DRAW_FRAME(avx2)
SENCA_DECLARE_DRAW_FRAME(avx512)
SENCA_DECLARE_DRAW_FRAME(native)
#undef SENCA_DECLARE_DRAW_FRAME

}  // namespace senca
