// Index: [SECTION] writer · [SECTION] .pvd collection (the reader: vtu_reader.cpp)
#include "core/io/vtu_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <set>
#include <stdexcept>
#include <utility>

#include "core/io/atomic_file.h"
#include "core/io/vtu_layout.h"

// The appended block holds the host's bytes as they are; the header promises little endian.
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "vtu_writer.cpp writes host bytes as LittleEndian: add byte swapping for this platform"
#endif

namespace sg {

using namespace vtu;

const VtuFieldArray* SnapshotExtras::field(const std::string& name) const {
  for (const VtuFieldArray& a : field_data)
    if (a.name == name) return &a;
  return nullptr;
}

// [SECTION] writer

namespace {

// One block of the appended data: its DataArray tag (without the offset) and how to write its bytes.
struct Block {
  std::string tag;  // `<DataArray type=... Name=... ` up to the offset attribute
  std::uint64_t bytes = 0;
  std::function<void(std::ostream&)> write;
};

std::string tag_start(const char* vtk_type, const std::string& name, int components, long long tuples) {
  std::string t = "<DataArray type=\"" + std::string(vtk_type) + "\" Name=\"" + name + "\"";
  if (components != 1) t += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  if (tuples >= 0) t += " NumberOfTuples=\"" + std::to_string(tuples) + "\"";
  return t;
}

// Writes `count` values value(k), k = 0 … count−1, through a small buffer: interleaving the
// structure-of-arrays state this way needs no copy of a whole array.
template <class T, class F>
void write_generated(std::ostream& os, std::size_t count, F&& value) {
  constexpr std::size_t kChunk = 4096;
  T buffer[kChunk];
  for (std::size_t begin = 0; begin < count; begin += kChunk) {
    const std::size_t len = std::min(kChunk, count - begin);
    for (std::size_t k = 0; k < len; ++k) buffer[k] = value(begin + k);
    os.write(reinterpret_cast<const char*>(buffer), static_cast<std::streamsize>(len * sizeof(T)));
  }
}

template <class T>
void write_contiguous(std::ostream& os, const T* data, std::size_t n) {
  if (n == 0) return;  // data may be null for an empty state
  os.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n * sizeof(T)));
}

void write_vec3(std::ostream& os, const double* a, const double* b, const double* c, std::size_t n) {
  const double* comp[3] = {a, b, c};
  write_generated<double>(os, 3 * n, [&](std::size_t k) { return comp[k % 3][k / 3]; });
}

// A fixed array of kArrays, written by `write`.
Block fixed_block(int k, std::size_t grains, std::function<void(std::ostream&)> write) {
  const ArraySpec& a = kArrays[k];
  return {tag_start(a.vtk_type, a.name, a.components, a.per_grain ? -1 : 1), payload_bytes(a, grains),
          std::move(write)};
}

Block field_block(const VtuFieldArray& f) {
  if (f.is_text)
    return {tag_start("UInt8", f.name, 1, static_cast<long long>(f.text.size())), f.text.size(),
            [&f](std::ostream& os) { os.write(f.text.data(), static_cast<std::streamsize>(f.text.size())); }};
  return {tag_start("Float64", f.name, f.components, static_cast<long long>(f.values.size() / f.components)),
          f.values.size() * sizeof(double),
          [&f](std::ostream& os) { write_contiguous(os, f.values.data(), f.values.size()); }};
}

void check_extras(const std::string& path, const SnapshotExtras& e, std::size_t grains) {
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("cannot write '" + path + "': " + why);
  };
  if (!e.free_fall.empty() && e.free_fall.size() != grains)
    refuse(std::to_string(e.free_fall.size()) + " free_fall flags for " + std::to_string(grains) + " grains");
  std::set<std::string> names;
  for (const VtuFieldArray& f : e.field_data) {
    bool fixed = f.name == kFreeFallName;
    for (const ArraySpec& a : kArrays) fixed |= f.name == a.name;
    if (f.name.empty() || fixed || f.name.find_first_of("\"<>& ") != std::string::npos)
      refuse("field data name \"" + f.name + "\" is empty, one of the grains' arrays, or not a plain name");
    if (!names.insert(f.name).second) refuse("two field data arrays named \"" + f.name + "\"");
    if (!f.is_text && (f.components < 1 || f.values.size() % std::size_t(f.components) != 0))
      refuse("field data \"" + f.name + "\": " + std::to_string(f.values.size()) + " values in tuples of " +
             std::to_string(f.components));
  }
}

}  // namespace

