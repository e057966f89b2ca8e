// The reader of our own snapshots (vtu_writer.h): strict, every array checked before any is copied.
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <utility>

#include "core/io/vtu_layout.h"
#include "core/io/vtu_writer.h"

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "vtu_reader.cpp reads LittleEndian bytes as host bytes: add byte swapping for this platform"
#endif

namespace sg {

using namespace vtu;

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
  if (text.find("<" + tag + " ", at + 1) != std::string::npos) malformed(path, "more than one <" + tag + "> element");
  return parse_tag(path, text, at);
}

std::string require(const std::string& path, const Attributes& attrs, const std::string& tag, const std::string& key,
                    const char* expected = nullptr) {
  const auto it = attrs.find(key);
  if (it == attrs.end()) malformed(path, "<" + tag + "> has no " + key + " attribute");
  if (expected && it->second != expected)
    malformed(path, "<" + tag + "> has " + key + "=\"" + it->second + "\", expected \"" + expected + "\"");
  return it->second;
}

std::uint64_t parse_count(const std::string& path, const std::string& what, const std::string& s) {
  std::uint64_t n = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), n);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    malformed(path, what + " \"" + s + "\" is not a non-negative integer");
  return n;
}

// The bytes of the appended array declared by `attrs`, checked against its type, its components and
// its expected size (bytes).
const char* block_bytes(const std::string& path, const std::string& file, std::size_t base, const Attributes& attrs,
                        const std::string& name, const char* vtk_type, int components, std::size_t expected) {
  const std::string tag = "DataArray Name=\"" + name + "\"";
  require(path, attrs, tag, "type", vtk_type);
  require(path, attrs, tag, "format", "appended");
  const auto comps = attrs.find("NumberOfComponents");
  if ((comps == attrs.end() ? 1 : parse_count(path, "NumberOfComponents", comps->second)) !=
      static_cast<std::uint64_t>(components))
    malformed(path, "DataArray \"" + name + "\" has the wrong NumberOfComponents");

  // Block = UInt64 byte count + payload, all inside the file.
  const std::uint64_t offset = parse_count(path, "offset", require(path, attrs, tag, "offset"));
  if (offset > file.size() || file.size() - offset < base + sizeof(std::uint64_t) + expected)
    malformed(path, "DataArray \"" + name + "\" runs past the end of the file");
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, file.data() + base + offset, sizeof bytes);
  if (bytes != expected)
    malformed(path, "DataArray \"" + name + "\" holds " + std::to_string(bytes) + " bytes, expected " +
                        std::to_string(expected));
  return file.data() + base + offset + sizeof bytes;
}

// A fixed array of kArrays.
const char* array_bytes(const std::string& path, const std::string& file, std::size_t base,
                        const std::map<std::string, Attributes>& arrays, const ArraySpec& a, std::size_t grains) {
  const auto it = arrays.find(a.name);
  if (it == arrays.end()) malformed(path, std::string("no DataArray named \"") + a.name + "\"");
  return block_bytes(path, file, base, it->second, a.name, a.vtk_type, a.components, payload_bytes(a, grains));
}

