#include "core/io/particles_csv.h"

#include <algorithm>
#include <charconv>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "core/io/atomic_file.h"

namespace sg {

namespace {

// Appends `value` with 17 significant digits (%.17g without the locale), then `sep`.
char* put_double(char* out, char* end, double value, char sep) {
  out = std::to_chars(out, end, value, std::chars_format::general, 17).ptr;
  *out++ = sep;
  return out;
}

}  // namespace

void write_particles_csv(const std::string& path, const ParticleView& v) {
  if (v.space != MemorySpace::Host)
    throw std::runtime_error("cannot write '" + path + "': particle view is in device memory");

  // Row order: increasing id (ties, which a valid state has none of, keep the backend's order).
  std::vector<std::size_t> order(v.count);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&v](std::size_t a, std::size_t b) { return v.id[a] < v.id[b]; });

  AtomicFile file(path);
  std::ostream& os = file.stream();
  os << "id,x,y,z,vx,vy,vz,wx,wy,wz,radius\n";

  // One row: an int32 (≤ 11 chars) and 10 doubles (≤ 24 chars each: sign, 17 digits, point,
  // exponent "e-308"), each with its separator; 512 bytes leave ample room.
  char row[512];
  for (std::size_t i : order) {
    char* const end = row + sizeof row;
    char* p = std::to_chars(row, end, v.id[i]).ptr;
    *p++ = ',';
    for (const double* column : {v.x, v.y, v.z, v.vx, v.vy, v.vz, v.wx, v.wy, v.wz})
      p = put_double(p, end, column[i], ',');
    p = put_double(p, end, v.radius[i], '\n');
    os.write(row, p - row);
  }

  file.commit();
}

}  // namespace sg
