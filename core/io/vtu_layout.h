// The layout that core/io's VTU writer and reader share (vtu_writer.cpp, vtu_reader.cpp); not for use
// elsewhere. A snapshot's fixed arrays, in the order of their blocks in <AppendedData>: each block is a
// UInt64 byte count followed by the bytes. The optional arrays (SnapshotExtras) follow them.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sg::vtu {

struct ArraySpec {
  const char* name;
  const char* vtk_type;
  int components;
  std::size_t scalar_bytes;
  bool per_grain;  // one tuple per grain; else a single tuple (the time)
  std::size_t tuples(std::size_t grains) const { return per_grain ? grains : 1; }
};

enum ArrayIndex {
  kTime,
  kPoints,
  kRadius,
  kVelocity,
  kAngular,
  kContacts,
  kId,
  kMaterial,
  kConnectivity,
  kOffsets,
  kTypes,
  kArrayCount
};

constexpr ArraySpec kArrays[kArrayCount] = {
    {"TimeValue", "Float64", 1, 8, false},        // s
    {"Points", "Float64", 3, 8, true},            // grain centres, m
    {"radius", "Float64", 1, 8, true},            // m
    {"velocity", "Float64", 3, 8, true},          // m/s
    {"angular_velocity", "Float64", 3, 8, true},  // rad/s
    {"contacts", "Int32", 1, 4, true},
    {"id", "Int32", 1, 4, true},
    {"material", "Int32", 1, 4, true},
    {"connectivity", "Int64", 1, 8, true},  // cells: point indices
    {"offsets", "Int64", 1, 8, true},       // cells: end of each cell in connectivity
    {"types", "UInt8", 1, 1, true},         // cells: VTK cell type
};

// The optional per-grain flag of SnapshotExtras::free_fall (PointData).
constexpr const char* kFreeFallName = "free_fall";

constexpr std::uint8_t kVtkVertex = 1;  // VTK cell type of a single point

inline std::size_t payload_bytes(const ArraySpec& a, std::size_t grains) {
  return a.tuples(grains) * static_cast<std::size_t>(a.components) * a.scalar_bytes;
}

}  // namespace sg::vtu
