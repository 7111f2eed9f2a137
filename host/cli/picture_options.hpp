// The options `render` and `view` share: the image's size, the camera, the axes' scale.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include <isohull/render/render.hpp>

namespace isohull::cli {

std::pair<uint32_t, uint32_t> parse_size(const std::string& s);  // --size WxH, each 16 to 8192
Camera parse_camera(const std::string& s);                         // --camera AZIMUTH,ELEVATION,DISTANCE
std::array<float, 3> parse_scale(const std::string& s);            // --scale SX,SY,SZ; empty: 1,1,1

}  // namespace isohull::cli
