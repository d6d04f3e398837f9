#include "view/viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include "core/error.h"
#include "core/image_file.h"
#include "core/tone_map.h"
#include "gl/gl_renderer.h"
#include "render/scene_overrides.h"
#include "scene/scene_fields.h"
#include "scene/scene_writer.h"
#include "view/camera_control.h"
#include "view/viewer_app.h"

namespace senca::view {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// A one-line failure of the window itself (no display, no context): exit status 1.
struct NoWindow : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string glfw_error_text;
void on_glfw_error(int, const char* description) { glfw_error_text = description ? description : "unknown error"; }

template <size_t N>
int index_of(const char* const (&names)[N], const std::string& name, const char* what) {
    for (size_t i = 0; i < N; ++i)
        if (name == names[i]) return int(i);
    std::string list;
    for (size_t i = 0; i < N; ++i) list += std::string(i ? ", " : "") + names[i];
    throw InputError(std::string(what) + " must be one of " + list + " (got '" + name + "')");
}

float number_word(const std::string& word) {
    char* end = nullptr;
    const float v = std::strtof(word.c_str(), &end);
    if (end == word.c_str() || *end || !std::isfinite(v)) throw InputError("'" + word + "' is not a number");
    return v;
}

int count_word(const std::string& word) {
    const float v = number_word(word);
    if (v < 0 || v != std::floor(v) || v > 1e7) throw InputError("'" + word + "' is not a count");
    return int(v);
}

const char* method_caption(ShadingMethod m) { return method_name(m); }

}  // namespace

Viewer::Viewer(const ViewerOptions& o) : options(o), trace_samples(o.trace_samples) {
    if (!options.script.empty()) script_ = read_script(options.script);
    load(false);  // a bad scene fails before a window opens
    open_window();
}

Viewer::~Viewer() {
    for (Picture& p : pictures_)
        if (p.texture) glDeleteTextures(1, &p.texture);
    gl_.reset();
    raster_.reset();
    if (window_) {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        context_.reset();
        glfwDestroyWindow(window_);
    }
    glfwTerminate();
}

void Viewer::open_window() {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
        throw NoWindow("no display (DISPLAY is not set)");
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) throw NoWindow("no display (" + glfw_error_text + ")");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    int width = options.window_width.value_or(int(kPanelWidth) + scene->output.width + 20);
    int height = options.window_height.value_or(std::max(scene->output.height + 40, 760));
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor())
        if (const GLFWvidmode* mode = glfwGetVideoMode(monitor)) {
            width = std::min(width, mode->width);
            height = std::min(height, mode->height);
        }
    const std::string title = "senca view - " + std::filesystem::path(options.input).filename().string();
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) throw NoWindow("the display gives no OpenGL 4.5 core window (" + glfw_error_text + ")");
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(script_.empty() ? 1 : 0);
    context_ = std::shared_ptr<gl::GlContext>(gl::GlContext::adopt_current());

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 450");
    glfwGetCursorPos(window_, &last_x_, &last_y_);

    gl_ = std::make_unique<gl::GlRenderer>(*scene, context_);
    raster_ = make_renderer("raster", *scene);
}

void Viewer::load(bool keep_camera) {
    SceneOverrides overrides;
    overrides.width = options.width;
    overrides.height = options.height;
    LoadOptions load_options_ = load_options(overrides);
    load_options_.passes = true;  // the window shows the passes on request
    auto fresh = std::make_unique<Scene>(load_scene(options.input, load_options_));
    apply_overrides(*fresh, overrides);
    std::optional<toml::table> fresh_document;
    if (std::filesystem::path(options.input).extension() == ".toml") {
        try {
            fresh_document = toml::parse_file(options.input);
        } catch (const toml::parse_error&) {
            // load_scene parsed it a moment ago; a file rewritten since is reloaded again
        }
    }
    const Camera loaded_camera = fresh->camera;
    if (keep_camera && scene) fresh->camera = scene->camera;
    // The renderers hold the old scene: they go first.
    gl_.reset();
    raster_.reset();
    scene = std::move(fresh);
    document = std::move(fresh_document);
    home_camera = loaded_camera;
    if (context_) {
        gl_ = std::make_unique<gl::GlRenderer>(*scene, context_);
        raster_ = make_renderer("raster", *scene);
    }
    watch_ = FileWatch(scene_files(*scene));
    edited_materials.clear();
    light_off_colours.clear();
    dirty = mesh_changed = true;
    const std::filesystem::path out_dir = std::filesystem::path(options.input).parent_path();
    if (!save_path[0]) {
        const std::string suggestion =
            (out_dir / (std::filesystem::path(options.input).stem().string() + "-edited.toml")).string();
        std::snprintf(save_path, sizeof save_path, "%s", suggestion.c_str());
    }
    for (const std::string& w : scene->warnings) std::fprintf(stderr, "senca view: warning: %s\n", w.c_str());
}

