#include "core/sim/checkpoint.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/io/atomic_file.h"
#include "core/io/byte_stream.h"
#include "core/version.h"

namespace sg {

namespace {
constexpr char kMagic[] = "SGCHECKPOINT";  // 12 bytes, no terminator in the file
constexpr std::size_t kMagicSize = sizeof kMagic - 1;
constexpr std::uint32_t kFormat = 2;  // 2: the run's identity and dt in the recipe
constexpr std::size_t kHeadSize = kMagicSize + sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t);

// The libFuzzer build's coverage feedback skips the hash: a comparison per byte of the file, which
// tells the fuzzer nothing and took half of fuzz_checkpoint's time.
#if defined(__clang__)
#define SG_NO_COVERAGE __attribute__((no_sanitize("coverage")))
#else
#define SG_NO_COVERAGE
#endif
SG_NO_COVERAGE std::uint64_t fnv1a64(const char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 0x100000001b3ULL;
  return h;
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

std::string number(double v) {
  char t[40];
  std::snprintf(t, sizeof t, "%.9g", v);
  return t;
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string cut_or_padded(std::uint64_t file_size, std::uint64_t payload) {
  return "the checkpoint is cut short or padded (" + std::to_string(file_size) + " bytes, its header says " +
         std::to_string(payload) + " + " + std::to_string(kHeadSize) + ")";
}

// The file's bytes, read no further than its header says and its size allows: a device or FIFO is
// refused before a byte is read, so that a link to /dev/zero cannot fill the memory.
std::string read_bounded(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) refuse(path, std::string("cannot read the checkpoint: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    refuse(path, std::string("is ") + kind_of(st.st_mode) + ", not a checkpoint file (a regular file is allowed)");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) refuse(path, std::string("cannot read the checkpoint: ") + std::strerror(errno));
  std::string bytes;
  try {
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) refuse(path, "is not a regular file (it changed while read)");
    const auto file_size = static_cast<std::uint64_t>(st.st_size);
    const auto read_into = [&](std::size_t at, std::size_t n) {
      bytes.resize(at + n);
      std::size_t got = 0;
      while (got < n) {
        const ssize_t r = ::pread(fd, &bytes[at + got], n - got, static_cast<off_t>(at + got));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) refuse(path, std::string("cannot read the checkpoint: ") + std::strerror(errno));
        if (r == 0) break;
        got += static_cast<std::size_t>(r);
      }
      bytes.resize(at + got);
    };
    read_into(0, static_cast<std::size_t>(std::min<std::uint64_t>(file_size, kHeadSize)));
    if (bytes.size() >= kHeadSize && bytes.compare(0, kMagicSize, kMagic, kMagicSize) == 0) {
      std::uint64_t size = 0;
      std::memcpy(&size, bytes.data() + kMagicSize + sizeof(std::uint32_t), sizeof size);
      // The header's length must be the file's: nothing more is read than both allow.
      if (size != file_size - kHeadSize) refuse(path, cut_or_padded(file_size, size));
      read_into(kHeadSize, static_cast<std::size_t>(size));
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return bytes;
}

// The step of a Simulation::save_state(): after its 4-byte tag.
std::uint64_t state_step(const std::string& state, const std::string& path) {
  ByteReader in(state, "checkpoint " + path + " (state)");
  std::uint32_t tag = 0;
  std::uint64_t step = 0;
  in.get(tag), in.get(step);
  return step;
}

// The recipe's numbers against each other and the state's step.
void check_recipe(const Checkpoint& c) {
  const CheckpointRecipe& r = c.recipe;
  if (!(r.dt > 0) || !std::isfinite(r.dt)) refuse(c.path, "the checkpoint's time step dt = " + number(r.dt) + " s");
  if (r.time != static_cast<double>(r.step) * r.dt)
    refuse(c.path, "the checkpoint's time t = " + number(r.time) + " s is not its step " + std::to_string(r.step) +
                       " × dt = " + number(static_cast<double>(r.step) * r.dt) + " s (an edited checkpoint)");
  if (!(r.wall_seconds >= 0) || !std::isfinite(r.wall_seconds))
    refuse(c.path, "the checkpoint's wall time is " + number(r.wall_seconds) + " s");
  const std::uint64_t step = state_step(c.simulation_state, c.path);
  if (step != r.step)
    refuse(c.path, "the checkpoint's header says step " + std::to_string(r.step) + " and its state step " +
                       std::to_string(step) + " (an edited checkpoint)");
}
}  // namespace

void write_checkpoint(const std::string& path, CheckpointRecipe recipe, Simulation& sim,
                      const std::vector<const RunOutput*>& outputs) {
  recipe.step = sim.steps();
  recipe.dt = sim.scene().dt;
  recipe.time = static_cast<double>(sim.steps()) * recipe.dt;
  ByteWriter state, out_state;
  try {
    sim.save_state(state);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": no checkpoint: " + e.what());
  }
  out_state.put<std::uint64_t>(outputs.size());
  for (const RunOutput* o : outputs) o->save_state(out_state);
  Checkpoint c;
  c.recipe = std::move(recipe), c.simulation_state = std::move(state.bytes()),
  c.output_state = std::move(out_state.bytes());
  write_file_atomically(path, checkpoint_bytes(c));
}

std::string checkpoint_bytes(const Checkpoint& c) {
  const CheckpointRecipe& r = c.recipe;
  ByteWriter payload;
  payload.put(r.build), payload.put(r.scene_source), payload.put(r.scene_text), payload.put(r.run_flags);
  payload.put(r.run_id), payload.put(r.step), payload.put(r.time), payload.put(r.dt), payload.put(r.wall_seconds);
  payload.put(c.simulation_state), payload.put(c.output_state);
  ByteWriter file;
  file.bytes().append(kMagic, kMagicSize);
  file.put(kFormat), file.put<std::uint64_t>(0), file.put<std::uint64_t>(0);
  file.bytes() += payload.bytes();
  seal_checkpoint(file.bytes());
  return file.bytes();
}

void seal_checkpoint(std::string& bytes) {
  if (bytes.size() < kHeadSize) return;
  const std::uint64_t size = bytes.size() - kHeadSize, hash = fnv1a64(bytes.data() + kHeadSize, size);
  std::memcpy(&bytes[kMagicSize + sizeof(std::uint32_t)], &size, sizeof size);
  std::memcpy(&bytes[kMagicSize + sizeof(std::uint32_t) + sizeof size], &hash, sizeof hash);
}

Checkpoint read_checkpoint(const std::string& path) { return read_checkpoint_bytes(read_bounded(path), path); }

Checkpoint read_checkpoint_bytes(const std::string& bytes, const std::string& path) {
  if (bytes.size() < kHeadSize || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0)
    refuse(path, std::string("not a Sandglass checkpoint (it does not start with ") + kMagic + ")");
  ByteReader head(bytes, "checkpoint " + path, kMagicSize);
  std::uint32_t format = 0;
  std::uint64_t size = 0, hash = 0;
  head.get(format), head.get(size), head.get(hash);
  if (format != kFormat)
    refuse(path,
           "checkpoint format " + std::to_string(format) + "; this build reads format " + std::to_string(kFormat));
  if (size != bytes.size() - kHeadSize) refuse(path, cut_or_padded(bytes.size(), size));
  if (fnv1a64(bytes.data() + kHeadSize, size) != hash)
    refuse(path, "the checkpoint is corrupt (its hash does not match its content)");
  Checkpoint c;
  c.path = path;
  ByteReader in(bytes, "checkpoint " + path, kHeadSize);
  CheckpointRecipe& r = c.recipe;
  in.get(r.build);
  // The build first: a checkpoint of another build may lay out the rest otherwise.
  if (r.build != sandglass_version())
    refuse(path, "the checkpoint was written by Sandglass " + r.build + "; this is Sandglass " + sandglass_version() +
                     ", which cannot continue it (run it with that build, or start again)");
  in.get(r.scene_source), in.get(r.scene_text), in.get(r.run_flags), in.get(r.run_id);
  in.get(r.step), in.get(r.time), in.get(r.dt), in.get(r.wall_seconds);
  in.get(c.simulation_state), in.get(c.output_state);
  if (!in.done()) in.fail("holds more than a checkpoint");
  check_recipe(c);
  return c;
}

void restore_checkpoint(const Checkpoint& c, Simulation& sim, const std::vector<RunOutput*>& outputs) {
  const double dt = sim.scene().dt, end = sim.scene().end_time;
  if (c.recipe.dt != dt)
    refuse(c.path, "the checkpoint's time step dt = " + number(c.recipe.dt) + " s is not its scene's, " + number(dt) +
                       " s (an edited checkpoint, or another scene)");
  if (c.recipe.time > end + 0.5 * dt)
    refuse(c.path,
           "the checkpoint is at t = " + number(c.recipe.time) + " s, past the run's end at " + number(end) + " s");
  ByteReader state(c.simulation_state, "checkpoint " + c.path);
  sim.restore_state(state);
  if (!state.done()) state.fail("holds more than the state of this run");
  if (std::abs(sim.backend().time() - c.recipe.time) > 0.01 * dt)
    refuse(c.path, "the checkpoint's backend is at t = " + number(sim.backend().time()) + " s, its header at " +
                       number(c.recipe.time) + " s (an edited checkpoint)");
  ByteReader out_state(c.output_state, "checkpoint " + c.path + " (outputs)");
  std::uint64_t n = 0;
  out_state.get(n);
  out_state.expect(n, outputs.size(), "outputs");
  for (RunOutput* o : outputs) o->restore_state(out_state);
  if (!out_state.done()) out_state.fail("holds more than the outputs of this run");
}

}  // namespace sg
