#include "core/image.h"

namespace senca {

uint8_t encode_8bit(float linear, OutputEncoding encoding) {
    float v = encoding == OutputEncoding::Srgb ? linear_to_srgb(linear) : clamp01(linear);
    return static_cast<uint8_t>(double(v) * 255.0 + 0.5);  // in double: exact round(255 v)
}

}  // namespace senca
