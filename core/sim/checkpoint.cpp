#include "core/sim/checkpoint.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/io/atomic_file.h"
#include "core/io/byte_stream.h"
#include "core/version.h"

namespace sg {

namespace {
constexpr char kMagic[] = "SGCHECKPOINT";  // 12 bytes, no terminator in the file
constexpr std::size_t kMagicSize = sizeof kMagic - 1;
constexpr std::uint32_t kFormat = 1;
constexpr std::size_t kHeadSize = kMagicSize + sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t);

std::uint64_t fnv1a64(const char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 0x100000001b3ULL;
  return h;
}
}  // namespace

void write_checkpoint(const std::string& path, CheckpointRecipe recipe, Simulation& sim,
                      const std::vector<const RunOutput*>& outputs) {
  recipe.step = sim.steps();
  recipe.time = static_cast<double>(sim.steps()) * sim.scene().dt;
  ByteWriter state, out_state, payload;
  try {
    sim.save_state(state);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": no checkpoint: " + e.what());
  }
  out_state.put<std::uint64_t>(outputs.size());
  for (const RunOutput* o : outputs) o->save_state(out_state);
  payload.put(recipe.build), payload.put(recipe.scene_source), payload.put(recipe.scene_text);
  payload.put(recipe.run_flags), payload.put(recipe.step), payload.put(recipe.time), payload.put(recipe.wall_seconds);
  payload.put(state.bytes()), payload.put(out_state.bytes());
  const std::string& p = payload.bytes();
  ByteWriter head;
  head.bytes().append(kMagic, kMagicSize);
  head.put(kFormat), head.put<std::uint64_t>(p.size()), head.put(fnv1a64(p.data(), p.size()));
  write_file_atomically(path, head.bytes() + p);
}

Checkpoint read_checkpoint(const std::string& path) {
  std::string bytes;
  if (!read_whole_file(path, bytes))
    throw std::runtime_error(path + ": cannot read the checkpoint: " + std::strerror(errno));
  if (bytes.size() < kHeadSize || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0)
    throw std::runtime_error(path + ": not a Sandglass checkpoint (it does not start with " + kMagic + ")");
  ByteReader head(bytes, "checkpoint " + path, kMagicSize);
  std::uint32_t format = 0;
  std::uint64_t size = 0, hash = 0;
  head.get(format), head.get(size), head.get(hash);
  if (format != kFormat)
    throw std::runtime_error(path + ": checkpoint format " + std::to_string(format) + "; this build reads format " +
                             std::to_string(kFormat));
  if (size != bytes.size() - kHeadSize)
    throw std::runtime_error(path + ": the checkpoint is cut short or padded (" + std::to_string(bytes.size()) +
                             " bytes, its header says " + std::to_string(size + kHeadSize) + ")");
  if (fnv1a64(bytes.data() + kHeadSize, size) != hash)
    throw std::runtime_error(path + ": the checkpoint is corrupt (its hash does not match its content)");
  Checkpoint c;
  c.path = path;
  ByteReader in(bytes, "checkpoint " + path, kHeadSize);
  CheckpointRecipe& r = c.recipe;
  in.get(r.build), in.get(r.scene_source), in.get(r.scene_text), in.get(r.run_flags), in.get(r.step), in.get(r.time);
  in.get(r.wall_seconds);
  in.get(c.simulation_state), in.get(c.output_state);
  if (!in.done()) in.fail("holds more than a checkpoint");
  if (r.build != sandglass_version())
    throw std::runtime_error(path + ": the checkpoint was written by Sandglass " + r.build + "; this is Sandglass " +
                             sandglass_version() +
                             ", which cannot continue it (run it with that build, or start again)");
  return c;
}

void restore_checkpoint(const Checkpoint& c, Simulation& sim, const std::vector<RunOutput*>& outputs) {
  ByteReader state(c.simulation_state, "checkpoint " + c.path);
  sim.restore_state(state);
  if (!state.done()) state.fail("holds more than the state of this run");
  ByteReader out_state(c.output_state, "checkpoint " + c.path + " (outputs)");
  std::uint64_t n = 0;
  out_state.get(n);
  out_state.expect(n, outputs.size(), "outputs");
  for (RunOutput* o : outputs) o->restore_state(out_state);
  if (!out_state.done()) out_state.fail("holds more than the outputs of this run");
}

}  // namespace sg