// The FieldData arrays besides TimeValue: Float64 numbers or UInt8 text, each with NumberOfTuples.
std::vector<VtuFieldArray> field_arrays(const std::string& path, const std::string& file, std::size_t base,
                                        const std::string& xml) {
  std::vector<VtuFieldArray> out;
  const std::size_t begin = xml.find("<FieldData>"), end = xml.find("</FieldData>");
  if (begin == std::string::npos || end == std::string::npos || end < begin) return out;
  for (std::size_t at = xml.find("<DataArray ", begin); at < end; at = xml.find("<DataArray ", at + 1)) {
    const Attributes attrs = parse_tag(path, xml, at);
    VtuFieldArray f;
    f.name = require(path, attrs, "DataArray", "Name");
    if (f.name == kArrays[kTime].name) continue;
    const std::string type = require(path, attrs, "DataArray Name=\"" + f.name + "\"", "type");
    const std::uint64_t tuples = parse_count(path, "NumberOfTuples",
                                             require(path, attrs, "DataArray Name=\"" + f.name + "\"",
                                                     "NumberOfTuples"));
    if (tuples > file.size()) malformed(path, "DataArray \"" + f.name + "\" has more tuples than the file holds");
    if (type == "UInt8") {
      f.is_text = true;
      const char* bytes = block_bytes(path, file, base, attrs, f.name, "UInt8", 1, tuples);
      f.text.assign(bytes, tuples);
    } else {
      const auto comps = attrs.find("NumberOfComponents");
      const std::uint64_t c = comps == attrs.end() ? 1 : parse_count(path, "NumberOfComponents", comps->second);
      if (c < 1 || c > 64) malformed(path, "DataArray \"" + f.name + "\" has NumberOfComponents " + std::to_string(c));
      f.components = static_cast<int>(c);
      const std::size_t values = static_cast<std::size_t>(tuples) * f.components;
      if (values > file.size()) malformed(path, "DataArray \"" + f.name + "\" has more values than the file holds");
      const char* bytes = block_bytes(path, file, base, attrs, f.name, "Float64", f.components, values * 8);
      f.values.resize(values);
      if (values) std::memcpy(f.values.data(), bytes, values * sizeof(double));
    }
    out.push_back(std::move(f));
  }
  return out;
}

template <class T>
void copy_array(std::vector<T>& out, const char* bytes) {
  if (!out.empty()) std::memcpy(out.data(), bytes, out.size() * sizeof(T));
}

void copy_vec3(std::vector<double>& a, std::vector<double>& b, std::vector<double>& c, const char* bytes) {
  std::vector<double>* comp[3] = {&a, &b, &c};
  for (std::size_t k = 0; k < 3 * a.size(); ++k)
    std::memcpy(&(*comp[k % 3])[k / 3], bytes + k * sizeof(double), sizeof(double));
}

}  // namespace

ParticleState read_vtu(const std::string& path, double* time, SnapshotExtras* extras) {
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
  const std::uint64_t points = parse_count(path, "NumberOfPoints", require(path, piece, "Piece", "NumberOfPoints"));
  if (parse_count(path, "NumberOfCells", require(path, piece, "Piece", "NumberOfCells")) != points)
    malformed(path, "NumberOfCells differs from NumberOfPoints");
  // Each grain takes over 100 bytes: this bound keeps a corrupt count from overflowing sizes.
  if (points > file.size()) malformed(path, "NumberOfPoints is larger than the file can hold");
  const std::size_t n = static_cast<std::size_t>(points);

  std::map<std::string, Attributes> arrays;
  for (std::size_t at = xml.find("<DataArray "); at != std::string::npos; at = xml.find("<DataArray ", at + 1)) {
    Attributes attrs = parse_tag(path, xml, at);
    const std::string name = require(path, attrs, "DataArray", "Name");
    if (!arrays.emplace(name, std::move(attrs)).second) malformed(path, "two DataArrays named \"" + name + "\"");
  }
  // Check every array (the cells too: a file whose cells are cut short is broken for ParaView)
  // before copying any, and that the file is complete.
  const char* data[kArrayCount];
  for (int k = 0; k < kArrayCount; ++k) data[k] = array_bytes(path, file, base, arrays, kArrays[k], n);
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
  if (extras) {
    *extras = SnapshotExtras{};
    extras->field_data = field_arrays(path, file, base, xml);
    if (const auto it = arrays.find(kFreeFallName); it != arrays.end()) {
      const char* flags = block_bytes(path, file, base, it->second, kFreeFallName, "UInt8", 1, n);
      extras->free_fall.assign(flags, flags + n);
    }
  }
  return s;
}

}  // namespace sg
