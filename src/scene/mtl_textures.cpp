#include "scene/mtl_textures.h"

#include <map>
#include <memory>

#include "core/error.h"
#include "scene/displacement.h"
#include "texture/node.h"

namespace senca {
namespace {

// The channel a scalar map reads (-imfchan r|g|b; m, l and z read the mean of the channels).
TextureNodePtr scalar_channel(TextureNodePtr image, char channel) {
    if (!image) return nullptr;
    switch (channel) {
        case 'r': return std::make_shared<ChannelNode>(image, 0);
        case 'g': return std::make_shared<ChannelNode>(image, 1);
        case 'b': return std::make_shared<ChannelNode>(image, 2);
        default: return image;  // evaluate_scalar takes the mean
    }
}

class MapBinder {
public:
    explicit MapBinder(std::vector<std::string>& warnings) : warnings_(warnings) {}

    TextureNodePtr image(const TextureReference& ref, TextureColorSpace space) {
        const auto key = std::make_pair(ref.path, space);
        std::shared_ptr<const MipPyramid> pyramid;
        if (auto it = pyramids_.find(key); it != pyramids_.end()) {
            pyramid = it->second;
            if (!pyramid) return nullptr;
        } else {
            try {
                pyramid = load_mip_pyramid(ref.path, space);
            } catch (const InputError& e) {
                // As for a missing map file: the material is drawn without this map.
                warnings_.push_back(ref.source + ":" + std::to_string(ref.line) + ": cannot read texture map '" + ref.path +
                                    "' (" + e.message() + "); the map is left out");
                pyramids_[key] = nullptr;
                return nullptr;
            }
            pyramids_[key] = pyramid;
        }
        ImageSampler sampler;
        sampler.wrap_u = sampler.wrap_v = ref.clamp ? WrapMode::Clamp : WrapMode::Repeat;
        sampler.filter = TextureFilter::Trilinear;
        UvTransform transform;
        transform.scale = ref.scale;
        transform.offset = ref.offset;
        return std::make_shared<ImageNode>(ImageTexture(pyramid, sampler), transform);
    }

    // image x constant, the MTL meaning of a colour map (null when the image is left out).
    TextureNodePtr times(TextureNodePtr node, const Color& constant) {
        if (!node) return nullptr;
        return std::make_shared<ScaleNode>(std::move(node), std::make_shared<ConstantNode>(constant));
    }

    void unsupported(const std::optional<TextureReference>& ref, const std::string& what) {
        if (ref) warnings_.push_back(ref->source + ":" + std::to_string(ref->line) + ": " + what + " is not drawn yet");
    }

private:
    std::vector<std::string>& warnings_;
    std::map<std::pair<std::string, TextureColorSpace>, std::shared_ptr<const MipPyramid>> pyramids_;
};

}  // namespace

void bind_mtl_maps(Material& m, std::vector<std::string>& warnings) {
    const MaterialMaps& maps = m.maps;
    if (maps.empty()) return;
    MapBinder binder(warnings);
    MaterialTextures& t = m.textures;
    const TextureColorSpace colour = TextureColorSpace::Srgb, data = TextureColorSpace::Linear;
    if (maps.ambient) t.ambient = binder.times(binder.image(*maps.ambient, colour), m.ambient);
    if (maps.diffuse) t.diffuse = binder.times(binder.image(*maps.diffuse, colour), m.diffuse);
    if (maps.specular) t.specular = binder.times(binder.image(*maps.specular, colour), m.specular);
    if (maps.emission) t.emission = binder.times(binder.image(*maps.emission, colour), m.emission);
    if (maps.shininess)
        t.shininess = binder.times(scalar_channel(binder.image(*maps.shininess, data), maps.shininess->channel),
                                   Color(m.shininess));
    if (maps.bump) {
        t.bump = scalar_channel(binder.image(*maps.bump, data), maps.bump->channel);
        if (t.bump) t.bump_scale = maps.bump->bump_multiplier;
    }
    if (maps.normal) t.normal = binder.image(*maps.normal, data);
    if (maps.displacement) {
        // Real geometry (scene/displacement.h), moved when the scene is loaded: heights in the
        // map's channel (linear) times -bm; MTL names no tessellation, so the surface is
        // subdivided to edges of kMtlDisplacementEdgePixels on screen.
        t.displacement = scalar_channel(binder.image(*maps.displacement, data), maps.displacement->channel);
        if (t.displacement) {
            m.displacement_scale = maps.displacement->bump_multiplier;
            m.tessellation_edge_pixels = kMtlDisplacementEdgePixels;
        }
    }
    binder.unsupported(maps.opacity, "map_d (opacity)");
    binder.unsupported(maps.reflection, "refl (reflection)");
}

}  // namespace senca
