#include "core/io/vtu_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/atomic_file.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

class VtuWriterTest : public test::TempDirTest {
 protected:
  static std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
};

// Three grains with values that expose lost precision, swapped components or a wrong row order:
// ids out of order, negative and sub-normal numbers, −0, values that are not short decimals.
ParticleState three_grains() {
  ParticleState s;
  s.resize(3);
  const double third = 1.0 / 3.0;
  s.x = {0.1, -2.5e-7, 1e300};
  s.y = {third, 4.9e-324, -0.0};
  s.z = {std::nextafter(1.0, 2.0), 7.0, -3.25};
  s.vx = {1.5, -1.5, 0.0};
  s.vy = {2.0 * third, 1e-17, -8.0};
  s.vz = {-9.81, 0.2, 0.3};
  s.wx = {100.0, -200.0, 300.0 + third};
  s.wy = {0.7, 0.8, 0.9};
  s.wz = {-1e-9, 2e-9, -3e-9};
  s.radius = {0.001, 0.0015, 0.002 + 1e-19};
  s.mass = {1.0, 2.0, 3.0};
  s.fx = {5.0, 5.0, 5.0};
  s.material = {0, 2, 1};
  s.id = {42, 7, 2147483647};
  s.contacts = {3, 0, 12};
  return s;
}

// Compares doubles by their bits, so −0 vs 0 or a last-bit difference fails.
void expect_bits_equal(const std::vector<double>& a, const std::vector<double>& b,
                       const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(double)), 0) << what << "[" << i << "]: " << a[i]
                                                            << " vs " << b[i];
}

// The payload of the appended array `name`, decoded independently of read_vtu(): its offset
// attribute counts from the byte after '_', where a UInt64 byte count precedes the data.
template <class T>
std::vector<T> appended_array(const std::string& file, const std::string& name) {
  const std::size_t tag = file.find("Name=\"" + name + "\"");
  EXPECT_NE(tag, std::string::npos) << name;
  if (tag == std::string::npos) return {};
  const std::size_t off_attr = file.find("offset=\"", tag) + 8;
  const std::size_t offset = std::strtoull(file.c_str() + off_attr, nullptr, 10);
  const std::size_t base = file.find('_', file.find("<AppendedData encoding=\"raw\">")) + 1;
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, file.data() + base + offset, sizeof bytes);
  std::vector<T> out(bytes / sizeof(T));
  std::memcpy(out.data(), file.data() + base + offset + sizeof bytes, out.size() * sizeof(T));
  return out;
}

TEST_F(VtuWriterTest, RoundTripIsExactForEveryField) {
  const ParticleState s = three_grains();
  const double time = 0.1 + 0.2;  // not a short decimal
  write_vtu(path("snap.vtu"), make_host_view(s), time);

  double read_time = 0.0;
  const ParticleState r = read_vtu(path("snap.vtu"), &read_time);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(std::memcmp(&read_time, &time, sizeof time), 0) << read_time;
  expect_bits_equal(r.x, s.x, "x");
  expect_bits_equal(r.y, s.y, "y");
  expect_bits_equal(r.z, s.z, "z");
  expect_bits_equal(r.vx, s.vx, "vx");
  expect_bits_equal(r.vy, s.vy, "vy");
  expect_bits_equal(r.vz, s.vz, "vz");
  expect_bits_equal(r.wx, s.wx, "wx");
  expect_bits_equal(r.wy, s.wy, "wy");
  expect_bits_equal(r.wz, s.wz, "wz");
  expect_bits_equal(r.radius, s.radius, "radius");
  EXPECT_EQ(r.id, s.id);
  EXPECT_EQ(r.material, s.material);
  EXPECT_EQ(r.contacts, s.contacts);
  // Not in the file: left zero.
  EXPECT_EQ(r.mass, std::vector<double>(3, 0.0));
  EXPECT_EQ(r.fx, std::vector<double>(3, 0.0));
}

