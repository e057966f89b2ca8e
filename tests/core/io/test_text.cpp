// The text helpers of core/io/text.h: printf into a string of any length, comma lists, numbers with
// nothing left over.
#include "core/io/text.h"

#include <gtest/gtest.h>

#include <string>

namespace sg {
namespace {

TEST(Text, PrintfStringHasWhateverLengthItNeeds) {
  EXPECT_EQ(printf_string("%d × %.2f", 3, 0.125), "3 × 0.12");
  const std::string long_text(5000, 'x');
  EXPECT_EQ(printf_string("[%s]", long_text.c_str()), "[" + long_text + "]");
  EXPECT_EQ(printf_string("%s", ""), "");
}

TEST(Text, SplitListKeepsEmptyItemsEvenAfterATrailingSeparator) {
  EXPECT_EQ(split_list("a,b,,c"), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(split_list("a,"), (std::vector<std::string>{"a", ""}));
  EXPECT_EQ(split_list(","), (std::vector<std::string>{"", ""}));
  EXPECT_TRUE(split_list("").empty());
  EXPECT_EQ(split_list("1;2", ';'), (std::vector<std::string>{"1", "2"}));
}

TEST(Text, NumbersMustBeWholeAndFinite) {
  double v = 0;
  EXPECT_TRUE(finite_number("1e-3", v));
  EXPECT_DOUBLE_EQ(v, 1e-3);
  for (const char* bad : {"", "1x", "nan", "inf", "1e999", "0.5 "}) EXPECT_FALSE(finite_number(bad, v)) << bad;
  std::uint64_t n = 0;
  EXPECT_TRUE(whole_number("05", 3, n));
  EXPECT_EQ(n, 5u);
  for (const char* bad : {"", "-1", "1e3", "0x10", "1234"}) EXPECT_FALSE(whole_number(bad, 3, n)) << bad;
}

}  // namespace
}  // namespace sg
