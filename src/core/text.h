// Text labels drawn into an image (for side-by-side comparisons), with a TrueType font.
#pragma once

#include <string>

#include "core/image.h"

namespace senca {

// The font labels use: DejaVu Sans from Debian's fonts-dejavu-core.
std::string default_font_path();

// Draws text with its top-left corner at (x, y), pixel_height tall, in colour over a dark
// band that keeps it readable on any image. RenderError when the font cannot be read.
void draw_label(Image& image, int x, int y, const std::string& text, float pixel_height, const Color& color);

}  // namespace senca
