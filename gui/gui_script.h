// The scripted sequence of `sandglass gui --script "…"`: what a user does with the mouse and the
// panels, written as commands separated by ';' or new lines ('#' starts a comment). The window runs
// them one after the other, each once the previous one is done (a `play` waits for its steps), and
// stays open after the last unless it is `quit`. No OpenGL here.
//
//   open | close                    outlet
//   play N                          advance N steps, then pause (play alone: run until paused)
//   pause | step | reset | restart  restart: the scene with the scene panel's edits
//   speed N                         steps per frame
//   recycling on|off
//   toggle OVERLAY | set OVERLAY on|off   OVERLAY: free-fall, arch, heat-map, colour-bar
//   edit KEY VALUE                  the scene panel: outlet_width, friction, restitution,
//                                   dt_fraction, grain_count
//   click X Y                       a left click at window pixel (x right, y down)
//   click-grain ID                  a left click on the centre of grain ID as drawn
//   zoom F | pan DX DY | orbit DAZIMUTH DELEVATION | camera-reset
//   frames N                        draw N frames
//   screenshot FILE.png             the whole window
//   movie FILE.mp4 | movie stop     start / stop recording the view
//   quit
#pragma once

#include <string>
#include <vector>

namespace sg::gui {

struct ScriptCommand {
  std::string verb;               // as listed above
  std::vector<std::string> words; // the arguments as written
  std::vector<double> numbers;    // the numeric arguments, parsed
  std::string text() const;       // "verb arg …", for messages
};

// Parses a script; throws std::invalid_argument naming the command's position, what was written and
// what is allowed.
std::vector<ScriptCommand> parse_script(const std::string& text);

}  // namespace sg::gui