TEST_F(VtuWriterTest, FileHasVtkXmlStructure) {
  const ParticleState s = three_grains();
  write_vtu(path("snap.vtu"), make_host_view(s), 1.25);
  const std::string f = read(path("snap.vtu"));

  EXPECT_EQ(f.rfind("<?xml", 0), 0u);
  for (const char* needle :
       {"type=\"UnstructuredGrid\"", "byte_order=\"LittleEndian\"", "header_type=\"UInt64\"",
        "NumberOfPoints=\"3\"", "NumberOfCells=\"3\"", "Name=\"TimeValue\"", "Name=\"radius\"",
        "Name=\"velocity\" NumberOfComponents=\"3\"",
        "Name=\"angular_velocity\" NumberOfComponents=\"3\"", "type=\"Int32\" Name=\"contacts\"",
        "type=\"Int32\" Name=\"id\"", "type=\"Int32\" Name=\"material\"", "Name=\"connectivity\"",
        "Name=\"offsets\"", "Name=\"types\"", "<AppendedData encoding=\"raw\">\n  _"})
    EXPECT_NE(f.find(needle), std::string::npos) << needle;
  EXPECT_NE(f.find("</VTKFile>"), std::string::npos);

  // The binary blocks, decoded by hand: what ParaView will read.
  EXPECT_EQ(appended_array<double>(f, "TimeValue"), std::vector<double>{1.25});
  EXPECT_EQ(appended_array<double>(f, "radius"), s.radius);
  const std::vector<double> points = appended_array<double>(f, "Points");
  ASSERT_EQ(points.size(), 9u);
  EXPECT_EQ(points[3], s.x[1]);  // interleaved x, y, z per grain
  EXPECT_EQ(points[5], s.z[1]);
  EXPECT_EQ(appended_array<std::int32_t>(f, "id"), s.id);
  EXPECT_EQ(appended_array<std::int64_t>(f, "connectivity"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(appended_array<std::int64_t>(f, "offsets"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(appended_array<std::uint8_t>(f, "types"), (std::vector<std::uint8_t>{1, 1, 1}));
}

TEST_F(VtuWriterTest, EmptyStateRoundTrips) {
  const ParticleState s;
  write_vtu(path("empty.vtu"), make_host_view(s), 2.5);
  EXPECT_NE(read(path("empty.vtu")).find("NumberOfPoints=\"0\""), std::string::npos);
  double t = 0.0;
  EXPECT_EQ(read_vtu(path("empty.vtu"), &t).size(), 0u);
  EXPECT_EQ(t, 2.5);
}

TEST_F(VtuWriterTest, WritesAtomicallyAndReplacesOldSnapshot) {
  ParticleState s = three_grains();
  write_vtu(path("snap.vtu"), make_host_view(s), 0.0);
  s.resize(1);
  write_vtu(path("snap.vtu"), make_host_view(s), 1.0);
  EXPECT_EQ(read_vtu(path("snap.vtu")).size(), 1u);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1u);  // no temp file left
}

TEST_F(VtuWriterTest, RejectsDeviceView) {
  const ParticleState s = three_grains();
  ParticleView v = make_host_view(s);
  v.space = MemorySpace::Device;
  EXPECT_THROW(write_vtu(path("snap.vtu"), v, 0.0), std::runtime_error);
  EXPECT_FALSE(fs::exists(path("snap.vtu")));
}

TEST_F(VtuWriterTest, ReaderErrorsNameTheFile) {
  const ParticleState s = three_grains();
  write_vtu(path("good.vtu"), make_host_view(s), 0.0);
  const std::string good = read(path("good.vtu"));

  std::string wrong_count = good;
  wrong_count.replace(wrong_count.find("NumberOfPoints=\"3\""), 18, "NumberOfPoints=\"4\"");
  std::string wrong_type = good;
  wrong_type.replace(wrong_type.find("type=\"Int32\" Name=\"id\""), 12, "type=\"Int64\"");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"missing.vtu", ""},  // not written
      {"truncated.vtu", good.substr(0, good.size() - 40)},  // cut inside the cell arrays
      {"no_end_tag.vtu", good.substr(0, good.size() - 12)},
      {"cut_in_points.vtu", good.substr(0, good.find("<AppendedData") + 60)},
      {"header_only.vtu", good.substr(0, good.find("<AppendedData"))},
      {"not_xml.vtu", "hello world"},
      {"wrong_count.vtu", wrong_count},
      {"wrong_type.vtu", wrong_type},
  };
  for (const auto& [name, contents] : bad) {
    if (name != "missing.vtu") write_file_atomically(path(name), contents);
    try {
      read_vtu(path(name));
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path(name)), std::string::npos) << e.what();
    }
  }
}

TEST_F(VtuWriterTest, PvdListsFilesWithTimesInOrder) {
  PvdCollection pvd;
  pvd.add(0.0, "snap_000000.vtu");
  pvd.add(0.1, "snaps/snap_000001.vtu");
  pvd.add(2.5, "a&b.vtu");
  EXPECT_EQ(pvd.size(), 3u);
  pvd.write(path("series.pvd"));
  const std::string f = read(path("series.pvd"));

  EXPECT_EQ(f.rfind("<?xml", 0), 0u);
  EXPECT_NE(f.find("<VTKFile type=\"Collection\""), std::string::npos);
  const std::size_t a =
      f.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"snap_000000.vtu\"/>");
  const std::size_t b = f.find("timestep=\"0.10000000000000001\"");  // 17 digits: exactly 0.1
  const std::size_t c = f.find("timestep=\"2.5\" group=\"\" part=\"0\" file=\"a&amp;b.vtu\"");
  ASSERT_NE(a, std::string::npos) << f;
  ASSERT_NE(b, std::string::npos) << f;
  ASSERT_NE(c, std::string::npos) << f;
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_NE(f.find("file=\"snaps/snap_000001.vtu\"", b), std::string::npos);
  EXPECT_EQ(std::strtod("0.10000000000000001", nullptr), 0.1);
  EXPECT_NE(f.find("</Collection>"), std::string::npos);
}

TEST_F(VtuWriterTest, PvdRejectsNonFiniteTime) {
  PvdCollection pvd;
  EXPECT_THROW(pvd.add(std::nan(""), "x.vtu"), std::runtime_error);
  EXPECT_EQ(pvd.size(), 0u);
}

}  // namespace
}  // namespace sg