void Viewer::set_status(const std::string& message, bool error) {
    status = message;
    status_is_error = error;
}

void Viewer::restart_trace(bool changed, int width, int height) {
    trace::TraceSettings settings;
    trace_.restart(*scene, changed, settings, width, height, trace_samples, options.threads);
}

void Viewer::show(Picture& picture, const Image& linear, const std::string& caption) {
    // What `senca render` writes to a PNG: exposure and tone map, then the encoding's 8 bits.
    const Image shown = apply_tone_mapping(linear, scene->output.tone_mapping);
    std::vector<uint8_t> rgba(size_t(shown.width) * size_t(shown.height) * 4);
    for (size_t i = 0; i < shown.pixels.size(); ++i) {
        const Color& c = shown.pixels[i];
        rgba[4 * i + 0] = encode_8bit(c.x, scene->output.encoding);
        rgba[4 * i + 1] = encode_8bit(c.y, scene->output.encoding);
        rgba[4 * i + 2] = encode_8bit(c.z, scene->output.encoding);
        rgba[4 * i + 3] = 255;
    }
    if (!picture.texture) glGenTextures(1, &picture.texture);
    glBindTexture(GL_TEXTURE_2D, picture.texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, shown.width, shown.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    picture.width = shown.width;
    picture.height = shown.height;
    picture.caption = caption;
}

void Viewer::layout_pictures() {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const float x0 = kPanelWidth + 10, y0 = 28, gap = 10;
    const float area_w = std::max(1.0f, float(fw) - x0 - 10), area_h = std::max(1.0f, float(fh) - y0 - 10);
    float x = x0;
    for (Picture& p : pictures_) {
        const float room_w = (area_w - gap * float(pictures_.size() - 1)) / float(pictures_.size());
        // 1:1 where it fits (exact pixels), else scaled down to fit.
        const float s = std::min({1.0f, room_w / float(p.width), area_h / float(p.height)});
        p.w = s == 1.0f ? float(p.width) : std::floor(float(p.width) * s);
        p.h = s == 1.0f ? float(p.height) : std::floor(float(p.height) * s);
        p.x = x;
        p.y = y0;
        x += p.w + gap;
        glBindTexture(GL_TEXTURE_2D, p.texture);
        const GLint filter = s == 1.0f ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    }
}

void Viewer::render_pictures() {
    if (!dirty && !interacting_ && preview_shown_) dirty = true;  // the hand stopped: the full picture
    if (!dirty) {
        if (trace_picture_ >= 0) {
            Image mean;
            int samples = 0;
            if (trace_.take(mean, samples)) {
                show(pictures_[size_t(trace_picture_)], mean, "path trace, " + std::to_string(samples) + " spp");
                shown_trace_samples_ = samples;
            }
        }
        return;
    }
    dirty = false;
    const bool preview = interacting_ && scene->output.samples > 1;
    preview_shown_ = preview;
    const int own_samples = scene->output.samples;
    if (preview) scene->output.samples = 1;
    struct RestoreSamples {
        Scene& scene;
        int samples;
        ~RestoreSamples() { scene.output.samples = samples; }
    } restore_samples{*scene, own_samples};
    const Clock::time_point start = Clock::now();
    gpu_ms = 0;
    const int width = scene->output.width, height = scene->output.height;
    const int count = mode == ViewMode::Single ? 1 : 3;
    // Side by side, the three pictures are made at the size they are shown (same aspect).
    int w = width, h = height;
    if (count > 1) {
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        const float room_w = (float(fw) - kPanelWidth - 40) / 3.0f, room_h = float(fh) - 40;
        const float s = std::min({1.0f, room_w / float(width), room_h / float(height)});
        w = std::max(1, int(std::floor(float(width) * s)));
        h = std::max(1, int(std::floor(float(height) * s)));
    }
    pictures_.resize(size_t(count));
    const bool passes = pass != Pass::Sum;
    const std::string pass_caption =
        (passes ? std::string(", ") + kPassNames[int(pass)] : std::string()) + (preview ? " (moving: 1 sample)" : "");
    auto pick = [&](const RenderOutput& out) -> const Image& {
        switch (pass) {
            case Pass::Ambient: return out.ambient;
            case Pass::Diffuse: return out.diffuse;
            case Pass::Specular: return out.specular;
            case Pass::Emission: return out.emission;
            case Pass::Sum: break;
        }
        return out.color;
    };
    // One frame by a backend at w x h with a method, the scene as it is otherwise.
    auto draw = [&](Renderer& renderer, ShadingMethod method) {
        const ShadingMethod own = scene->shading.method;
        scene->output.width = w;
        scene->output.height = h;
        scene->shading.method = method;
        RenderOptions render_options;
        render_options.threads = options.threads;
        render_options.passes = passes;
        RenderOutput out;
        try {
            renderer.render(render_options, out);
        } catch (...) {
            scene->output.width = width;
            scene->output.height = height;
            scene->shading.method = own;
            throw;
        }
        scene->output.width = width;
        scene->output.height = height;
        scene->shading.method = own;
        gpu_ms += out.stats.gpu_ms;
        return out;
    };
    const ShadingMethod method = scene->shading.method;
    const std::string method_text = method_caption(method);
    int trace_at = -1;
    try {
        if (mode == ViewMode::Single) {
            if (backend == Backend::Gl) show(pictures_[0], pick(draw(*gl_, method)), "GPU (gl), " + method_text + pass_caption);
            if (backend == Backend::Raster)
                show(pictures_[0], pick(draw(*raster_, method)), "CPU raster, " + method_text + pass_caption);
            if (backend == Backend::Trace) trace_at = 0;
        } else if (mode == ViewMode::Methods) {
            const ShadingMethod methods[] = {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong};
            for (int i = 0; i < 3; ++i)
                show(pictures_[size_t(i)], pick(draw(*gl_, methods[i])),
                     std::string("GPU (gl), ") + method_caption(methods[i]) + pass_caption);
        } else {
            show(pictures_[0], pick(draw(*gl_, method)), "GPU (gl), " + method_text + pass_caption);
            show(pictures_[1], pick(draw(*raster_, method)), "CPU raster, " + method_text + pass_caption);
            trace_at = 2;
        }
    } catch (const std::exception& e) {
        set_status(e.what(), true);
    }
    cpu_ms = ms_since(start);
    if (trace_at >= 0) {
        restart_trace(mesh_changed, w, h);
        mesh_changed = false;
        shown_trace_samples_ = 0;
        Picture& p = pictures_[size_t(trace_at)];
        if (p.width != w || p.height != h) show(p, Image(w, h, scene->output.background), "path trace, 0 spp");
        p.caption = "path trace, starting" + std::string(passes ? " (the sum: a trace has no passes)" : "");
    } else {
        trace_.pause();
    }
    trace_picture_ = trace_at;
}

void Viewer::handle_input() {
    ImGuiIO& io = ImGui::GetIO();
    double x = 0, y = 0;
    glfwGetCursorPos(window_, &x, &y);
    const float dx = float(x - last_x_), dy = float(y - last_y_);
    last_x_ = x;
    last_y_ = y;
    Camera& camera = scene->camera;
    const float view_pixels = pictures_.empty() ? 500.0f : std::max(1.0f, pictures_[0].h);
    const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    const bool middle = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    // A drag moves the camera by the pointer's motion since the last frame only while the same
    // button was down then too: motion before the press (frames are slow on a CPU GPU) is not a drag.
    const bool left_drag = left && dragged_button_ == GLFW_MOUSE_BUTTON_LEFT;
    const bool right_drag = right && dragged_button_ == GLFW_MOUSE_BUTTON_RIGHT;
    const bool middle_drag = middle && dragged_button_ == GLFW_MOUSE_BUTTON_MIDDLE;
    if (!left && !right && !middle) dragged_button_ = -1;
    else if (dragged_button_ < 0 && !io.WantCaptureMouse)
        dragged_button_ = left ? GLFW_MOUSE_BUTTON_LEFT : right ? GLFW_MOUSE_BUTTON_RIGHT : GLFW_MOUSE_BUTTON_MIDDLE;
    interacting_ = dragged_button_ >= 0 || ImGui::IsAnyItemActive();
    if (dragged_button_ >= 0 && (dx != 0 || dy != 0)) {
        if (left_drag) {
            orbit(camera, -dx * 0.3f, dy * 0.3f);
            dirty = true;
        } else if (right_drag) {
            pan(camera, -dx / view_pixels, dy / view_pixels);
            dirty = true;
        } else if (middle_drag) {
            dolly(camera, std::exp(dy * 0.01f));
            dirty = true;
        }
    }
    if (!io.WantCaptureMouse) {
        if (io.MouseWheel != 0) {
            dolly(camera, std::pow(0.9f, io.MouseWheel));
            dirty = true;
        }
    }
    if (!io.WantCaptureKeyboard) {
        const float seconds = std::min(0.1f, io.DeltaTime);
        const float speed = length(camera.look_at - camera.position) * seconds;  // the distance to look_at per second
        Vec3 move{0, 0, 0};
        if (glfwGetKey(window_, GLFW_KEY_W) == GLFW_PRESS) move.z += speed;
        if (glfwGetKey(window_, GLFW_KEY_S) == GLFW_PRESS) move.z -= speed;
        if (glfwGetKey(window_, GLFW_KEY_D) == GLFW_PRESS) move.x += speed;
        if (glfwGetKey(window_, GLFW_KEY_A) == GLFW_PRESS) move.x -= speed;
        if (glfwGetKey(window_, GLFW_KEY_E) == GLFW_PRESS) move.y += speed;
        if (glfwGetKey(window_, GLFW_KEY_Q) == GLFW_PRESS) move.y -= speed;
        if (move.x != 0 || move.y != 0 || move.z != 0) {
            fly(camera, move);
            dirty = true;
            interacting_ = true;
        }
        if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) {
            frame_camera(*scene);
            dirty = true;
        }
        if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) {
            camera = home_camera;
            dirty = true;
        }
        if (ImGui::IsKeyPressed(GLFW_KEY_P, false)) {
            for (int n = 1;; ++n) {
                const std::string name = "senca-screenshot-" + std::to_string(n) + ".png";
                if (!std::filesystem::exists(name)) {
                    pending_screenshot_ = name;
                    pending_screenshot_window_ = false;
                    break;
                }
            }
        }
    }
}

