// The viewer's panels: one ImGui widget per field of scene/scene_fields.h (so a panel edits
// exactly the keys a scene file has, with the loader's ranges), plus the view, the passes, the
// texture nodes' parameters and the files.
#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <optional>

#include <imgui.h>

#include "core/error.h"
#include "scene/scene_fields.h"
#include "texture/node_parser.h"
#include "view/viewer_app.h"

namespace senca::view {

namespace {

// A drag speed for a range: a hundredth of it, or of the value's size where it is unbounded.
float drag_speed(double lo, double hi, float value) {
    if (hi - lo < 1e6) return float((hi - lo) / 200.0);
    return std::max(0.01f, std::abs(value) * 0.01f);
}

// One widget for one field; true when the user changed the value (and it was taken).
template <typename Owner>
bool edit_field(const Field<Owner>& f, Owner& owner, std::string& error) {
    if (!f.applies(owner)) return false;
    const std::string label(f.key);
    FieldValue value = f.get(owner);
    bool changed = false;
    switch (f.kind) {
        case FieldKind::Number: {
            float v = std::get<float>(value);
            const bool slider = f.hi - f.lo <= 1000 && f.lo > -1e6;
            if (slider ? ImGui::SliderFloat(label.c_str(), &v, float(f.lo), float(f.hi))
                       : ImGui::DragFloat(label.c_str(), &v, drag_speed(f.lo, f.hi, v), float(f.lo), float(f.hi))) {
                value = std::clamp(v, float(f.lo), float(f.hi));
                changed = true;
            }
            break;
        }
        case FieldKind::Integer: {
            int v = std::get<int>(value);
            if (!f.allowed.empty()) {
                std::string items;
                int current = 0;
                for (size_t i = 0; i < f.allowed.size(); ++i) {
                    items += std::to_string(f.allowed[i]) + '\0';
                    if (f.allowed[i] == v) current = int(i);
                }
                if (ImGui::Combo(label.c_str(), &current, items.c_str())) {
                    value = f.allowed[size_t(current)];
                    changed = true;
                }
            } else if (ImGui::DragInt(label.c_str(), &v, 1.0f, int(f.lo), int(f.hi))) {
                value = std::clamp(v, int(f.lo), int(f.hi));
                changed = true;
            }
            break;
        }
        case FieldKind::Boolean: {
            bool v = std::get<bool>(value);
            if (ImGui::Checkbox(label.c_str(), &v)) {
                value = v;
                changed = true;
            }
            break;
        }
        case FieldKind::Colour: {
            Vec3 v = std::get<Vec3>(value);
            // HDR: light colours and emission may exceed 1.
            if (ImGui::ColorEdit3(label.c_str(), &v.x, ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR)) {
                for (float* c : {&v.x, &v.y, &v.z}) *c = std::clamp(*c, float(f.lo), float(f.hi));
                value = v;
                changed = true;
            }
            break;
        }
        case FieldKind::Vector: {
            Vec3 v = std::get<Vec3>(value);
            if (ImGui::DragFloat3(label.c_str(), &v.x, drag_speed(f.lo, f.hi, length(v)), float(f.lo), float(f.hi))) {
                value = v;
                changed = true;
            }
            break;
        }
        case FieldKind::Choice: {
            const std::string v = std::get<std::string>(value);
            int current = 0;
            std::string items;
            for (size_t i = 0; i < f.choices.size(); ++i) {
                items += std::string(f.choices[i]) + '\0';
                if (f.choices[i] == v) current = int(i);
            }
            if (ImGui::Combo(label.c_str(), &current, items.c_str())) {
                value = std::string(f.choices[size_t(current)]);
                changed = true;
            }
            break;
        }
    }
    if (!changed) return false;
    try {
        f.set(owner, value);
    } catch (const InputError& e) {
        error = e.what();
        return false;
    }
    return true;
}

template <typename Owner>
bool edit_fields(const std::vector<Field<Owner>>& fields, Owner& owner, std::string& error) {
    bool changed = false;
    for (const Field<Owner>& f : fields) changed |= edit_field(f, owner, error);
    return changed;
}

// The numbers and colours of a texture node's table, recursively (its inputs are nodes too).
bool edit_node_table(toml::table& table, const std::string& id) {
    bool changed = false;
    for (auto&& [key, node] : table) {
        const std::string label = std::string(key.str()) + "##" + id;
        if (auto* d = node.as_floating_point()) {
            float v = float(d->get());
            if (ImGui::DragFloat(label.c_str(), &v, std::max(0.01f, std::abs(v) * 0.01f))) {
                *d = double(v);
                changed = true;
            }
        } else if (auto* i = node.as_integer()) {
            int v = int(i->get());
            if (ImGui::DragInt(label.c_str(), &v, 0.2f)) {
                *i = int64_t(v);
                changed = true;
            }
        } else if (auto* a = node.as_array()) {
            if (a->size() == 3 && a->is_homogeneous(toml::node_type::none) == false) {
                float c[3];
                bool numbers = true;
                for (size_t k = 0; k < 3; ++k) {
                    if (auto x = a->get(k)->value<double>()) c[k] = float(*x);
                    else numbers = false;
                }
                if (numbers && ImGui::ColorEdit3(label.c_str(), c, ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR)) {
                    for (size_t k = 0; k < 3; ++k) a->replace(a->begin() + std::ptrdiff_t(k), double(c[k]));
                    changed = true;
                }
            }
        } else if (auto* t = node.as_table()) {
            if (ImGui::TreeNode(label.c_str())) {
                changed |= edit_node_table(*t, id + "." + std::string(key.str()));
                ImGui::TreePop();
            }
        }
    }
    return changed;
}

template <size_t N>
bool combo(const char* label, int& value, const char* const (&names)[N]) {
    std::string items;
    for (const char* n : names) items += std::string(n) + '\0';
    return ImGui::Combo(label, &value, items.c_str());
}

}  // namespace

static TextureNodePtr* texture_slot(Material& material, const std::string& k) {
    MaterialTextures& t = material.textures;
    if (k == "ambient") return &t.ambient;
    if (k == "diffuse") return &t.diffuse;
    if (k == "specular") return &t.specular;
    if (k == "shininess") return &t.shininess;
    if (k == "emission") return &t.emission;
    if (k == "roughness") return &t.roughness;
    if (k == "metallic") return &t.metallic;
    if (k == "normal") return &t.normal;
    if (k == "bump") return &t.bump;
    if (k == "reflectivity") return &t.reflectivity;
    if (k == "opacity") return &t.opacity;
    return nullptr;
}

void Viewer::reparse_node(Material& material, const std::string& key, const toml::table& node_table) {
    TextureNodePtr* slot = texture_slot(material, key);
    if (!slot) throw InputError("'" + key + "' in [[material]] '" + material.name + "' is not a texture node the window can edit");
    TextureCache cache;
    const std::filesystem::path folder = std::filesystem::path(scene->source).parent_path();
    const TextureParseContext context{scene->source, folder, &cache};
    *slot = parse_texture_node(node_table, "'" + key + "' in [[material]] '" + material.name + "'", context);
}

void Viewer::set_node_value(const std::string& material_name, const std::vector<std::string>& node_path,
                            const std::string& value_text) {
    const std::string where = "material[\"" + material_name + "\"]";
    Material* material = nullptr;
    for (Material& m : scene->materials)
        if (m.name == material_name) material = &m;
    if (!material) throw InputError(where + ": no material is named '" + material_name + "'");
    toml::table* table = nullptr;
    if (document)
        if (toml::array* materials = (*document)["material"].as_array())
            for (toml::node& n : *materials)
                if (auto* t = n.as_table(); t && (*t)["name"].value<std::string>() == material_name) table = t;
    if (!table) throw InputError(where + ": not a [[material]] of the scene file, so it has no texture nodes to edit");
    toml::table* node = (*table)[node_path[0]].as_table();
    if (!node) throw InputError(where + "." + node_path[0] + " is not a texture node");
    toml::table* parent = node;
    for (size_t i = 1; i + 1 < node_path.size(); ++i) {
        parent = (*parent)[node_path[i]].as_table();
        if (!parent) throw InputError(where + ": '" + node_path[i] + "' is not a texture node input");
    }
    toml::table parsed;
    try {
        parsed = toml::parse("value = " + value_text);
    } catch (const toml::parse_error& e) {
        throw InputError(where + ": the value is not TOML (" + std::string(e.description()) + "): " + value_text);
    }
    const std::string& key = node_path.back();
    const toml::table before = *node;
    parent->insert_or_assign(key, *parsed.get("value"));
    try {
        reparse_node(*material, node_path[0], *node);
    } catch (const InputError&) {
        *node = before;  // the node as it was, and its error
        throw;
    }
    edited_materials.push_back(material_name);
}

void Viewer::draw_panels() {
    ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, io.DisplaySize.y));
    ImGui::Begin("senca", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::PushItemWidth(200);
    std::string error;
    bool changed = false;

    ImGui::Text("%s", scene->source.c_str());
    ImGui::Text("frame: CPU %.1f ms, GPU %.2f ms", cpu_ms, gpu_ms);
    if (trace_picture_ >= 0) ImGui::Text("path trace: %d spp", trace_.samples());

    if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
        int m = int(mode), b = int(backend), p = int(pass);
        if (combo("view", m, kViewModeNames)) mode = ViewMode(m), changed = true;
        if (mode == ViewMode::Single && combo("backend", b, kBackendNames)) backend = Backend(b), changed = true;
        if (combo("pass", p, kPassNames)) pass = Pass(p), changed = true;
        if (ImGui::DragInt("trace spp", &trace_samples, 4.0f, 0, 1 << 20)) changed = true;
        ImGui::TextDisabled("drag: orbit, right: pan, wheel: dolly, WASDQE: fly, F: frame, Home, P: screenshot");
    }
    for (const char* header : {"camera", "output", "fog", "shadows", "environment", "materials"})
        if (take_open_request(header)) opened_headers_.push_back(header);
    auto header = [&](const char* title, const char* key, ImGuiTreeNodeFlags flags = 0) {
        if (std::find(opened_headers_.begin(), opened_headers_.end(), std::string(key)) != opened_headers_.end()) {
            ImGui::SetNextItemOpen(true);
            opened_headers_.erase(std::find(opened_headers_.begin(), opened_headers_.end(), std::string(key)));
        }
        return ImGui::CollapsingHeader(title, flags);
    };
    if (header("Camera", "camera")) changed |= edit_fields(camera_fields(), scene->camera, error);
    if (ImGui::CollapsingHeader("Shading", ImGuiTreeNodeFlags_DefaultOpen))
        changed |= edit_fields(shading_fields(), scene->shading, error);
    if (header("Output", "output")) {
        // The size is the window's: the others (samples, exposure, tone map, background, encoding).
        for (const Field<OutputSettings>& f : output_fields())
            if (f.key != "width" && f.key != "height") changed |= edit_field(f, scene->output, error);
    }
    if (header("Fog", "fog")) changed |= edit_fields(fog_fields(), scene->fog, error);
    if (header("Shadows", "shadows")) changed |= edit_fields(shadow_fields(), scene->shadows, error);
    if (scene->environment && header("Environment", "environment"))
        changed |= edit_fields(environment_fields(), *scene->environment, error);

    if (ImGui::CollapsingHeader("Lights", ImGuiTreeNodeFlags_DefaultOpen)) {
        int remove = -1;
        for (size_t i = 0; i < scene->lights.size(); ++i) {
            Light& light = scene->lights[i];
            ImGui::PushID(int(i));
            const char* types[] = {"directional", "point", "spot"};
            const std::string title = "light " + std::to_string(i) + " (" + types[int(light.type)] + ")";
            // Off: the light's three colours black (it lights nothing, and Save as writes it so);
            // on again, they come back.
            if (light_off_colours.size() < scene->lights.size()) light_off_colours.resize(scene->lights.size());
            std::optional<std::array<Color, 3>>& kept = light_off_colours[i];
            bool on = !kept;
            if (ImGui::Checkbox("##on", &on)) {
                if (!on) {
                    kept = std::array<Color, 3>{light.ambient, light.diffuse, light.specular};
                    light.ambient = light.diffuse = light.specular = Color(0.0f);
                } else {
                    light.ambient = (*kept)[0];
                    light.diffuse = (*kept)[1];
                    light.specular = (*kept)[2];
                    kept.reset();
                }
                changed = true;
            }
            ImGui::SameLine();
            if (take_open_request("light " + std::to_string(i))) ImGui::SetNextItemOpen(true);
            const bool open = ImGui::TreeNode("light", "%s", title.c_str());
            if (open) {
                changed |= edit_fields(light_fields(), light, error);
                if (ImGui::Button("remove")) remove = int(i);
                ImGui::TreePop();
            }
            ImGui::PopID();
        }
        if (remove >= 0) {
            scene->lights.erase(scene->lights.begin() + remove);
            if (size_t(remove) < light_off_colours.size()) light_off_colours.erase(light_off_colours.begin() + remove);
            changed = true;
        }
        if (ImGui::Button("add a point light")) {
            Light light;
            light.type = LightType::Point;
            light.position = scene->camera.position;
            scene->lights.push_back(light);
            changed = true;
        }
    }

    if (header("Materials", "materials")) {
        toml::array* doc_materials = document ? (*document)["material"].as_array() : nullptr;
        for (size_t i = 0; i < scene->materials.size(); ++i) {
            Material& material = scene->materials[i];
            ImGui::PushID(int(1000 + i));
            if (take_open_request("material " + material.name)) ImGui::SetNextItemOpen(true);
            if (ImGui::TreeNode("material", "%s", material.name.c_str())) {
                bool edited = edit_fields(material_fields(), material, error);
                // Texture nodes: their parameters, edited in the scene document and parsed again.
                toml::table* table = nullptr;
                if (doc_materials)
                    for (toml::node& n : *doc_materials)
                        if (auto* t = n.as_table(); t && (*t)["name"].value<std::string>() == material.name) table = t;
                if (table) {
                    for (auto&& [key, node] : *table) {
                        auto* node_table = node.as_table();
                        const std::string k(key.str());
                        if (!node_table || k == "displacement") continue;
                        if (!ImGui::TreeNode(k.c_str(), "%s (texture node)", k.c_str())) continue;
                        if (edit_node_table(*node_table, material.name + "." + k)) {
                            try {
                                reparse_node(material, k, *node_table);
                                edited = true;
                            } catch (const InputError& e) {
                                error = e.what();
                            }
                        }
                        ImGui::TreePop();
                    }
                }
                if (edited) {
                    edited_materials.push_back(material.name);
                    changed = true;
                }
                ImGui::TreePop();
            }
            ImGui::PopID();
        }
    }

    if (ImGui::CollapsingHeader("File", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::Button("reload")) {
            try {
                load(true);
                set_status("reloaded " + options.input);
            } catch (const InputError& e) {
                set_status(e.what(), true);
            }
        }
        ImGui::InputText("##save", save_path, sizeof save_path);
        ImGui::SameLine();
        if (ImGui::Button("save as")) {
            try {
                save(save_path);
            } catch (const std::exception& e) {
                set_status(e.what(), true);
            }
        }
    }
    ImGui::PopItemWidth();
    if (!error.empty()) set_status(error, true);
    if (!status.empty()) {
        ImGui::Separator();
        if (status_is_error) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 120, 100, 255));
        ImGui::TextWrapped("%s", status.c_str());
        if (status_is_error) ImGui::PopStyleColor();
    }
    ImGui::End();
    if (changed) dirty = true;
}

}  // namespace senca::view
