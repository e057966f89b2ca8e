// Particle snapshots for ParaView: VTK XML UnstructuredGrid files (.vtu), a .pvd collection that
// gives a series of them their simulation times, and a reader for our own .vtu files.
//
// Layout of a snapshot (one file per output time):
//   - every grain is a point at its centre with one VTK_VERTEX cell, so ParaView's Glyph filter can
//     draw it as a sphere scaled by `radius`;
//   - point data: radius (Float64, m), velocity (Float64 x3, m/s), angular_velocity (Float64 x3,
//     rad/s), contacts, id, material (Int32);
//   - field data: TimeValue (Float64, s), which ParaView uses as the time of a lone file;
//   - optional (SnapshotExtras): the point data free_fall (UInt8, 1 where the grain is drawn as
//     free-falling) and named field data (Float64 numbers or UInt8 text): what a picture of the
//     snapshot needs of the run's scene (core/sim/snapshot_scene.h);
//   - all arrays in one <AppendedData encoding="raw"> block (header_type UInt64, little endian):
//     about 110 bytes per grain, written and read with plain memory copies.
// Every file is written through AtomicFile, so a viewer never loads a half-written snapshot.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/state/particle_state.h"

namespace sg {

// One named array of a snapshot's FieldData besides TimeValue: a value of the file, not of a grain.
struct VtuFieldArray {
  std::string name;            // unique in the file, not "TimeValue"
  bool is_text = false;        // true: `text` as UInt8 bytes; false: `values` as Float64
  int components = 1;          // Float64: values per tuple (values.size() is a multiple)
  std::vector<double> values;  // Float64, tuples × components
  std::string text;            // UTF-8 (a scene's name)
};

// What a snapshot may carry besides the grains' state. Each part is optional: a file written without
// it (or by an older sandglass) reads back with it empty.
struct SnapshotExtras {
  std::vector<std::uint8_t> free_fall;    // per grain, 1: drawn as free-falling; empty: not recorded
  std::vector<VtuFieldArray> field_data;  // in the file's order
  const VtuFieldArray* field(const std::string& name) const;  // null if the file has none of that name
};

// Writes the grains of `v` at simulation time `time` (s) to `path`, with `extras` (free_fall, if not
// empty, must hold one flag per grain). `v` must be a host view (MemorySpace::Host); a device view is
// rejected with std::runtime_error. Zero grains give a valid, empty grid. Throws std::runtime_error on
// I/O failure, std::invalid_argument for extras that do not fit.
void write_vtu(const std::string& path, const ParticleView& v, double time, const SnapshotExtras& extras = {});

// Reads a file written by write_vtu(): positions, velocity, angular_velocity, radius, contacts, id
// and material, in the file's order; mass, force and torque are left 0. Stores the file's TimeValue
// (s) in `*time` and its extras in `*extras` when they are not null. This is a strict reader of our own
// layout, not a general VTK parser: anything else (other encodings, missing arrays, wrong types, a
// truncated file) throws std::runtime_error naming the file.
ParticleState read_vtu(const std::string& path, double* time = nullptr, SnapshotExtras* extras = nullptr);

// A ParaView collection (.pvd) listing snapshot files with their simulation times, so that opening
// it loads the whole series on the time axis.
class PvdCollection {
 public:
  // Adds one snapshot. `relative_file` is the path of the .vtu as seen from the .pvd's directory.
  void add(double time, const std::string& relative_file);
  // Writes the collection (atomically), entries in the order they were added.
  void write(const std::string& path) const;

  std::size_t size() const { return entries_.size(); }
  double time(std::size_t i) const { return entries_.at(i).time; }              // s
  const std::string& file(std::size_t i) const { return entries_.at(i).file; }  // relative to the .pvd

 private:
  struct Entry {
    double time;       // s
    std::string file;  // relative to the .pvd
  };
  std::vector<Entry> entries_;
};

}  // namespace sg
