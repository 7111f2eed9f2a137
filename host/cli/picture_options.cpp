#include "picture_options.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "parse.hpp"

namespace isohull::cli {

std::pair<uint32_t, uint32_t> parse_size(const std::string& s) {
    const size_t x = s.find('x');
    auto side = [&](const std::string& part) {
        const double v = parse_number(part, "--size");
        if (!(v >= 16 && v <= 8192 && v == static_cast<double>(static_cast<int64_t>(v))))
            throw std::invalid_argument("--size " + s + ": give WxH, each a whole number of pixels from 16 to 8192");
        return static_cast<uint32_t>(v);
    };
    if (x == std::string::npos) throw std::invalid_argument("--size " + s + ": give WxH, for example 800x600");
    return {side(s.substr(0, x)), side(s.substr(x + 1))};
}

Camera parse_camera(const std::string& s) {
    std::vector<double> v;
    size_t at = 0;
    for (size_t comma; (comma = s.find(',', at)) != std::string::npos; at = comma + 1) v.push_back(parse_number(s.substr(at, comma - at), "--camera"));
    v.push_back(parse_number(s.substr(at), "--camera"));
    if (v.size() != 3) throw std::invalid_argument("--camera " + s + ": give AZIMUTH,ELEVATION,DISTANCE (degrees, degrees, bounding radii)");
    if (!(v[2] > 1)) throw std::invalid_argument("--camera " + s + ": the distance is in radii of the surface's bounding sphere, more than 1");
    return {.azimuth = v[0], .elevation = v[1], .distance = v[2]};
}

// --scale SX,SY,SZ: each axis's coordinates multiplied (depth in metres beside degrees).
std::array<float, 3> parse_scale(const std::string& s) {
    std::array<float, 3> k{1, 1, 1};
    if (s.empty()) return k;
    size_t at = 0;
    for (int a = 0; a < 3; ++a) {
        const size_t comma = a < 2 ? s.find(',', at) : s.size();
        if (comma == std::string::npos) throw std::invalid_argument("--scale " + s + ": give SX,SY,SZ");
        const double v = parse_number(s.substr(at, comma - at), "--scale");
        if (!(v != 0 && std::isfinite(v))) throw std::invalid_argument("--scale " + s + ": each factor finite and not 0");
        k[static_cast<size_t>(a)] = static_cast<float>(v);
        at = comma + 1;
    }
    if (at <= s.size()) throw std::invalid_argument("--scale " + s + ": give SX,SY,SZ");
    return k;
}
}  // namespace isohull::cli
