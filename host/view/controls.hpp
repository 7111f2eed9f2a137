// What the viewer's user controls (the isovalue, the time, the camera, the bands) and the input
// that changes it: keys, mouse drags and wheel, and the script (`--script`), which goes through
// the same handlers so that tests drive the viewer as a user does.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <isohull/render/render.hpp>

namespace isohull::view {

struct Controls {
    double iso = 0, iso_lo = 0, iso_hi = 1;  // the isovalue and its slider's range
    bool has_time = false;                    // a 4D field: t on its last axis, from t_first to t_last
    double t = 0, t_first = 0, t_last = 0, t_step = 0;
    bool playing = false;
    std::vector<double> levels;  // an interval volume's (non-empty: volume mode)
    std::vector<char> band_visible;
    double density = 4;
    Camera camera, home;        // home: R puts the camera back
    glm::vec2 pan{0};           // view_of's
    bool overlay = true;        // the control panel (never in screenshots)
    bool screenshot = false;    // key S: a numbered screenshot from the next frame
    bool close = false;
};

enum class Key { iso_up, iso_down, iso_up_more, iso_down_more, t_forward, t_back, play, screenshot, reset, overlay, quit };

void press(Controls& c, Key key);
void orbit(Controls& c, double dx, double dy);                  // a left drag, in pixels
void pan(Controls& c, double dx, double dy, uint32_t height);   // a right or middle drag
void zoom(Controls& c, double wheel);                           // wheel steps, up: closer
void advance(Controls& c, double seconds);                      // playing: t moves on, wrapping
void set_time(Controls& c, double t);                           // clamped to the axis

// A script: one command a frame (after a frame drawn since the last), ';' or newlines
// between commands:
//   iso V | t T | key NAME | drag DX DY | pan DX DY | scroll STEPS | resize WxH | frames N |
//   screenshot FILE | capture FILE | print | close
// NAME: up, down, pageup, pagedown, right, left, space, s, r, h, q. `screenshot` writes the
// next frame without the panel (capture: with it, as the window shows it) and prints a JSON
// line; `print` prints the state as JSON.
struct Command {
    std::string verb;
    std::vector<std::string> args;
    double number(size_t i) const;
};
// Throws std::invalid_argument "--script: ..." naming the bad command.
std::vector<Command> parse_script(const std::string& text);
Key key_named(const std::string& name);  // throws std::invalid_argument

}  // namespace isohull::view
