// reference.json of `sandglass accuracy`: what is written is what is read back (NaN as null included),
// and a reference of another configuration, or a file that is not one, is refused with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/sim/hopper_reference.h"
#include "support/cli.h"

namespace sg {
namespace {

HopperReferenceKey key() {
  HopperReferenceKey k;
  k.scene = "hopper_default";
  k.scene_hash = text_hash("[scene]\nname = \"hopper_default\"\n");
  k.grains = 3000;
  k.end_time = 2.5;
  k.settle_time = 0.5;
  k.seed = 2014;
  return k;
}

HopperAccuracyRun reference_run(int seeds) {
  HopperAccuracyRun r;
  r.backend = "cuda-double";
  r.made_by = "0.1.0 (0123456789ab)";
  r.dt_over_rayleigh = 0.02, r.skin = 0.3, r.seeds = seeds;
  r.wall_seconds = 101.683, r.cpu_seconds = 101.764, r.particle_steps_per_second = 4.76457e7, r.steps = 1614910;
  r.flow_rate.valid = true;
  r.flow_rate.rate = 0.09947226857123, r.flow_rate.uncertainty = 0.0011876;
  r.flow_rate.note = "uncertainty: standard error of 8 block slopes";
  r.arch_height = 0.01303960074;
  if (seeds > 1) r.flow_rate_scatter = 0.0021, r.arch_height_scatter = 0.00041;
  return r;
}

std::string written(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "sandglass_" + name + ".json";
  std::ofstream(path) << text;
  return path;
}

TEST(HopperReference, WhatIsWrittenIsReadBack) {
  for (int seeds : {1, 3}) {
    const HopperAccuracyRun r = reference_run(seeds);
    const HopperAccuracyRun back =
        read_hopper_reference(written("ref" + std::to_string(seeds), hopper_reference_json(r, key())), key());
    EXPECT_EQ(back.backend, r.backend);
    EXPECT_EQ(back.made_by, r.made_by) << "the build that made it, not the one that read it";
    EXPECT_EQ(back.dt_over_rayleigh, r.dt_over_rayleigh);
    EXPECT_EQ(back.skin, r.skin);
    EXPECT_EQ(back.seeds, seeds);
    EXPECT_EQ(back.steps, r.steps);
    EXPECT_EQ(back.wall_seconds, r.wall_seconds);
    EXPECT_TRUE(back.flow_rate.valid);
    EXPECT_EQ(back.flow_rate.rate, r.flow_rate.rate);  // the digits round-trip exactly
    EXPECT_EQ(back.flow_rate.uncertainty, r.flow_rate.uncertainty);
    EXPECT_EQ(back.flow_rate.note, r.flow_rate.note);
    EXPECT_EQ(back.arch_height, r.arch_height);
    if (seeds == 1) {
      EXPECT_TRUE(std::isnan(back.flow_rate_scatter));
      EXPECT_TRUE(std::isnan(back.arch_height_scatter));
    } else {
      EXPECT_EQ(back.flow_rate_scatter, 0.0021);
      EXPECT_EQ(back.arch_height_scatter, 0.00041);
    }
  }
}

// Files of the fourth session carry no version: read, with the maker unknown.
TEST(HopperReference, AFileWithoutAVersionIsReadAsMadeByAnUnknownBuild) {
  std::string text = hopper_reference_json(reference_run(1), key());
  const std::string field = "  \"sandglass_version\": \"0.1.0 (0123456789ab)\",\n";
  const auto at = text.find(field);
  ASSERT_NE(at, std::string::npos) << text;
  text.erase(at, field.size());
  EXPECT_EQ(read_hopper_reference(written("ref_no_version", text), key()).made_by, "unknown");
}

TEST(HopperReference, AnotherConfigurationIsRefusedNamingTheKey) {
  const std::string path = written("ref_key", hopper_reference_json(reference_run(1), key()));
  struct Case {
    void (*change)(HopperReferenceKey&);
    std::string says;
  };
  const Case cases[] = {
      {[](HopperReferenceKey& k) { k.grains = 2000; }, "key.grains is 3000, this sweep has 2000"},
      {[](HopperReferenceKey& k) { k.end_time = 1.5; }, "key.end_time_s is 2.5, this sweep has 1.5"},
      {[](HopperReferenceKey& k) { k.settle_time = 0.4; }, "key.settle_time_s is 0.5, this sweep has 0.4"},
      {[](HopperReferenceKey& k) { k.seed = 7; }, "key.seed is 2014, this sweep has 7"},
      {[](HopperReferenceKey& k) { k.scene = "silo"; }, "key.scene is hopper_default, this sweep has silo"},
      {[](HopperReferenceKey& k) { k.scene_hash = text_hash("edited"); }, "(--scene (the file was edited))"}};
  for (const Case& c : cases) {
    HopperReferenceKey k = key();
    c.change(k);
    try {
      read_hopper_reference(path, k);
      ADD_FAILURE() << "accepted a reference of another configuration: " << c.says;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("--reference-from " + path + ": "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
}

TEST(HopperReference, AFileThatIsNotAReferenceIsRefused) {
  auto message = [](const std::string& path) {
    try {
      read_hopper_reference(path, key());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("/no/such/reference.json").find("/no/such/reference.json: cannot be read"), std::string::npos);
  EXPECT_NE(message(written("ref_summary", "{\"scene\": \"hopper_default\"}")).find("not a reference.json written by"),
            std::string::npos);
  EXPECT_NE(message(written("ref_broken", "{ not json")).find("not a reference.json"), std::string::npos);
  // The right header, a field missing: the JSON library's reason, after the file's name.
  std::string text = hopper_reference_json(reference_run(1), key());
  text.replace(text.find("\"skin_d\""), 8, "\"skin_x\"");
  const std::string m = message(written("ref_missing", text));
  EXPECT_NE(m.find("ref_missing.json: "), std::string::npos) << m;
  EXPECT_NE(m.find("skin_d"), std::string::npos) << m;
}

// A corrupt or hand-edited value must not pass as a reference: each is refused, naming the field.
TEST(HopperReference, EveryFieldIsCheckedAndNamed) {
  const std::string good = hopper_reference_json(reference_run(3), key());
  struct Case {
    std::string from, to, says;
  };
  const Case cases[] = {
      {"\"uncertainty_kg_per_s\": 0.0011876", "\"uncertainty_kg_per_s\": -0.0011876",
       "flow_rate.uncertainty_kg_per_s is -0.0011876; it must be ≥ 0 kg/s"},
      {"\"kg_per_s\": 0.09947226857123", "\"kg_per_s\": -0.09947226857123", "flow_rate.kg_per_s is -0.0994"},
      {"\"seeds\": 3", "\"seeds\": 0", "seeds is 0; it must be a whole number ≥ 1"},
      {"\"seeds\": 3", "\"seeds\": 2.5", "seeds is 2.5; it must be a whole number ≥ 1"},
      {"\"skin_d\": 0.3", "\"skin_d\": \"0.3\"", "skin_d is 0.3; a number > 0 is required"},
      {"\"scatter_m\": 0.00041", "\"scatter_m\": -1", "arch_height.scatter_m is -1"},
      {"\"valid\": true", "\"valid\": \"yes\"", "flow_rate.valid is yes; true or false is required"},
      {"\"seeds\": 3,", "\"seeds\": 3,\n  \"seeds\": 30,", "the key \"seeds\" occurs twice in one object"},
  };
  for (const Case& c : cases) {
    std::string text = good;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from << "\n" << text;
    text.replace(at, c.from.size(), c.to);
    try {
      read_hopper_reference(written("ref_corrupt", text), key());
      ADD_FAILURE() << "accepted " << c.to;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("ref_corrupt.json: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.to << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace sg
