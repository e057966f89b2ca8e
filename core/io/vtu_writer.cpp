// Index: [SECTION] layout shared by writer and reader · [SECTION] writer · [SECTION] reader ·
//        [SECTION] .pvd collection
#include "core/io/vtu_writer.h"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <utility>

#include "core/io/atomic_file.h"

// The appended block holds the host's bytes as they are; the header promises little endian.
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "vtu_writer.cpp writes host bytes as LittleEndian: add byte swapping for this platform"
#endif

namespace sg {

// [SECTION] layout shared by writer and reader

namespace {

// One array of the appended block. Blocks follow each other in the order of kArrays, each a UInt64
// byte count followed by the bytes.
struct ArraySpec {
  const char* name;
  const char* vtk_type;
  int components;
  std::size_t scalar_bytes;
  bool per_grain;  // one tuple per grain; else a single tuple (the time)
  std::size_t tuples(std::size_t grains) const { return per_grain ? grains : 1; }
};

enum ArrayIndex { kTime, kPoints, kRadius, kVelocity, kAngular, kContacts, kId, kMaterial,
                  kConnectivity, kOffsets, kTypes, kArrayCount };

constexpr ArraySpec kArrays[kArrayCount] = {
    {"TimeValue", "Float64", 1, 8, false},  // s
    {"Points", "Float64", 3, 8, true},      // grain centres, m
    {"radius", "Float64", 1, 8, true},      // m
    {"velocity", "Float64", 3, 8, true},    // m/s
    {"angular_velocity", "Float64", 3, 8, true},  // rad/s
    {"contacts", "Int32", 1, 4, true},
    {"id", "Int32", 1, 4, true},
    {"material", "Int32", 1, 4, true},
    {"connectivity", "Int64", 1, 8, true},  // cells: point indices
    {"offsets", "Int64", 1, 8, true},       // cells: end of each cell in connectivity
    {"types", "UInt8", 1, 1, true},         // cells: VTK cell type
};

constexpr std::uint8_t kVtkVertex = 1;  // VTK cell type of a single point

std::size_t payload_bytes(const ArraySpec& a, std::size_t grains) {
  return a.tuples(grains) * static_cast<std::size_t>(a.components) * a.scalar_bytes;
}

}  // namespace

// [SECTION] writer

namespace {

std::string data_array_tag(const ArraySpec& a, std::uint64_t offset) {
  std::string t = "<DataArray type=\"" + std::string(a.vtk_type) + "\" Name=\"" + a.name + "\"";
  if (a.components != 1) t += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
  if (!a.per_grain) t += " NumberOfTuples=\"1\"";
  return t + " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
}

void write_block_size(std::ostream& os, std::uint64_t bytes) {
  os.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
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

void write_vec3(std::ostream& os, const double* a, const double* b, const double* c,
                std::size_t n) {
  const double* comp[3] = {a, b, c};
  write_generated<double>(os, 3 * n, [&](std::size_t k) { return comp[k % 3][k / 3]; });
}

}  // namespace

void write_vtu(const std::string& path, const ParticleView& v, double time) {
  if (v.space != MemorySpace::Host)
    throw std::runtime_error("cannot write '" + path + "': particle view is in device memory");
  const std::size_t n = v.count;

  // XML header; every array's offset is where its block starts after the '_' marker.
  std::uint64_t offsets[kArrayCount];
  std::uint64_t next = 0;
  for (int k = 0; k < kArrayCount; ++k) {
    offsets[k] = next;
    next += sizeof(std::uint64_t) + payload_bytes(kArrays[k], n);
  }
  const std::string count = std::to_string(n);
  // The DataArray tag of array k, indented `depth` levels (the XML is meant to be read by people).
  auto tag = [&](int k, int depth) {
    return std::string(2 * depth, ' ') + data_array_tag(kArrays[k], offsets[k]);
  };
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <UnstructuredGrid>\n"
      "    <FieldData>\n" + tag(kTime, 3) + "    </FieldData>\n"
      "    <Piece NumberOfPoints=\"" + count + "\" NumberOfCells=\"" + count + "\">\n"
      "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  for (int k : {kRadius, kVelocity, kAngular, kContacts, kId, kMaterial}) xml += tag(k, 4);
  xml += "      </PointData>\n      <Points>\n" + tag(kPoints, 4) + "      </Points>\n";
  xml += "      <Cells>\n";
  for (int k : {kConnectivity, kOffsets, kTypes}) xml += tag(k, 4);
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n  _";

  AtomicFile file(path);
  std::ostream& os = file.stream();
  os << xml;

  // Appended blocks, in kArrays order (the offsets above assume it).
  auto block = [&](int k) { write_block_size(os, payload_bytes(kArrays[k], n)); };
  block(kTime);
  write_contiguous(os, &time, 1);
  block(kPoints);
  write_vec3(os, v.x, v.y, v.z, n);
  block(kRadius);
  write_contiguous(os, v.radius, n);
  block(kVelocity);
  write_vec3(os, v.vx, v.vy, v.vz, n);
  block(kAngular);
  write_vec3(os, v.wx, v.wy, v.wz, n);
  block(kContacts);
  write_contiguous(os, v.contacts, n);
  block(kId);
  write_contiguous(os, v.id, n);
  block(kMaterial);
  write_contiguous(os, v.material, n);
  // One vertex cell per grain: cell i holds point i and ends at offset i + 1.
  block(kConnectivity);
  write_generated<std::int64_t>(os, n, [](std::size_t i) { return std::int64_t(i); });
  block(kOffsets);
  write_generated<std::int64_t>(os, n, [](std::size_t i) { return std::int64_t(i + 1); });
  block(kTypes);
  write_generated<std::uint8_t>(os, n, [](std::size_t) { return kVtkVertex; });
  os << "\n  </AppendedData>\n</VTKFile>\n";

  file.commit();
}

// [SECTION] reader

namespace {

[[noreturn]] void malformed(const std::string& path, const std::string& what) {
  throw std::runtime_error("'" + path + "' is not a Sandglass VTU snapshot: " + what);
}

using Attributes = std::map<std::string, std::string>;

// Attributes of the tag that starts at text[begin] ('<'), up to its closing '>'.
Attributes parse_tag(const std::string& path, const std::string& text, std::size_t begin) {
  Attributes attrs;
  std::size_t i = text.find_first_of(" \t\r\n/>", begin);
  while (i < text.size()) {
    while (i < text.size() && std::strchr(" \t\r\n", text[i])) ++i;
    if (i >= text.size()) break;
    if (text[i] == '>') return attrs;
    if (text[i] == '/' && i + 1 < text.size() && text[i + 1] == '>') return attrs;
    const std::size_t eq = text.find('=', i);
    if (eq == std::string::npos || eq + 1 >= text.size() || text[eq + 1] != '"') break;
    const std::size_t close = text.find('"', eq + 2);
    if (close == std::string::npos) break;
    attrs[text.substr(i, eq - i)] = text.substr(eq + 2, close - eq - 2);
    i = close + 1;
  }
  malformed(path, "unterminated tag at byte " + std::to_string(begin));
}

// The attributes of the only <tag> in `text`; missing or repeated tags are errors.
Attributes unique_tag(const std::string& path, const std::string& text, const std::string& tag) {
  const std::size_t at = text.find("<" + tag + " ");
  if (at == std::string::npos) malformed(path, "no <" + tag + "> element");
  if (text.find("<" + tag + " ", at + 1) != std::string::npos)
    malformed(path, "more than one <" + tag + "> element");
  return parse_tag(path, text, at);
}

std::string require(const std::string& path, const Attributes& attrs, const std::string& tag,
                    const std::string& key, const char* expected = nullptr) {
  const auto it = attrs.find(key);
  if (it == attrs.end()) malformed(path, "<" + tag + "> has no " + key + " attribute");
  if (expected && it->second != expected)
    malformed(path, "<" + tag + "> has " + key + "=\"" + it->second + "\", expected \"" +
                        expected + "\"");
  return it->second;
}

std::uint64_t parse_count(const std::string& path, const std::string& what, const std::string& s) {
  std::uint64_t n = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), n);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    malformed(path, what + " \"" + s + "\" is not a non-negative integer");
  return n;
}

// The bytes of one appended array, checked against its declaration and its expected size.
const char* array_bytes(const std::string& path, const std::string& file, std::size_t base,
                        const std::map<std::string, Attributes>& arrays, const ArraySpec& a,
                        std::size_t grains) {
  const auto it = arrays.find(a.name);
  if (it == arrays.end()) malformed(path, std::string("no DataArray named \"") + a.name + "\"");
  const Attributes& attrs = it->second;
  const std::string tag = std::string("DataArray Name=\"") + a.name + "\"";
  require(path, attrs, tag, "type", a.vtk_type);
  require(path, attrs, tag, "format", "appended");
  const auto comps = attrs.find("NumberOfComponents");
  if ((comps == attrs.end() ? 1 : parse_count(path, "NumberOfComponents", comps->second)) !=
      static_cast<std::uint64_t>(a.components))
    malformed(path, std::string("DataArray \"") + a.name + "\" has the wrong NumberOfComponents");

  // Block = UInt64 byte count + payload, all inside the file.
  const std::uint64_t offset =
      parse_count(path, "offset", require(path, attrs, tag, "offset"));
  const std::size_t expected = payload_bytes(a, grains);
  if (offset > file.size() || file.size() - offset < base + sizeof(std::uint64_t) + expected)
    malformed(path, std::string("DataArray \"") + a.name + "\" runs past the end of the file");
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, file.data() + base + offset, sizeof bytes);
  if (bytes != expected)
    malformed(path, std::string("DataArray \"") + a.name + "\" holds " + std::to_string(bytes) +
                        " bytes, expected " + std::to_string(expected));
  return file.data() + base + offset + sizeof bytes;
}