void Viewer::poll_files() {
    if (ms_since(last_poll_) < 250) return;
    last_poll_ = Clock::now();
    if (!watch_.changed()) return;
    try {
        load(true);
        set_status("reloaded " + options.input);
    } catch (const InputError& e) {
        // The last good scene stays; the file's error is shown until the next good edit.
        set_status(e.what(), true);
    }
    reloaded_ = true;
}

void Viewer::screenshot(const std::string& path, bool whole_window) {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    int x = 0, y = 0, w = fw, h = fh;
    if (!whole_window && !pictures_.empty()) {
        float x1 = 1e9f, y1 = 1e9f, x2 = 0, y2 = 0;
        for (const Picture& p : pictures_) {
            x1 = std::min(x1, p.x);
            y1 = std::min(y1, p.y);
            x2 = std::max(x2, p.x + p.w);
            y2 = std::max(y2, p.y + p.h);
        }
        x = int(x1);
        y = int(y1);
        w = std::min(fw - x, int(x2) - x);
        h = std::min(fh - y, int(y2) - y);
    }
    std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, fh - y - h, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    // The window's bytes as they are: a linear "encoding" of k / 255 writes k back.
    Image image(w, h);
    for (int row = 0; row < h; ++row)
        for (int col = 0; col < w; ++col) {
            const uint8_t* p = &rgb[(size_t(h - 1 - row) * size_t(w) + size_t(col)) * 3];
            image.at(col, row) = Color(p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f);
        }
    write_image(path, image, OutputEncoding::Linear);
    set_status("saved " + path);
}