void write_vtu(const std::string& path, const ParticleView& v, double time, const SnapshotExtras& extras) {
  if (v.space != MemorySpace::Host)
    throw std::runtime_error("cannot write '" + path + "': particle view is in device memory");
  const std::size_t n = v.count;
  check_extras(path, extras, n);

  // The blocks of each part of the XML, in the order they follow each other in the appended data.
  std::vector<Block> field{fixed_block(kTime, n, [&](std::ostream& os) { write_contiguous(os, &time, 1); })};
  for (const VtuFieldArray& f : extras.field_data) field.push_back(field_block(f));
  std::vector<Block> point{fixed_block(kRadius, n, [&](std::ostream& os) { write_contiguous(os, v.radius, n); }),
                           fixed_block(kVelocity, n, [&](std::ostream& os) { write_vec3(os, v.vx, v.vy, v.vz, n); }),
                           fixed_block(kAngular, n, [&](std::ostream& os) { write_vec3(os, v.wx, v.wy, v.wz, n); }),
                           fixed_block(kContacts, n, [&](std::ostream& os) { write_contiguous(os, v.contacts, n); }),
                           fixed_block(kId, n, [&](std::ostream& os) { write_contiguous(os, v.id, n); }),
                           fixed_block(kMaterial, n, [&](std::ostream& os) { write_contiguous(os, v.material, n); })};
  if (!extras.free_fall.empty())
    point.push_back({tag_start("UInt8", kFreeFallName, 1, -1), n,
                     [&](std::ostream& os) { write_contiguous(os, extras.free_fall.data(), n); }});
  std::vector<Block> points{fixed_block(kPoints, n, [&](std::ostream& os) { write_vec3(os, v.x, v.y, v.z, n); })};
  // One vertex cell per grain: cell i holds point i and ends at offset i + 1.
  std::vector<Block> cells{
      fixed_block(kConnectivity, n,
                  [&](std::ostream& os) {
                    write_generated<std::int64_t>(os, n, [](std::size_t i) { return std::int64_t(i); });
                  }),
      fixed_block(kOffsets, n,
                  [&](std::ostream& os) {
                    write_generated<std::int64_t>(os, n, [](std::size_t i) { return std::int64_t(i + 1); });
                  }),
      fixed_block(kTypes, n, [&](std::ostream& os) {
        write_generated<std::uint8_t>(os, n, [](std::size_t) { return kVtkVertex; });
      })};

  // XML header; every array's offset is where its block starts after the '_' marker.
  std::uint64_t next = 0;
  // The tags of `blocks`, indented `depth` levels (the XML is meant to be read by people).
  const auto tags = [&next](const std::vector<Block>& blocks, int depth) {
    std::string t;
    for (const Block& b : blocks) {
      t += std::string(2 * depth, ' ') + b.tag + " format=\"appended\" offset=\"" + std::to_string(next) + "\"/>\n";
      next += sizeof(std::uint64_t) + b.bytes;
    }
    return t;
  };
  const std::string count = std::to_string(n);
  std::string xml = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                    "header_type=\"UInt64\">\n"
                    "  <UnstructuredGrid>\n"
                    "    <FieldData>\n";
  xml += tags(field, 3) + "    </FieldData>\n";
  xml += "    <Piece NumberOfPoints=\"" + count + "\" NumberOfCells=\"" + count + "\">\n";
  xml += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n" + tags(point, 4) + "      </PointData>\n";
  xml += "      <Points>\n" + tags(points, 4) + "      </Points>\n";
  xml += "      <Cells>\n" + tags(cells, 4) + "      </Cells>\n";
  xml += "    </Piece>\n  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n  _";

  AtomicFile file(path);
  std::ostream& os = file.stream();
  os << xml;
  // Appended blocks, in the order of the tags above (their offsets assume it).
  for (const std::vector<Block>* part : {&field, &point, &points, &cells})
    for (const Block& b : *part) {
      os.write(reinterpret_cast<const char*>(&b.bytes), sizeof b.bytes);
      b.write(os);
    }
  os << "\n  </AppendedData>\n</VTKFile>\n";
  file.commit();
}

// [SECTION] .pvd collection

namespace {

// 17 significant digits: reads back to the same double, and no locale decimal comma.
std::string format_double(double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void PvdCollection::add(double time, const std::string& relative_file) {
  if (!std::isfinite(time)) throw std::runtime_error("snapshot '" + relative_file + "' has a non-finite time");
  entries_.push_back({time, relative_file});
}

void PvdCollection::write(const std::string& path) const {
  std::string xml = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const Entry& e : entries_)
    xml += "  <DataSet timestep=\"" + format_double(e.time) + "\" group=\"\" part=\"0\" file=\"" + xml_escape(e.file) +
           "\"/>\n";
  xml += "</Collection>\n</VTKFile>\n";
  write_file_atomically(path, xml);
}

}  // namespace sg
