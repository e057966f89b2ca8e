// The colour maps against matplotlib's published tables (entries 0, 64, 128, 191, 255 of 256, at
// t = i / 255), the auto range and the colour-bar ticks.
#include <gtest/gtest.h>

#include <cmath>

#include "render/colour_map.h"

namespace sg::render {
namespace {

void expect_colour(ColourMap m, int entry, float r, float g, float b) {
  const Rgb c = sample_colour_map(m, entry / 255.0);
  EXPECT_NEAR(c.r, r, 1e-3) << colour_map_name(m) << "[" << entry << "]";
  EXPECT_NEAR(c.g, g, 1e-3) << colour_map_name(m) << "[" << entry << "]";
  EXPECT_NEAR(c.b, b, 1e-3) << colour_map_name(m) << "[" << entry << "]";
}

TEST(ColourMap, ViridisMatchesThePublishedTable) {
  expect_colour(ColourMap::Viridis, 0, 0.267004f, 0.004874f, 0.329415f);
  expect_colour(ColourMap::Viridis, 64, 0.229739f, 0.322361f, 0.545706f);
  expect_colour(ColourMap::Viridis, 128, 0.127568f, 0.566949f, 0.550556f);
  expect_colour(ColourMap::Viridis, 191, 0.360741f, 0.785964f, 0.387814f);
  expect_colour(ColourMap::Viridis, 255, 0.993248f, 0.906157f, 0.143936f);
}

TEST(ColourMap, TurboMatchesThePublishedTable) {
  expect_colour(ColourMap::Turbo, 0, 0.18995f, 0.07176f, 0.23217f);
  expect_colour(ColourMap::Turbo, 64, 0.15844f, 0.73551f, 0.92305f);
  expect_colour(ColourMap::Turbo, 128, 0.64362f, 0.98999f, 0.23356f);
  expect_colour(ColourMap::Turbo, 191, 0.9859f, 0.50479f, 0.13367f);
  expect_colour(ColourMap::Turbo, 255, 0.4796f, 0.01583f, 0.01055f);
}

TEST(ColourMap, ClampsOutsideTheRangeAndNaN) {
  const Rgb lo = sample_colour_map(ColourMap::Viridis, 0), hi = sample_colour_map(ColourMap::Viridis, 1);
  EXPECT_EQ(sample_colour_map(ColourMap::Viridis, -3).r, lo.r);
  EXPECT_EQ(sample_colour_map(ColourMap::Viridis, 7).g, hi.g);
  EXPECT_EQ(sample_colour_map(ColourMap::Viridis, std::nan("")).b, lo.b);
}

TEST(ColourMap, ParseNamesTheFlagAndTheChoices) {
  EXPECT_EQ(parse_colour_map("turbo", "--colour-map"), ColourMap::Turbo);
  try {
    parse_colour_map("jet", "--colour-map");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--colour-map = \"jet\": unknown colour map; one of viridis, turbo");
  }
}

TEST(ColourMap, LookupTextureEndsAreTheMapEnds) {
  const auto lut = colour_map_rgba8(ColourMap::Turbo, 256);
  ASSERT_EQ(lut.size(), 1024u);
  EXPECT_EQ(lut[0], 48);    // round(0.18995 × 255)
  EXPECT_EQ(lut[1020], 122);  // round(0.4796 × 255)
  EXPECT_EQ(lut[3], 255);
}

TEST(ColourRange, AutoRangeIsANiceBoundAboveTheMaximum) {
  EXPECT_DOUBLE_EQ(auto_range(0.83).max, 1.0);
  EXPECT_DOUBLE_EQ(auto_range(1.7).max, 2.0);
  EXPECT_DOUBLE_EQ(auto_range(2.1).max, 2.5);
  EXPECT_DOUBLE_EQ(auto_range(0.031).max, 0.05);
  EXPECT_DOUBLE_EQ(auto_range(2.0).max, 2.0);
  EXPECT_DOUBLE_EQ(auto_range(0).max, 1.0);
  EXPECT_DOUBLE_EQ(auto_range(0).min, 0.0);
}

TEST(ColourRange, TicksAndLabels) {
  const std::vector<double> t = colour_bar_ticks({0, 2}, 5);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t[1], 0.5);
  EXPECT_DOUBLE_EQ(t[4], 2.0);
  EXPECT_EQ(tick_label(0.5, 0.5), "0.5");
  EXPECT_EQ(tick_label(0.25, 0.25), "0.25");
  EXPECT_EQ(tick_label(2, 1), "2");
  EXPECT_EQ(tick_label(-1e-17, 0.5), "0.0");
  const std::vector<double> odd = colour_bar_ticks({0.1, 0.9}, 5);
  EXPECT_DOUBLE_EQ(odd.front(), 0.2);
  EXPECT_DOUBLE_EQ(odd.back(), 0.8);
}

}  // namespace
}  // namespace sg::render