void Viewer::save(const std::string& path) {
    const SceneText text = write_scene_file(*scene, path, document ? &*document : nullptr);
    std::string lost;
    for (const std::string& name : text.unwritten_materials)
        if (std::find(edited_materials.begin(), edited_materials.end(), name) != edited_materials.end())
            lost += (lost.empty() ? "" : ", ") + ("'" + name + "'");
    if (lost.empty()) set_status("saved " + path);
    else set_status("saved " + path + "; not kept: the edits of " + lost + " (materials of mesh files)", true);
}

bool Viewer::run_script_command() {
    if (script_next_ >= script_.size()) return true;
    const ScriptCommand& c = script_[script_next_];
    const std::string& n = c.name;
    auto waited_seconds = [&] {
        if (!wait_since_) wait_since_ = Clock::now();
        return ms_since(*wait_since_) / 1000.0;
    };
    auto done = [&] {
        wait_since_.reset();
        ++script_next_;
        return true;
    };
    try {
        if (n == "set") {
            const size_t eq = c.rest.find('=');
            std::string path = c.rest.substr(0, eq), value = c.rest.substr(eq + 1);
            path.erase(path.find_last_not_of(" \t") + 1);
            value.erase(0, value.find_first_not_of(" \t"));
            // material[NAME].KEY.PARAM...: a texture node's parameter.
            const size_t close_bracket = path.find(']');
            if (path.rfind("material[", 0) == 0 && close_bracket != std::string::npos &&
                std::count(path.begin() + std::ptrdiff_t(close_bracket), path.end(), '.') >= 2) {
                std::string name = path.substr(9, close_bracket - 9);
                if (name.size() > 1 && (name[0] == '"' || name[0] == '\'')) name = name.substr(1, name.size() - 2);
                std::vector<std::string> node_path;
                std::string rest = path.substr(close_bracket + 2);
                for (size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1))
                    node_path.push_back(rest.substr(0, dot));
                node_path.push_back(rest);
                set_node_value(name, node_path, value);
                dirty = true;
                return done();
            }
            set_scene_value(*scene, path, value);
            if (path.rfind("material", 0) == 0) {
                const size_t open = path.find('['), close = path.find(']');
                std::string index = path.substr(open + 1, close - open - 1);
                if (index.size() > 1 && (index[0] == '"' || index[0] == '\'')) index = index.substr(1, index.size() - 2);
                for (const Material& m : scene->materials)
                    if (m.name == index) edited_materials.push_back(m.name);
                if (!index.empty() && std::isdigit(static_cast<unsigned char>(index[0])) &&
                    size_t(std::stoul(index)) < scene->materials.size())
                    edited_materials.push_back(scene->materials[std::stoul(index)].name);
            }
            dirty = true;
        } else if (n == "orbit") {
            orbit(scene->camera, number_word(c.words[0]), number_word(c.words[1]));
            dirty = true;
        } else if (n == "pan") {
            pan(scene->camera, number_word(c.words[0]), number_word(c.words[1]));
            dirty = true;
        } else if (n == "dolly") {
            const float f = number_word(c.words[0]);
            if (!(f > 0)) throw InputError("dolly: the factor must be > 0");
            dolly(scene->camera, f);
            dirty = true;
        } else if (n == "fly") {
            fly(scene->camera, {number_word(c.words[0]), number_word(c.words[1]), number_word(c.words[2])});
            dirty = true;
        } else if (n == "frame") {
            frame_camera(*scene);
            dirty = true;
        } else if (n == "home") {
            scene->camera = home_camera;
            dirty = true;
        } else if (n == "view") {
            mode = ViewMode(index_of(kViewModeNames, c.words[0], "view"));
            dirty = true;
        } else if (n == "backend") {
            backend = Backend(index_of(kBackendNames, c.words[0], "backend"));
            dirty = true;
        } else if (n == "pass") {
            pass = Pass(index_of(kPassNames, c.words[0], "pass"));
            dirty = true;
        } else if (n == "trace-samples") {
            trace_samples = count_word(c.words[0]);
            dirty = true;
        } else if (n == "wait-samples") {
            const int wanted = count_word(c.words[0]);
            if (trace_picture_ < 0 && !dirty)
                throw InputError("wait-samples: no picture shows the path trace (view backends, or backend trace)");
            if (trace_samples > 0 && wanted > trace_samples)
                throw InputError("wait-samples " + std::to_string(wanted) + ": the trace stops at trace-samples " +
                                 std::to_string(trace_samples));
            if (dirty || shown_trace_samples_ < wanted) {
                if (waited_seconds() > 600) throw InputError("wait-samples: not reached in 600 s");
                return false;
            }
        } else if (n == "wait-reload") {
            if (!wait_since_) reloaded_ = false;
            if (!reloaded_) {
                if (waited_seconds() > 60) throw InputError("wait-reload: no scene file changed in 60 s");
                return false;
            }
        } else if (n == "reload") {
            try {
                load(true);
                set_status("reloaded " + options.input);
            } catch (const InputError& e) {
                set_status(e.what(), true);
            }
        } else if (n == "save") {
            save(c.words[0]);
        } else if (n == "screenshot" || n == "screenshot-window") {
            pending_screenshot_ = c.words[0];
            pending_screenshot_window_ = n == "screenshot-window";
        } else if (n == "open") {
            open_panels.push_back(c.rest);
        } else if (n == "print-status") {
            std::printf("%s\n", status.c_str());
            std::fflush(stdout);
        } else if (n == "frames") {
            if (!wait_since_) frames_to_wait_ = count_word(c.words[0]);
            waited_seconds();
            if (frames_to_wait_-- > 0) return false;
        } else if (n == "sleep") {
            if (waited_seconds() * 1000 < number_word(c.words[0])) return false;
        } else if (n == "quit") {
            quit_ = true;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "senca view: %s:%d: %s\n", options.script.c_str(), c.line, e.what());
        exit_status_ = 2;
        quit_ = true;
    }
    return done();
}

