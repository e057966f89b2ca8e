// What a snapshot carries besides the grains (SnapshotExtras): the free-fall flags and named field data,
// read back exactly, absent from files written without them, and refused where malformed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/io/atomic_file.h"
#include "core/io/vtu_writer.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

class VtuExtrasTest : public test::TempDirTest {};

ParticleState two_grains() {
  ParticleState s;
  s.resize(2);
  s.x = {0.01, -0.02}, s.z = {0.03, 0.04}, s.radius = {0.002, 0.0015}, s.id = {5, 9};
  return s;
}

SnapshotExtras some_extras() {
  SnapshotExtras e;
  e.free_fall = {0, 1};
  VtuFieldArray name;
  name.name = "SceneName", name.is_text = true, name.text = "hopper ε \"quoted\"";
  VtuFieldArray walls;
  walls.name = "Walls", walls.components = 3, walls.values = {1.0 / 3.0, -0.0, 1e-300, 4, 5, 6};
  e.field_data = {name, walls};
  return e;
}

TEST_F(VtuExtrasTest, FreeFallFlagsAndFieldDataRoundTrip) {
  const ParticleState s = two_grains();
  write_vtu(path("snap.vtu"), make_host_view(s), 0.25, some_extras());
  double time = 0;
  SnapshotExtras back;
  const ParticleState r = read_vtu(path("snap.vtu"), &time, &back);
  EXPECT_EQ(r.id, s.id);
  EXPECT_EQ(time, 0.25);
  EXPECT_EQ(back.free_fall, (std::vector<std::uint8_t>{0, 1}));
  ASSERT_EQ(back.field_data.size(), 2u);
  ASSERT_NE(back.field("SceneName"), nullptr);
  EXPECT_TRUE(back.field("SceneName")->is_text);
  EXPECT_EQ(back.field("SceneName")->text, "hopper ε \"quoted\"");
  const VtuFieldArray* walls = back.field("Walls");
  ASSERT_NE(walls, nullptr);
  EXPECT_EQ(walls->components, 3);
  ASSERT_EQ(walls->values.size(), 6u);
  EXPECT_EQ(walls->values[0], 1.0 / 3.0);
  EXPECT_TRUE(std::signbit(walls->values[1]));
  EXPECT_EQ(walls->values[2], 1e-300);
  EXPECT_EQ(back.field("Gravity"), nullptr);
  // ParaView sees them as ordinary arrays: the flag with the point data, the rest as field data.
  std::ifstream in(path("snap.vtu"), std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t field_end = file.find("</FieldData>"), point_end = file.find("</PointData>");
  EXPECT_LT(file.find("Name=\"Walls\" NumberOfComponents=\"3\" NumberOfTuples=\"2\""), field_end);
  EXPECT_LT(file.find("type=\"UInt8\" Name=\"SceneName\" NumberOfTuples=\"18\""), field_end);
  EXPECT_GT(file.find("type=\"UInt8\" Name=\"free_fall\""), field_end);
  EXPECT_LT(file.find("type=\"UInt8\" Name=\"free_fall\""), point_end);
}

TEST_F(VtuExtrasTest, AFileWithoutExtrasReadsBackWithNone) {
  const ParticleState s = two_grains();
  write_vtu(path("plain.vtu"), make_host_view(s), 0.0);
  SnapshotExtras back = some_extras();  // overwritten, not appended to
  EXPECT_EQ(read_vtu(path("plain.vtu"), nullptr, &back).size(), 2u);
  EXPECT_TRUE(back.free_fall.empty());
  EXPECT_TRUE(back.field_data.empty());
}

TEST_F(VtuExtrasTest, ExtrasThatDoNotFitAreRefusedBeforeAnythingIsWritten) {
  const ParticleState s = two_grains();
  SnapshotExtras flags = some_extras();
  flags.free_fall = {1};  // one flag for two grains
  SnapshotExtras twice = some_extras();
  twice.field_data.push_back(twice.field_data[1]);
  SnapshotExtras fixed_name = some_extras();
  fixed_name.field_data[1].name = "radius";
  SnapshotExtras ragged = some_extras();
  ragged.field_data[1].values.pop_back();
  for (const SnapshotExtras* e : {&flags, &twice, &fixed_name, &ragged}) {
    EXPECT_THROW(write_vtu(path("bad.vtu"), make_host_view(s), 0.0, *e), std::invalid_argument);
    EXPECT_FALSE(std::filesystem::exists(path("bad.vtu")));
  }
}

TEST_F(VtuExtrasTest, MalformedExtrasAreRefusedNamingTheFile) {
  const ParticleState s = two_grains();
  write_vtu(path("good.vtu"), make_host_view(s), 0.0, some_extras());
  std::ifstream in(path("good.vtu"), std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string tuples = good;  // more tuples than the block holds
  tuples.replace(tuples.find("NumberOfTuples=\"2\""), 18, "NumberOfTuples=\"3\"");
  std::string type = good;  // a field array of a type the reader does not know
  type.replace(type.find("type=\"Float64\" Name=\"Walls\""), 14, "type=\"Int16\"  ");
  std::string flag = good;  // the flag as Int32
  flag.replace(flag.find("type=\"UInt8\" Name=\"free_fall\""), 12, "type=\"Int32\"");
  for (const auto& [name, text] : {std::pair{"tuples.vtu", tuples}, {"type.vtu", type}, {"flag.vtu", flag}}) {
    write_file_atomically(path(name), text);
    SnapshotExtras e;
    try {
      read_vtu(path(name), nullptr, &e);
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::runtime_error& err) {
      EXPECT_NE(std::string(err.what()).find(path(name)), std::string::npos) << err.what();
    }
  }
}

}  // namespace
}  // namespace sg
