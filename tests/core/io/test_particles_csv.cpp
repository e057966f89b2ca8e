#include "core/io/particles_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/temp_dir_test.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

class ParticlesCsvTest : public test::TempDirTest {
 protected:
  // The file's lines, without their '\n'.
  static std::vector<std::string> lines(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  return fields;
}

// Bits of a double: equality that tells −0 from 0 and catches a last-digit loss.
std::uint64_t bits(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

// Four grains stored out of id order, with values whose 15- or 16-digit forms do not round-trip.
ParticleState unsorted_grains() {
  ParticleState s;
  s.resize(4);
  s.id = {30, 4, 1000000, 0};
  const double third = 1.0 / 3.0;
  s.x = {0.1, third, -2.0 / 3.0, std::nextafter(1.0, 2.0)};
  s.y = {1e-300, 4.9e-324, -0.0, 1.7976931348623157e308};
  s.z = {-9.81, 2.5e17, 1e21, 123456789.123456789};
  s.vx = {0.2, 0.3, 0.7, 0.9};
  s.vy = {-1e-17, 3.0, 4.0, 5.0};
  s.vz = {std::sqrt(2.0), std::acos(-1.0), std::exp(1.0), std::log(10.0)};
  s.wx = {10.0, 20.0, 30.0, 40.0 + third};
  s.wy = {-0.5, 0.5, -0.25, 0.25};
  s.wz = {1e-9, 2e-9, 3e-9, 4e-9};
  s.radius = {0.001, 0.0011, 0.0012, 0.0013 + 1e-19};
  return s;
}

TEST_F(ParticlesCsvTest, HeaderIsExact) {
  const ParticleState s = unsorted_grains();
  write_particles_csv(path("p.csv"), make_host_view(s));
  const std::vector<std::string> l = lines(path("p.csv"));
  ASSERT_FALSE(l.empty());
  EXPECT_EQ(l[0], "id,x,y,z,vx,vy,vz,wx,wy,wz,radius");
}

TEST_F(ParticlesCsvTest, RowsAreSortedByIdAndRoundTripBitExact) {
  const ParticleState s = unsorted_grains();
  write_particles_csv(path("p.csv"), make_host_view(s));
  const std::vector<std::string> l = lines(path("p.csv"));
  ASSERT_EQ(l.size(), 5u);

  // Rows by id 0, 4, 30, 1000000 ↔ storage index 3, 1, 0, 2.
  const std::size_t expected_index[4] = {3, 1, 0, 2};
  for (std::size_t row = 0; row < 4; ++row) {
    const std::size_t i = expected_index[row];
    const std::vector<std::string> f = split(l[row + 1]);
    ASSERT_EQ(f.size(), 11u) << l[row + 1];
    EXPECT_EQ(f[0], std::to_string(s.id[i]));
    const double want[10] = {s.x[i],  s.y[i],  s.z[i],  s.vx[i], s.vy[i],
                             s.vz[i], s.wx[i], s.wy[i], s.wz[i], s.radius[i]};
    for (int c = 0; c < 10; ++c) {
      char* end = nullptr;
      const double got = std::strtod(f[c + 1].c_str(), &end);
      EXPECT_EQ(*end, '\0') << f[c + 1];
      EXPECT_EQ(bits(got), bits(want[c])) << "row " << row << " column " << c + 1 << ": "
                                          << f[c + 1];
    }
  }
}

TEST_F(ParticlesCsvTest, PrintsSeventeenSignificantDigits) {
  ParticleState s;
  s.resize(1);
  s.x = {0.1};
  s.radius = {0.5};
  write_particles_csv(path("p.csv"), make_host_view(s));
  const std::vector<std::string> l = lines(path("p.csv"));
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[1], "0,0.10000000000000001,0,0,0,0,0,0,0,0,0.5");
}

TEST_F(ParticlesCsvTest, EmptyStateGivesHeaderOnly) {
  const ParticleState s;
  write_particles_csv(path("p.csv"), make_host_view(s));
  EXPECT_EQ(lines(path("p.csv")), std::vector<std::string>{"id,x,y,z,vx,vy,vz,wx,wy,wz,radius"});
}

TEST_F(ParticlesCsvTest, OverwritesAtomicallyLeavingNoTempFile) {
  ParticleState s = unsorted_grains();
  write_particles_csv(path("p.csv"), make_host_view(s));
  s.resize(2);
  write_particles_csv(path("p.csv"), make_host_view(s));
  EXPECT_EQ(lines(path("p.csv")).size(), 3u);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1u);
}

TEST_F(ParticlesCsvTest, RejectsDeviceViewAndMissingDirectory) {
  const ParticleState s = unsorted_grains();
  ParticleView v = make_host_view(s);
  v.space = MemorySpace::Device;
  EXPECT_THROW(write_particles_csv(path("p.csv"), v), std::runtime_error);
  EXPECT_FALSE(fs::exists(path("p.csv")));

  const std::string missing = path("no/such/dir/p.csv");
  try {
    write_particles_csv(missing, make_host_view(s));
    ADD_FAILURE() << "no error for a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sg
