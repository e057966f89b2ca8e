// JSON text of paths and names (core/io/json_text.h): a path that is not UTF-8 goes into JSON as valid
// UTF-8 (U+FFFD for each stray byte) with its exact bytes beside it, percent-encoded; nothing throws.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/io/json_text.h"

namespace sg {
namespace {

TEST(JsonText, TellsUtf8FromOtherBytes) {
  EXPECT_TRUE(is_utf8("scene.toml"));
  EXPECT_TRUE(is_utf8("sc\xc3\xa9ne.toml"));  // é in UTF-8
  EXPECT_TRUE(is_utf8("\xf0\x9f\x8c\x8a"));   // U+1F30A
  EXPECT_FALSE(is_utf8("sc\xe9ne.toml"));     // é in Latin-1
  EXPECT_FALSE(is_utf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(is_utf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(is_utf8("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(is_utf8("\xe2\x82"));          // cut short
  EXPECT_EQ(utf8_or_replaced("sc\xe9ne"), "sc\xef\xbf\xbdne");
  EXPECT_EQ(utf8_or_replaced("sc\xc3\xa9ne"), "sc\xc3\xa9ne");
  EXPECT_EQ(percent_encoded("a b%/sc\xe9ne.toml"), "a%20b%25/sc%E9ne.toml");
}

TEST(JsonText, APathThatIsNotUtf8IsWrittenWithItsBytes) {
  nlohmann::ordered_json j;
  put_path(j, "scene_file", "/data/sc\xe9ne.toml");
  put_path(j, "other", "/data/scene.toml");
  j["name"] = std::string("caf\xe9");  // any string: replaced on output, never a type_error
  std::string text;
  ASSERT_NO_THROW(text = json_file_text(j));
  const nlohmann::json back = nlohmann::json::parse(text);
  EXPECT_EQ(back["scene_file"], "/data/sc\xef\xbf\xbdne.toml");
  EXPECT_EQ(back["scene_file_bytes"], "/data/sc%E9ne.toml");
  EXPECT_EQ(back["other"], "/data/scene.toml");
  EXPECT_FALSE(back.contains("other_bytes"));
  EXPECT_EQ(back["name"], "caf\xef\xbf\xbd");
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace sg
