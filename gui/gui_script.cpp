#include "gui/gui_script.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace sg::gui {

namespace {

// What each verb takes: 'n' a number, 'w' a word, '?' an optional number.
struct VerbShape {
  const char* verb;
  const char* args;
  const char* usage;
};
constexpr VerbShape kVerbs[] = {
    {"open", "", "open"},
    {"close", "", "close"},
    {"play", "?", "play [N]"},
    {"pause", "", "pause"},
    {"step", "", "step"},
    {"reset", "", "reset"},
    {"restart", "", "restart"},
    {"speed", "n", "speed N"},
    {"recycling", "w", "recycling on|off"},
    {"toggle", "w", "toggle free-fall|arch|heat-map|colour-bar"},
    {"set", "ww", "set free-fall|arch|heat-map|colour-bar on|off"},
    {"edit", "wn", "edit outlet_width|friction|restitution|dt_fraction|grain_count VALUE"},
    {"click", "nn", "click X Y"},
    {"click-grain", "n", "click-grain ID"},
    {"zoom", "n", "zoom F"},
    {"pan", "nn", "pan DX DY"},
    {"orbit", "nn", "orbit DAZIMUTH DELEVATION"},
    {"camera-reset", "", "camera-reset"},
    {"frames", "n", "frames N"},
    {"screenshot", "w", "screenshot FILE.png"},
    {"movie", "w", "movie FILE.mp4 | movie stop"},
    {"quit", "", "quit"},
};

const char* const kOverlays[] = {"free-fall", "arch", "heat-map", "colour-bar"};
const char* const kEditKeys[] = {"outlet_width", "friction", "restitution", "dt_fraction", "grain_count"};

template <std::size_t N>
bool one_of(const std::string& w, const char* const (&list)[N]) {
  for (const char* s : list)
    if (w == s) return true;
  return false;
}

}  // namespace

std::string ScriptCommand::text() const {
  std::string s = verb;
  for (const auto& w : words) s += " " + w;
  return s;
}

std::vector<ScriptCommand> parse_script(const std::string& text) {
  // Split into commands at ';' and new lines, dropping comments.
  std::vector<std::string> pieces;
  std::string current;
  bool comment = false;
  for (char c : text + "\n") {
    if (c == '\n' || c == ';') {
      pieces.push_back(current), current.clear();
      if (c == '\n') comment = false;
    } else if (c == '#') {
      comment = true;
    } else if (!comment) {
      current += c;
    }
  }

  std::vector<ScriptCommand> out;
  for (const std::string& piece : pieces) {
    std::istringstream words(piece);
    ScriptCommand cmd;
    if (!(words >> cmd.verb)) continue;
    for (std::string w; words >> w;) cmd.words.push_back(w);
    const std::string where = "--script command " + std::to_string(out.size() + 1) + " \"" + cmd.text() + "\": ";
    const VerbShape* shape = nullptr;
    for (const VerbShape& v : kVerbs)
      if (cmd.verb == v.verb) shape = &v;
    if (!shape) {
      std::string verbs;
      for (const VerbShape& v : kVerbs) verbs += std::string(verbs.empty() ? "" : ", ") + v.verb;
      throw std::invalid_argument(where + "unknown command; one of " + verbs);
    }
    const std::string args = shape->args;
    const std::size_t required = args.find('?') == std::string::npos ? args.size() : args.find('?');
    if (cmd.words.size() < required || cmd.words.size() > args.size())
      throw std::invalid_argument(where + "expected " + shape->usage);
    for (std::size_t k = 0; k < cmd.words.size(); ++k) {
      if (args[k] == 'w') continue;
      char* end = nullptr;
      const double x = std::strtod(cmd.words[k].c_str(), &end);
      if (end == cmd.words[k].c_str() || *end != '\0')
        throw std::invalid_argument(where + "\"" + cmd.words[k] + "\" is not a number; expected " + shape->usage);
      if (!std::isfinite(x))
        throw std::invalid_argument(where + "\"" + cmd.words[k] + "\" is not a finite number; expected " +
                                    shape->usage);
      cmd.numbers.push_back(x);
    }
    // The words that must be one of a list.
    const auto check = [&](bool ok) {
      if (!ok) throw std::invalid_argument(where + "expected " + shape->usage);
    };
    if (cmd.verb == "recycling") check(cmd.words[0] == "on" || cmd.words[0] == "off");
    if (cmd.verb == "toggle") check(one_of(cmd.words[0], kOverlays));
    if (cmd.verb == "set") check(one_of(cmd.words[0], kOverlays) && (cmd.words[1] == "on" || cmd.words[1] == "off"));
    if (cmd.verb == "edit") check(one_of(cmd.words[0], kEditKeys));
    if (cmd.verb == "play" && !cmd.numbers.empty())
      check(cmd.numbers[0] >= 1 && cmd.numbers[0] == double((long long)cmd.numbers[0]));
    if (cmd.verb == "speed" || cmd.verb == "frames")
      check(cmd.numbers[0] >= 1 && cmd.numbers[0] == double((long long)cmd.numbers[0]));
    // A zoom is a factor on the view: beyond 1e-6 … 1e6 the camera leaves the scene's scale altogether.
    if (cmd.verb == "zoom" && !(cmd.numbers[0] >= 1e-6 && cmd.numbers[0] <= 1e6))
      throw std::invalid_argument(where + "the factor must be in [1e-6, 1e6]; expected " + shape->usage);
    out.push_back(std::move(cmd));
  }
  return out;
}

}  // namespace sg::gui
