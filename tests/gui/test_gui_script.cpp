#include <gtest/gtest.h>

#include "gui/gui_script.h"

namespace sg::gui {

namespace {
std::string script_error_of(const std::string& text) {
  try {
    parse_script(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(GuiScript, SplitsAtSemicolonsAndLinesAndDropsComments) {
  const auto s = parse_script("open; play 200 # settle\n\ntoggle free-fall ;click 640 400;screenshot out.png\nquit");
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0].verb, "open");
  EXPECT_EQ(s[1].verb, "play");
  EXPECT_EQ(s[1].numbers, std::vector<double>{200});
  EXPECT_EQ(s[2].words, std::vector<std::string>{"free-fall"});
  EXPECT_EQ(s[3].numbers, (std::vector<double>{640, 400}));
  EXPECT_EQ(s[4].words, std::vector<std::string>{"out.png"});
  EXPECT_EQ(s[5].text(), "quit");
  EXPECT_TRUE(parse_script("").empty());
  EXPECT_EQ(parse_script("play").at(0).numbers.size(), 0u);
  EXPECT_EQ(parse_script("edit outlet_width 0.03").at(0).numbers, std::vector<double>{0.03});
}

TEST(GuiScript, MistakesNameTheCommandAndWhatIsAllowed) {
  EXPECT_NE(
      script_error_of("open; jump 3").find("--script command 2 \"jump 3\": unknown command; one of open, close, play"),
      std::string::npos)
      << script_error_of("open; jump 3");
  EXPECT_NE(script_error_of("click 10").find("--script command 1 \"click 10\": expected click X Y"), std::string::npos);
  EXPECT_NE(script_error_of("play two").find("\"two\" is not a number; expected play [N]"), std::string::npos);
  EXPECT_NE(script_error_of("play 2.5").find("expected play [N]"), std::string::npos);
  EXPECT_NE(script_error_of("toggle sparkles").find("expected toggle free-fall|arch|heat-map|colour-bar"),
            std::string::npos);
  EXPECT_NE(script_error_of("set arch maybe").find("expected set free-fall|arch|heat-map|colour-bar on|off"),
            std::string::npos);
  EXPECT_NE(script_error_of("recycling yes").find("expected recycling on|off"), std::string::npos);
  EXPECT_NE(script_error_of("edit gravity 3").find("expected edit outlet_width|friction"), std::string::npos);
  EXPECT_NE(script_error_of("quit now").find("expected quit"), std::string::npos);
  EXPECT_NE(script_error_of("zoom 0").find("expected zoom F"), std::string::npos);
  EXPECT_NE(script_error_of("zoom 1e308").find("the factor must be in [1e-6, 1e6]"), std::string::npos);
  EXPECT_NE(script_error_of("orbit nan nan").find("\"nan\" is not a finite number; expected orbit"), std::string::npos);
  EXPECT_NE(script_error_of("pan inf 0").find("\"inf\" is not a finite number"), std::string::npos);
}

}  // namespace sg::gui
