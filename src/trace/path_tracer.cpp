#include "trace/path_tracer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/parallel.h"
#include "shading/lighting.h"
#include "shading/reflectance.h"
#include "shading/surface.h"
#include "texture/node.h"
#include "trace/accelerator.h"
#include "trace/pixel_sampler.h"

namespace senca::trace {
namespace {

constexpr int kTile = 16;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// An orthonormal frame around unit n (Duff et al., "Building an Orthonormal Basis, Revisited", 2017).
struct Frame {
    Vec3 s, t, n;
    explicit Frame(const Vec3& n_) : n(n_) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float b = n.x * n.y * a;
        s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
        t = {b, sign + n.y * n.y * a, -n.y};
    }
    Vec3 to_local(const Vec3& v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
    Vec3 to_world(const Vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

bool is_black(const Color& c) { return c.x <= 0 && c.y <= 0 && c.z <= 0; }
float max_component(const Color& c) { return std::max(c.x, std::max(c.y, c.z)); }

float power_heuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0 ? a2 / (a2 + b2) : 0.0f;
}

// A ray origin off the surface on the side of unit normal n, scaled to the magnitude of p.
Vec3 offset(const Vec3& p, const Vec3& n) {
    const float scale = std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    return p + n * (2e-5f * scale);
}

}  // namespace

Color PathTracer::emitted(uint32_t triangle, float b1, float b2) const {
    const Mesh& mesh = scene_.mesh;
    const Material& m = scene_.materials[mesh.material_ids[triangle]];
    if (!m.textures.emission) return m.emission;
    const uint32_t* const vertices = &mesh.indices[3 * triangle];
    const TrianglePoint surface = triangle_point(view_of(mesh), vertices, {1.0f - b1 - b2, b1, b2});
    ShadingPoint point;
    point.object_position = surface.position;
    if (mesh.triangle_has_texcoords(triangle)) point.lookup.uv = surface.uv;
    const Color le = m.textures.emission->evaluate(point);
    return {std::max(0.0f, le.x), std::max(0.0f, le.y), std::max(0.0f, le.z)};
}

Bsdf bsdf_for(const Material& m) {
    Bsdf b;
    b.diffuse = m.diffuse;
    b.specular = m.specular;
    b.exponent = m.shininess;
    b.roughness = m.roughness;
    b.eta = m.ior;
    switch (m.bsdf) {
        case ScatteringModel::Auto: b.type = is_black(m.specular) ? BsdfType::Lambert : BsdfType::Phong; break;
        case ScatteringModel::Lambert: b.type = BsdfType::Lambert; break;
        case ScatteringModel::Phong: b.type = BsdfType::Phong; break;
        case ScatteringModel::Mirror: b.type = BsdfType::Mirror; break;          // reflectance p_s
        case ScatteringModel::Glass: b.type = BsdfType::Dielectric; break;       // index ior
        case ScatteringModel::Conductor: b.type = BsdfType::GgxConductor; break; // F0 p_s, roughness
        case ScatteringModel::Plastic: b.type = BsdfType::GgxPlastic; break;     // base p_d, coat F0 p_s
        case ScatteringModel::OrenNayar: b.type = BsdfType::OrenNayar; break;    // p_d, sigma = roughness
        case ScatteringModel::MetallicRoughness: {
            // glTF's model as one coat over a base (shading/reflectance.h), as the rasterizer draws it.
            const MicrofacetParameters mp = microfacet_parameters(m);
            b.type = BsdfType::GgxPlastic;
            b.specular = mp.coat_f0;
            b.diffuse = mp.base;
            break;
        }
    }
    return b;
}

PathTracer::PathTracer(const Scene& scene, const TraceSettings& settings)
    : scene_(scene),
      settings_(settings),
      accelerator_(std::make_unique<Accelerator>(scene.mesh, scene.materials)),
      environment_(scene),
      sample_environment_(settings.sample_environment && !environment_.is_black()),
      camera_rays_(scene.camera, scene.output.width, scene.output.height) {
    for (const Material& m : scene.materials) bsdfs_.push_back(bsdf_for(m));
    const Mesh& mesh = scene.mesh;
    const size_t n = mesh.triangle_count();
    triangle_pmf_.assign(n, 0.0f);
    triangle_area_.resize(n);
    triangle_normal_.resize(n);
    double total = 0;
    std::vector<double> weights;
    for (size_t t = 0; t < n; ++t) {
        const Vec3& a = mesh.positions[mesh.indices[3 * t]];
        const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
        const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
        triangle_area_[t] = 0.5f * length(cross(b - a, c - a));
        triangle_normal_[t] = normalize(cross(b - a, c - a));
        // A textured emission is estimated from its corners and centre; a floor keeps every
        // triangle of a textured emitter selectable wherever its texture may be bright.
        Color le = scene.materials[mesh.material_ids[t]].emission;
        if (scene.materials[mesh.material_ids[t]].textures.emission) {
            le = (emitted(uint32_t(t), 0, 0) + emitted(uint32_t(t), 1, 0) + emitted(uint32_t(t), 0, 1) +
                  emitted(uint32_t(t), 1.0f / 3, 1.0f / 3)) * 0.25f + Color(1e-3f);
        }
        const double w = double(triangle_area_[t]) * (double(le.x) + le.y + le.z) / 3.0;
        if (w > 0) {
            emitters_.push_back(uint32_t(t));
            weights.push_back(w);
            total += w;
        }
    }
    double running = 0;
    for (size_t i = 0; i < emitters_.size(); ++i) {
        running += weights[i];
        emitter_cdf_.push_back(float(running / total));
        triangle_pmf_[emitters_[i]] = float(weights[i] / total);
    }
    if (!emitter_cdf_.empty()) emitter_cdf_.back() = 1.0f;
    for (const Light& l : scene.lights) spot_cos_cutoff_.push_back(std::cos(radians(l.cutoff_degrees)));

}

PathTracer::~PathTracer() = default;

Ray PathTracer::camera_ray(float px, float py) const {
    const CameraRay r = camera_rays_.ray(px, py);
    return {r.origin, r.direction, r.t_min, r.t_max};
}

Ray PathTracer::film_ray(int x, int y, Vec2 film) const {
    if (settings_.filter == PixelFilter::Box) return camera_ray(float(x) + film.x, float(y) + film.y);
    const Vec2 d = filter_offset(settings_.filter, film);
    return camera_ray(float(x) + 0.5f + d.x, float(y) + 0.5f + d.y);
}

Color PathTracer::trace_path(Ray ray, std::optional<Hit> hit, PixelSampler& sampler) const {
    const Mesh& mesh = scene_.mesh;
    const TriangleMeshView view = view_of(mesh);
    Color radiance{0, 0, 0};
    Color beta{1, 1, 1};
    float previous_pdf = 0;  // solid-angle density of the BSDF sample that led here
    bool previous_delta = true;
    Vec3 previous_normal{0, 0, 1};  // the shading normal of the vertex the ray left
    for (int depth = 0;; ++depth) {
        if (!hit) {
            // The environment: whole for camera rays and after a delta bounce, else MIS-weighted
            // against having sampled this direction as a light at the previous vertex.
            const Color le = environment_.radiance(ray.direction);
            if (!is_black(le)) {
                const float weight =
                    previous_delta || !sample_environment_
                        ? 1.0f
                        : power_heuristic(previous_pdf, environment_.pdf(ray.direction, previous_normal));
                radiance += beta * le * weight;
            }
            break;
        }
        const uint32_t tri = hit->triangle;
        const uint32_t* const vertices = &mesh.indices[3 * tri];
        const Vec3 weights{1.0f - hit->u - hit->v, hit->u, hit->v};
        const TrianglePoint surface = triangle_point(view, vertices, weights);
        const Vec3 p = surface.position;
        Vec3 ng = triangle_normal_[tri];
        Vec3 ns = ng;
        if (mesh.has_normals()) {
            ns = surface.normal;
            if (dot(ns, ng) < 0) ns = -ns;
            if (dot(ns, ns) == 0) ns = ng;
        }
        const Vec3 wo = -ray.direction;
        const bool front = dot(ng, wo) > 0;
        const Material& material = scene_.materials[mesh.material_ids[tri]];
        // A textured material's BSDF at this point (shading/surface.h), its textures point-sampled
        // on the base level: the samples of a pixel filter them. (A textured emission is
        // evaluated where a light is hit or sampled: emitted().)
        Bsdf textured_bsdf;
        const Bsdf* bsdf_here = &bsdfs_[mesh.material_ids[tri]];
        if (!material.textures.empty()) {
            ShadingPoint point;
            point.object_position = p;
            const bool has_uv = mesh.triangle_has_texcoords(tri);
            if (has_uv) point.lookup.uv = surface.uv;
            point.vertex_color = vertex_color_at(mesh.has_colors() ? mesh.colors.data() : nullptr, vertices, weights);
            textured_bsdf = bsdf_for(material_at(material, point));
            bsdf_here = &textured_bsdf;
            if (material.textures.perturbs_normal() && has_uv) {
                // The normal and bump maps tilt the shading normal (outward, before it turns to the viewer).
                Vec3 tangent;
                const SurfaceFrame frame = triangle_frame(view, vertices, weights, ns, tangent);
                ns = tilted_normal(material, point, frame, tangent);
            }
        }
        const Bsdf& bsdf = *bsdf_here;
        // Glass tells inside from outside by the side wo is on, so its normals keep their
        // outward orientation; every other surface reflects on the side it is seen from.
        const bool transmits = bsdf.type == BsdfType::Dielectric;
        if (!front && !transmits) {
            ng = -ng;
            ns = -ns;
        }

        // Emission seen by this ray: whole after the camera or a delta bounce, else MIS-weighted
        // against having sampled this triangle as a light from the previous vertex.
        if (front && triangle_pmf_[tri] > 0) {
            const Color le = emitted(tri, hit->u, hit->v);
            if (previous_delta) {
                radiance += beta * le;
            } else {
                const float cos_light = dot(ng, wo);
                const float light_pdf = triangle_pmf_[tri] / triangle_area_[tri] * hit->t * hit->t / cos_light;
                radiance += beta * le * power_heuristic(previous_pdf, light_pdf);
            }
        }
        // max_depth bounces: vertices 0..max_depth gather direct light; the BSDF ray from the
        // last of them only collects the MIS-weighted emission it hits (the companion of that
        // vertex's light sample), never more light.
        if (depth > settings_.max_depth) break;

        const Frame frame(ns);
        const Vec3 wo_local = frame.to_local(wo);
        const Vec3 origin = offset(p, ng);
        const Vec2 u_light = sampler.next_2d();
        const Vec2 u_choice = sampler.next_2d();  // x: which emitter, y: the BSDF's lobe
        const Vec2 u_bsdf = sampler.next_2d();
        const float u_roulette = sampler.next_1d();
        // Drawn only where there is a sky to sample, so scenes without one keep their numbers.
        const Vec2 u_environment = sample_environment_ ? sampler.next_2d() : Vec2{};

        if (!bsdf.is_delta()) {
            // Point, spot and directional lights.
            for (size_t li = 0; li < scene_.lights.size(); ++li) {
                const Light& light = scene_.lights[li];
                Vec3 wi;
                float distance = kInfinity;
                float scale = 1.0f;
                if (light.type == LightType::Directional) {
                    wi = normalize(-light.direction);
                } else {
                    const Vec3 to_light = light.position - p;
                    distance = length(to_light);
                    if (distance <= 0) continue;
                    wi = to_light / distance;
                    scale = attenuation(light, distance) * spot_factor(light, spot_cos_cutoff_[li], wi);
                }
                const float cos_i = dot(ns, wi);
                if (scale <= 0 || cos_i <= 0 || dot(ng, wi) <= 0 || is_black(light.diffuse)) continue;
                const Color f = bsdf.f(wo_local, frame.to_local(wi));
                if (is_black(f)) continue;
                const float t_max = std::isinf(distance) ? kInfinity : distance * (1.0f - 1e-4f);
                if (accelerator_->occluded(origin, wi, 0.0f, t_max)) continue;
                radiance += beta * f * light.diffuse * (scale * cos_i);
            }
            // One emissive triangle, chosen by power, a point on it uniformly by area.
            if (!emitters_.empty()) {
                const size_t k = size_t(std::lower_bound(emitter_cdf_.begin(), emitter_cdf_.end(), u_choice.x) -
                                        emitter_cdf_.begin());
                const uint32_t lt = emitters_[std::min(k, emitters_.size() - 1)];
                const Vec3& a = mesh.positions[mesh.indices[3 * lt]];
                const Vec3& b = mesh.positions[mesh.indices[3 * lt + 1]];
                const Vec3& c = mesh.positions[mesh.indices[3 * lt + 2]];
                float su = u_light.x, sv = u_light.y;
                if (su + sv > 1.0f) {
                    su = 1.0f - su;
                    sv = 1.0f - sv;
                }
                const Vec3 q = a + (b - a) * su + (c - a) * sv;
                const Vec3& nl = triangle_normal_[lt];
                const Vec3 to_light = q - p;
                const float d2 = dot(to_light, to_light);
                const float distance = std::sqrt(d2);
                if (distance > 0) {
                    const Vec3 wi = to_light / distance;
                    const float cos_light = -dot(nl, wi);
                    const float cos_i = dot(ns, wi);
                    if (cos_light > 0 && cos_i > 0 && dot(ng, wi) > 0) {
                        const float light_pdf = triangle_pmf_[lt] / triangle_area_[lt] * d2 / cos_light;
                        const Vec3 wi_local = frame.to_local(wi);
                        const Color f = bsdf.f(wo_local, wi_local);
                        if (!is_black(f) && light_pdf > 0 &&
                            !accelerator_->occluded(origin, wi, 0.0f, distance * (1.0f - 1e-4f))) {
                            const float weight = power_heuristic(light_pdf, bsdf.pdf(wo_local, wi_local));
                            const Color le = emitted(lt, su, sv);
                            radiance += beta * f * le * (cos_i * weight / light_pdf);
                        }
                    }
                }
            }
            // The environment: a direction by its own density, a shadow ray to infinity.
            if (sample_environment_) {
                if (const std::optional<EnvironmentSample> e = environment_.sample(u_environment, ns)) {
                    const float cos_i = dot(ns, e->wi);
                    if (cos_i > 0 && dot(ng, e->wi) > 0 && !is_black(e->radiance)) {
                        const Vec3 wi_local = frame.to_local(e->wi);
                        const Color f = bsdf.f(wo_local, wi_local);
                        if (!is_black(f) && !accelerator_->occluded(origin, e->wi, 0.0f, kInfinity)) {
                            const float weight = power_heuristic(e->pdf, bsdf.pdf(wo_local, wi_local));
                            radiance += beta * f * e->radiance * (cos_i * weight / e->pdf);
                        }
                    }
                }
            }
        }

        // Continue the path by sampling the BSDF.
        const std::optional<BsdfSample> s = bsdf.sample(wo_local, u_bsdf, u_choice.y);
        if (!s || s->pdf <= 0 || is_black(s->f)) break;
        const Vec3 wi = frame.to_world(s->wi);
        const bool below = dot(ng, wi) <= 0;
        if (below && !transmits) break;  // an opaque surface only reflects
        beta = beta * s->f * (std::abs(s->wi.z) / s->pdf);
        previous_pdf = s->pdf;
        previous_delta = s->delta;
        previous_normal = ns;
        if (depth + 1 >= settings_.roulette_depth) {
            const float q = std::min(0.95f, max_component(beta));
            if (!(u_roulette < q)) break;
            beta = beta / q;
        }
        // Leave from the side the new direction is on (through the surface for refraction).
        ray = {transmits ? offset(p, below ? -ng : ng) : origin, wi, 0.0f, kInfinity};
        hit = accelerator_->intersect(ray.origin, ray.direction, ray.t_min, ray.t_max);
    }
    return radiance;
}

void PathTracer::clamp_sample_range(int& begin, int& end) const {
    const int n = std::max(1, settings_.samples_per_pixel);
    begin = std::clamp(begin, 0, n - 1);
    end = end < 0 ? n : std::clamp(end, begin + 1, n);
}

void PathTracer::add_samples(int x, int y, int begin, int end, Color& sum) const {
    PixelSampler sampler(x, y, settings_.seed);
    // A pixel's camera rays start at one point and point alike: traced together, a batch at a
    // time, they share Embree's traversal (packets); then each path goes on alone.
    constexpr int kBatch = 64;
    Ray rays[kBatch];
    std::optional<Hit> hits[kBatch];
    for (int first = begin; first < end; first += kBatch) {
        const int n = std::min(kBatch, end - first);
        for (int k = 0; k < n; ++k) {
            sampler.start(uint32_t(first + k));
            rays[k] = film_ray(x, y, sampler.next_2d());
        }
        accelerator_->intersect_coherent(rays, size_t(n), hits);
        for (int k = 0; k < n; ++k) {
            sampler.start(uint32_t(first + k), 1);  // pair 0 was the film position
            const Color c = trace_path(rays[k], hits[k], sampler);
            if (is_finite(c)) sum += c;
        }
    }
}

Color PathTracer::render_pixel(int x, int y) const {
    int begin = settings_.sample_begin, end = settings_.sample_end;
    clamp_sample_range(begin, end);
    Color sum{0, 0, 0};
    add_samples(x, y, begin, end, sum);
    return sum / float(end - begin);
}

void PathTracer::accumulate(const RenderOptions& options, int begin, int end, Image& sums) const {
    const int w = scene_.output.width, h = scene_.output.height;
    if (sums.width != w || sums.height != h) throw RenderError("PathTracer::accumulate: the sum image is not the render's size");
    clamp_sample_range(begin, end);
    const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
    const int tiles = tiles_x * tiles_y;
    std::atomic<int> done{0};
    tbb::task_arena arena(options.threads > 0 ? options.threads : int(tbb::task_arena::automatic));
    parallel::execute(arena, [&] {
        parallel::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& range) {
            for (int tile = range.begin(); tile != range.end(); ++tile) {
                const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
                for (int y = y0; y < std::min(h, y0 + kTile); ++y)
                    for (int x = x0; x < std::min(w, x0 + kTile); ++x) add_samples(x, y, begin, end, sums.at(x, y));
                const int finished = ++done;
                if (options.progress) options.progress(float(finished) / float(tiles));
            }
        });
    });
}

RenderOutput PathTracer::render(const RenderOptions& options, int begin, int end) const {
    clamp_sample_range(begin, end);
    RenderOutput out;
    out.color = Image(scene_.output.width, scene_.output.height);
    accumulate(options, begin, end, out.color);
    const float count = float(end - begin);
    for (Color& c : out.color.pixels) c = c / count;
    return out;
}

RenderOutput PathTracer::render(const RenderOptions& options) const {
    return render(options, settings_.sample_begin, settings_.sample_end);
}

}  // namespace senca::trace
