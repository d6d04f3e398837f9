// The GL backend's settings (gl/gl_renderer.h), apart from it so that front ends and the
// renderer factory can name them without OpenGL's headers.
#pragma once

namespace senca::gl {

struct GlSettings {
    // Which EGL device renders: -1 picks the first that gives an OpenGL 4.5 core context (the
    // device platform's GPUs, then Mesa's surfaceless platform); N is the N-th EGL device.
    int gpu = -1;
};

}  // namespace senca::gl
