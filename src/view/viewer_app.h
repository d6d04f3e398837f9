// The viewer's window and its state (view/viewer.h), shared by the loop (viewer.cpp) and the
// panels (panels.cpp). Internal to src/view.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/image.h"
#include "gl/gl_context.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"
#include "view/progressive_trace.h"
#include "view/scene_files.h"
#include "view/view_script.h"
#include "view/viewer.h"

struct GLFWwindow;

namespace senca::gl {
class GlRenderer;
}

namespace senca::view {

enum class ViewMode { Single, Methods, Backends };
enum class Backend { Gl, Raster, Trace };
enum class Pass { Sum, Ambient, Diffuse, Specular, Emission };

inline constexpr const char* kViewModeNames[] = {"single", "methods", "backends"};
inline constexpr const char* kBackendNames[] = {"gl", "raster", "trace"};
inline constexpr const char* kPassNames[] = {"sum", "ambient", "diffuse", "specular", "emission"};

// One picture on screen: its 8-bit pixels as a texture, where it is drawn, and its caption.
struct Picture {
    unsigned texture = 0;
    int width = 0, height = 0;   // of the image
    float x = 0, y = 0, w = 0, h = 0;  // where it is drawn, in window pixels
    std::string caption;
};

class Viewer {
public:
    explicit Viewer(const ViewerOptions& options);
    ~Viewer();
    int run();

    // The panels (panels.cpp): returns whether the scene or the view changed.
    void draw_panels();
    // A texture node's parameter in the scene document (material["floor"].diffuse.scale = 4:
    // material_name "floor", node_path {"diffuse", "scale"}), the node parsed again from it;
    // InputError (the node parser's) leaves the node as it was.
    void set_node_value(const std::string& material_name, const std::vector<std::string>& node_path,
                        const std::string& value_text);
    void reparse_node(Material& material, const std::string& key, const toml::table& node_table);

private:
    friend struct Panels;
    void open_window();
    void load(bool keep_camera);
    void render_pictures();
    void show(Picture& picture, const Image& linear, const std::string& caption);
    void layout_pictures();
    void handle_input();
    void restart_trace(bool mesh_changed, int width, int height);
    void poll_files();
    void screenshot(const std::string& path, bool whole_window);
    void save(const std::string& path);
    // The next script command; false while it waits (for samples, a reload, time).
    bool run_script_command();
    void set_status(const std::string& message, bool error = false);

public:
    // State the panels edit (panels.cpp reads and writes these directly).
    ViewerOptions options;
    std::unique_ptr<Scene> scene;
    std::optional<toml::table> document;  // the scene file as parsed (its texture nodes are edited here)
    Camera home_camera;
    ViewMode mode = ViewMode::Single;
    Backend backend = Backend::Gl;
    Pass pass = Pass::Sum;
    int trace_samples = 1024;
    std::optional<int> window_width, window_height;
    bool dirty = true;           // the pictures must be made again
    bool mesh_changed = true;    // the trace's copy of the mesh too
    std::string status;
    bool status_is_error = false;
    std::vector<std::optional<std::array<Color, 3>>> light_off_colours;  // per light: its colours while it is off
    std::vector<std::string> edited_materials;  // names, for Save as's warning
    char save_path[512] = {};
    std::vector<std::string> open_panels;
    std::vector<std::string> opened_headers_;  // taken from open_panels, opened at their header  // panels a script asked to open ("light 0", "materials", ...)
    bool take_open_request(const std::string& name) {
        auto it = std::find(open_panels.begin(), open_panels.end(), name);
        if (it == open_panels.end()) return false;
        open_panels.erase(it);
        return true;
    }
    double cpu_ms = 0, gpu_ms = 0;  // the last frame's renders

private:
    GLFWwindow* window_ = nullptr;
    std::shared_ptr<gl::GlContext> context_;
    std::unique_ptr<gl::GlRenderer> gl_;
    std::unique_ptr<Renderer> raster_;
    ProgressiveTrace trace_;
    int trace_picture_ = -1;  // which picture shows the trace (-1: none)
    int shown_trace_samples_ = 0;  // the samples of the trace picture on screen
    std::vector<Picture> pictures_;
    FileWatch watch_;
    std::chrono::steady_clock::time_point last_poll_{};
    bool reloaded_ = false;  // since the script's wait-reload began
    std::vector<ScriptCommand> script_;
    size_t script_next_ = 0;
    std::optional<std::chrono::steady_clock::time_point> wait_since_;
    int frames_to_wait_ = 0;
    std::string pending_screenshot_;
    bool pending_screenshot_window_ = false;
    bool quit_ = false;
    // While a drag or a slider moves, frames are drawn at 1 sample per pixel (a preview) and at
    // the scene's samples once it stops, so the window follows the hand on a slow GPU.
    bool interacting_ = false;
    bool preview_shown_ = false;
    int exit_status_ = 0;
    double last_x_ = 0, last_y_ = 0;
    int dragged_button_ = -1;  // the GLFW mouse button of the drag under way, -1: none
    std::chrono::steady_clock::time_point last_frame_ = std::chrono::steady_clock::now();
    static constexpr float kPanelWidth = 380;
};

}  // namespace senca::view
