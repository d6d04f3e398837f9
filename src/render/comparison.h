// The comparison sheet of `senca compare` (and the library's compare): the same scene drawn
// several ways, panels side by side, each labelled in its top-left corner. With no backends the
// panels are the rasterizer's surface rendering methods, flat | Gouraud | Phong (the lecture's
// comparison); else one panel per backend, in the order given, each with the scene's method.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/image.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace senca {

struct ComparisonPanel {
    Image image;  // linear, as the backend drew it
    std::string label;
};

// Draws one frame of a panel: the command's shows a progress bar, the library's just renders.
using PanelRender = std::function<void(Renderer& renderer, const std::string& label, RenderOutput& frame)>;

// The panels of the scene (its method changes for each method panel and is left at Phong).
// InputError for a backend name other than raster, gl and trace, one listed twice, or panels
// wider than 16384 pixels together.
std::vector<ComparisonPanel> comparison_panels(Scene& scene, const std::vector<std::string>& backends,
                                               const RendererSettings& settings, const PanelRender& render);

// The panels (each of the scene's size, already as they are to be shown: tone mapped for an
// 8-bit file) side by side, left to right, each labelled in white.
Image side_by_side(std::vector<ComparisonPanel> panels);

}  // namespace senca
