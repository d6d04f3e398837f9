#include "core/text.h"

#include <fstream>
#include <iterator>
#include <mutex>
#include <vector>

#include <stb/stb_truetype.h>

#include "core/error.h"

namespace senca {

std::string default_font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

namespace {

struct Font {
    std::vector<unsigned char> data;
    stbtt_fontinfo info{};
};

const Font& load_font() {
    static Font font;
    static std::once_flag once;
    static bool ok = false;
    std::call_once(once, [] {
        std::ifstream in(default_font_path(), std::ios::binary);
        font.data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        ok = !font.data.empty() && stbtt_InitFont(&font.info, font.data.data(), 0);
    });
    if (!ok) throw RenderError(default_font_path() + ": cannot read the label font (install fonts-dejavu-core)");
    return font;
}

}  // namespace

void draw_label(Image& image, int x, int y, const std::string& text, float pixel_height, const Color& color) {
    const Font& font = load_font();
    float scale = stbtt_ScaleForPixelHeight(&font.info, pixel_height);
    int ascent, descent, gap;
    stbtt_GetFontVMetrics(&font.info, &ascent, &descent, &gap);
    int baseline = y + int(ascent * scale + 0.5f);

    // Measure, then darken a band under the text.
    float width = 0;
    for (unsigned char ch : text) {
        int advance, bearing;
        stbtt_GetCodepointHMetrics(&font.info, ch, &advance, &bearing);
        width += advance * scale;
    }
    int pad = int(pixel_height * 0.25f);
    for (int py = std::max(0, y - pad); py < std::min(image.height, y + int(pixel_height) + pad); ++py)
        for (int px = std::max(0, x - pad); px < std::min(image.width, x + int(width) + pad); ++px)
            image.at(px, py) = image.at(px, py) * 0.3f;

    float pen = float(x);
    for (unsigned char ch : text) {
        int advance, bearing;
        stbtt_GetCodepointHMetrics(&font.info, ch, &advance, &bearing);
        int x0, y0, x1, y1;
        stbtt_GetCodepointBitmapBox(&font.info, ch, scale, scale, &x0, &y0, &x1, &y1);
        int w = x1 - x0, h = y1 - y0;
        if (w > 0 && h > 0) {
            std::vector<unsigned char> bitmap(size_t(w) * size_t(h));
            stbtt_MakeCodepointBitmap(&font.info, bitmap.data(), w, h, w, scale, scale, ch);
            for (int by = 0; by < h; ++by)
                for (int bx = 0; bx < w; ++bx) {
                    int px = int(pen) + x0 + bx, py = baseline + y0 + by;
                    if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
                    float a = bitmap[size_t(by) * w + bx] / 255.0f;
                    image.at(px, py) = image.at(px, py) * (1.0f - a) + color * a;
                }
        }
        pen += advance * scale;
    }
}

}  // namespace senca
