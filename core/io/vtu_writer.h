// Particle snapshots for ParaView: VTK XML UnstructuredGrid files (.vtu), a .pvd collection that
// gives a series of them their simulation times, and a reader for our own .vtu files.
//
// Layout of a snapshot (one file per output time):
//   - every grain is a point at its centre with one VTK_VERTEX cell, so ParaView's Glyph filter can
//     draw it as a sphere scaled by `radius`;
//   - point data: radius (Float64, m), velocity (Float64 x3, m/s), angular_velocity (Float64 x3,
//     rad/s), contacts, id, material (Int32);
//   - field data: TimeValue (Float64, s), which ParaView uses as the time of a lone file;
//   - all arrays in one <AppendedData encoding="raw"> block (header_type UInt64, little endian):
//     about 110 bytes per grain, written and read with plain memory copies.
// Every file is written through AtomicFile, so a viewer never loads a half-written snapshot.
#pragma once

#include <string>
#include <vector>

#include "core/state/particle_state.h"

namespace sg {

// Writes the grains of `v` at simulation time `time` (s) to `path`. `v` must be a host view
// (MemorySpace::Host); a device view is rejected with std::runtime_error. Zero grains give a valid,
// empty grid. Throws std::runtime_error on I/O failure.
void write_vtu(const std::string& path, const ParticleView& v, double time);

// Reads a file written by write_vtu(): positions, velocity, angular_velocity, radius, contacts, id
// and material, in the file's order; mass, force and torque are left 0. Stores the file's TimeValue
// (s) in `*time` when `time` is not null. This is a strict reader of our own layout, not a general
// VTK parser: anything else (other encodings, missing arrays, wrong types, a truncated file) throws
// std::runtime_error naming the file.
ParticleState read_vtu(const std::string& path, double* time = nullptr);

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
