// Resolve: per pixel of a shaded tile, fog on each visible sample, the mean of the pixel's
// samples (the background, or the sky of an [environment] along each sample's camera ray,
// where no triangle covers one) into the image, and with passes the mean of the lighting terms.
#pragma once

#include "raster/frame.h"
#include "raster/rasterizer.h"

namespace senca::raster {

void resolve_tile(const Frame& frame, const TileRect& rect, const TileBuffers& buffer, RenderOutput& output);

}  // namespace senca::raster