int Viewer::run() {
    while (!quit_ && !glfwWindowShouldClose(window_)) {
        // Drawing, converging or scripted: a frame as soon as it can; otherwise wait for input
        // (10 ms while a script waits, so its sleep does not spin the processor).
        if (dirty || (trace_picture_ >= 0 && trace_.samples() < trace_samples)) glfwPollEvents();
        else glfwWaitEventsTimeout(script_next_ < script_.size() ? 0.01 : 0.25);  // wakes to look at the files
        poll_files();
        if (script_next_ < script_.size()) run_script_command();
        if (quit_) break;

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        draw_panels();
        handle_input();
        render_pictures();
        layout_pictures();
        ImDrawList* background = ImGui::GetBackgroundDrawList();
        for (const Picture& p : pictures_) {
            if (!p.texture) continue;
            background->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(p.texture)), ImVec2(p.x, p.y),
                                 ImVec2(p.x + p.w, p.y + p.h));
            background->AddText(ImVec2(p.x, p.y - 20), IM_COL32(230, 230, 230, 255), p.caption.c_str());
        }
        ImGui::Render();
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, fw, fh);
        glDisable(GL_FRAMEBUFFER_SRGB);
        glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (!pending_screenshot_.empty()) {
            try {
                screenshot(pending_screenshot_, pending_screenshot_window_);
            } catch (const std::exception& e) {
                set_status(e.what(), true);
                if (!script_.empty()) {
                    std::fprintf(stderr, "senca view: %s\n", e.what());
                    exit_status_ = 1;
                    quit_ = true;
                }
            }
            pending_screenshot_.clear();
        }
        glfwSwapBuffers(window_);
    }
    return exit_status_;
}

int run_viewer(const ViewerOptions& options) {
    try {
        Viewer viewer(options);
        return viewer.run();
    } catch (const NoWindow& e) {
        std::fprintf(stderr, "senca view: %s; senca render draws without one\n", e.what());
        return 1;
    } catch (const InputError& e) {
        std::fprintf(stderr, "senca view: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "senca view: %s\n", e.what());
        return 1;
    }
}

}  // namespace senca::view