template <class T>
void copy_array(std::vector<T>& out, const char* bytes) {
  if (!out.empty()) std::memcpy(out.data(), bytes, out.size() * sizeof(T));
}

void copy_vec3(std::vector<double>& a, std::vector<double>& b, std::vector<double>& c,
               const char* bytes) {
  std::vector<double>* comp[3] = {&a, &b, &c};
  for (std::size_t k = 0; k < 3 * a.size(); ++k)
    std::memcpy(&(*comp[k % 3])[k / 3], bytes + k * sizeof(double), sizeof(double));
}

}  // namespace

ParticleState read_vtu(const std::string& path, double* time) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));

  // The XML part ends at <AppendedData>; binary data follows the '_' marker after it.
  if (file.compare(0, 5, "<?xml") != 0) malformed(path, "does not start with <?xml");
  const std::size_t appended = file.find("<AppendedData");
  if (appended == std::string::npos) malformed(path, "no <AppendedData> element");
  const std::string xml = file.substr(0, appended);
  require(path, parse_tag(path, file, appended), "AppendedData", "encoding", "raw");
  std::size_t base = file.find('>', appended) + 1;
  while (base < file.size() && std::strchr(" \t\r\n", file[base])) ++base;
  if (base >= file.size() || file[base] != '_') malformed(path, "no '_' before the appended data");
  ++base;

  const Attributes vtk = unique_tag(path, xml, "VTKFile");
  require(path, vtk, "VTKFile", "type", "UnstructuredGrid");
  require(path, vtk, "VTKFile", "byte_order", "LittleEndian");
  require(path, vtk, "VTKFile", "header_type", "UInt64");
  const Attributes piece = unique_tag(path, xml, "Piece");
  const std::uint64_t points =
      parse_count(path, "NumberOfPoints", require(path, piece, "Piece", "NumberOfPoints"));
  if (parse_count(path, "NumberOfCells", require(path, piece, "Piece", "NumberOfCells")) != points)
    malformed(path, "NumberOfCells differs from NumberOfPoints");
  // Each grain takes over 100 bytes: this bound keeps a corrupt count from overflowing sizes.
  if (points > file.size()) malformed(path, "NumberOfPoints is larger than the file can hold");
  const std::size_t n = static_cast<std::size_t>(points);

  std::map<std::string, Attributes> arrays;
  for (std::size_t at = xml.find("<DataArray "); at != std::string::npos;
       at = xml.find("<DataArray ", at + 1)) {
    Attributes attrs = parse_tag(path, xml, at);
    const std::string name = require(path, attrs, "DataArray", "Name");
    if (!arrays.emplace(name, std::move(attrs)).second)
      malformed(path, "two DataArrays named \"" + name + "\"");
  }
  // Check every array (the cells too: a file whose cells are cut short is broken for ParaView)
  // before copying any, and that the file is complete.
  const char* data[kArrayCount];
  for (int k = 0; k < kArrayCount; ++k)
    data[k] = array_bytes(path, file, base, arrays, kArrays[k], n);
  const std::size_t last = file.find_last_not_of(" \t\r\n");
  if (last == std::string::npos || last + 1 < 10 || file.compare(last - 9, 10, "</VTKFile>") != 0)
    malformed(path, "does not end with </VTKFile> (truncated?)");

  ParticleState s;
  s.resize(n);
  if (time) std::memcpy(time, data[kTime], sizeof(double));
  copy_vec3(s.x, s.y, s.z, data[kPoints]);
  copy_array(s.radius, data[kRadius]);
  copy_vec3(s.vx, s.vy, s.vz, data[kVelocity]);
  copy_vec3(s.wx, s.wy, s.wz, data[kAngular]);
  copy_array(s.contacts, data[kContacts]);
  copy_array(s.id, data[kId]);
  copy_array(s.material, data[kMaterial]);
  return s;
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
  if (!std::isfinite(time))
    throw std::runtime_error("snapshot '" + relative_file + "' has a non-finite time");
  entries_.push_back({time, relative_file});
}

void PvdCollection::write(const std::string& path) const {
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const Entry& e : entries_)
    xml += "  <DataSet timestep=\"" + format_double(e.time) + "\" group=\"\" part=\"0\" file=\"" +
           xml_escape(e.file) + "\"/>\n";
  xml += "</Collection>\n</VTKFile>\n";
  write_file_atomically(path, xml);
}

}  // namespace sg
