#include "scene/vertex_colors.h"

#include <memory>
#include <unordered_map>

#include "texture/node.h"

namespace senca {

Material vertex_colored_material(const Material& material) {
    Material m = material;
    m.name = material.name + " (vertex colours)";
    const auto vertex_color = std::make_shared<VertexColorNode>();
    auto times_color = [&](const std::shared_ptr<const TextureNode>& node, const Color& constant) {
        TextureNodePtr base = node ? node : std::make_shared<ConstantNode>(constant);
        return std::make_shared<ScaleNode>(std::move(base), vertex_color);
    };
    m.textures.diffuse = times_color(material.textures.diffuse, material.diffuse);
    m.textures.ambient = times_color(material.textures.ambient, material.ambient);
    return m;
}

void apply_vertex_colors(Mesh& mesh, std::vector<Material>& materials) {
    if (!mesh.has_colors()) return;
    const Color white(1.0f);
    std::unordered_map<uint32_t, uint32_t> variant;  // material id -> its coloured variant's
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        bool colored = false;
        for (int k = 0; k < 3; ++k) colored |= !(mesh.colors[mesh.indices[3 * t + k]] == white);
        if (!colored) continue;
        uint32_t& id = mesh.material_ids[t];
        auto [it, inserted] = variant.try_emplace(id, uint32_t(materials.size()));
        if (inserted) materials.push_back(vertex_colored_material(materials[id]));
        id = it->second;
    }
}

}  // namespace senca
