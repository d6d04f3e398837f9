#include "render/comparison.h"

#include <algorithm>

#include "core/error.h"
#include "core/text.h"
#include "render/scene_overrides.h"

namespace senca {

std::vector<ComparisonPanel> comparison_panels(Scene& scene, const std::vector<std::string>& backends,
                                               const RendererSettings& settings, const PanelRender& render) {
    for (size_t i = 0; i < backends.size(); ++i) {
        const std::string& name = backends[i];
        if (name != "raster" && name != "trace" && name != "gl")
            throw InputError("--backends: expected raster, gl or trace, got '" + name + "'");
        if (std::find(backends.begin(), backends.begin() + long(i), name) != backends.begin() + long(i))
            throw InputError("--backends: " + name + " is listed twice");
    }
    const int count = backends.empty() ? 3 : int(backends.size());
    if (double(scene.output.width) * count > 16384)
        throw InputError("--size: " + std::to_string(count) + " panels of width " + std::to_string(scene.output.width) +
                         " are too wide");
    std::vector<ComparisonPanel> panels;
    if (backends.empty()) {
        for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
            scene.shading.method = method;
            std::unique_ptr<Renderer> rasterizer = make_renderer("raster", scene, settings);
            RenderOutput frame;
            render(*rasterizer, method_name(method), frame);
            panels.push_back({std::move(frame.color), method_name(method)});
        }
    } else {
        for (const std::string& backend : backends) {
            std::unique_ptr<Renderer> renderer = make_renderer(backend, scene, settings);
            RenderOutput frame;
            render(*renderer, backend, frame);
            panels.push_back({std::move(frame.color), renderer->label()});
        }
    }
    return panels;
}

Image side_by_side(std::vector<ComparisonPanel> panels) {
    if (panels.empty()) return {};
    const int w = panels[0].image.width, h = panels[0].image.height;
    Image sheet(int(panels.size()) * w, h);
    for (size_t i = 0; i < panels.size(); ++i) {
        Image& panel = panels[i].image;
        draw_label(panel, std::max(4, h / 40), std::max(4, h / 40), panels[i].label, std::max(12.0f, h / 18.0f), {1, 1, 1});
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) sheet.at(int(i) * w + x, y) = panel.at(x, y);
    }
    return sheet;
}

}  // namespace senca
