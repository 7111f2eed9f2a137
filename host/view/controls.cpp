#include "controls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

namespace isohull::view {

void set_time(Controls& c, double t) { c.t = std::clamp(t, c.t_first, c.t_last); }

void press(Controls& c, Key key) {
    // An isovalue step is 1/200 of the field's range (x10 with Page Up / Down).
    const double step = (c.iso_hi - c.iso_lo) / 200;
    switch (key) {
        case Key::iso_up: c.iso = std::min(c.iso + step, c.iso_hi); break;
        case Key::iso_down: c.iso = std::max(c.iso - step, c.iso_lo); break;
        case Key::iso_up_more: c.iso = std::min(c.iso + 10 * step, c.iso_hi); break;
        case Key::iso_down_more: c.iso = std::max(c.iso - 10 * step, c.iso_lo); break;
        case Key::t_forward: set_time(c, c.t + c.t_step); break;
        case Key::t_back: set_time(c, c.t - c.t_step); break;
        case Key::play: c.playing = c.has_time && !c.playing; break;
        case Key::screenshot: c.screenshot = true; break;
        case Key::reset: c.camera = c.home, c.pan = glm::vec2(0); break;
        case Key::overlay: c.overlay = !c.overlay; break;
        case Key::quit: c.close = true; break;
    }
}

void orbit(Controls& c, double dx, double dy) {
    c.camera.azimuth = std::fmod(c.camera.azimuth - 0.3 * dx, 360.0);
    c.camera.elevation = std::clamp(c.camera.elevation + 0.3 * dy, -89.0, 89.0);
}

void pan(Controls& c, double dx, double dy, uint32_t height) {
    // The centre follows the cursor: a drag across the window moves it about the view's width at
    // the centre's distance.
    const double per_pixel = 2 * c.camera.distance * std::tan(c.camera.fov * M_PI / 360) / std::max<uint32_t>(height, 1);
    c.pan += glm::vec2(static_cast<float>(-dx * per_pixel), static_cast<float>(dy * per_pixel));
}

void zoom(Controls& c, double wheel) { c.camera.distance = std::clamp(c.camera.distance * std::pow(0.9, wheel), 1.05, 100.0); }

void advance(Controls& c, double seconds) {
    if (!c.playing || !c.has_time || c.t_last <= c.t_first) return;
    // The whole axis in ten seconds, then from the start again.
    const double span = c.t_last - c.t_first;
    c.t = c.t_first + std::fmod(c.t - c.t_first + span * seconds / 10, span);
}

double Command::number(size_t i) const {
    char* end = nullptr;
    const double v = i < args.size() ? std::strtod(args[i].c_str(), &end) : NAN;
    if (i >= args.size() || end == args[i].c_str() || *end || !std::isfinite(v)) throw std::invalid_argument("--script: '" + verb + "' needs a number, not '" + (i < args.size() ? args[i] : "") + "'");
    return v;
}

Key key_named(const std::string& name) {
    static const std::map<std::string, Key> keys = {{"up", Key::iso_up},     {"down", Key::iso_down},       {"pageup", Key::iso_up_more}, {"pagedown", Key::iso_down_more},
                                                    {"right", Key::t_forward}, {"left", Key::t_back},       {"space", Key::play},         {"s", Key::screenshot},
                                                    {"r", Key::reset},       {"h", Key::overlay},           {"q", Key::quit}};
    const auto k = keys.find(name);
    if (k == keys.end()) throw std::invalid_argument("--script: no key '" + name + "' (up, down, pageup, pagedown, right, left, space, s, r, h, q)");
    return k->second;
}

std::vector<Command> parse_script(const std::string& text) {
    static const std::map<std::string, size_t> arity = {{"iso", 1},  {"t", 1},      {"key", 1},        {"drag", 2}, {"pan", 2},   {"scroll", 1},
                                                        {"resize", 1}, {"frames", 1}, {"screenshot", 1}, {"capture", 1}, {"print", 0}, {"close", 0}};
    std::vector<Command> commands;
    std::string line;
    std::string normalised = text;
    std::replace(normalised.begin(), normalised.end(), '\n', ';');
    std::istringstream all(normalised);
    while (std::getline(all, line, ';')) {
        std::istringstream words(line);
        Command c;
        if (!(words >> c.verb)) continue;
        for (std::string w; words >> w;) c.args.push_back(w);
        const auto a = arity.find(c.verb);
        if (a == arity.end()) throw std::invalid_argument("--script: no command '" + c.verb + "' (iso, t, key, drag, pan, scroll, resize, frames, screenshot, capture, print, close)");
        if (c.args.size() != a->second) throw std::invalid_argument("--script: '" + line + "': '" + c.verb + "' takes " + std::to_string(a->second) + " argument(s)");
        if (c.verb == "key") key_named(c.args[0]);
        if (c.verb == "iso" || c.verb == "t" || c.verb == "scroll" || c.verb == "frames") c.number(0);
        if (c.verb == "drag" || c.verb == "pan") c.number(0), c.number(1);
        commands.push_back(std::move(c));
    }
    return commands;
}

}  // namespace isohull::view
