#include "apps/sandglass/study_ranks.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#ifdef SANDGLASS_WITH_MPI
#include <mpi.h>
#endif

namespace sg::app {

namespace {

// The first of `names` set to a whole number, or `fallback`.
int env_int(std::initializer_list<const char*> names, int fallback) {
  for (const char* n : names)
    if (const char* v = std::getenv(n)) {
      char* end = nullptr;
      const long x = std::strtol(v, &end, 10);
      if (end != v && *end == '\0' && x >= 0 && x < (1L << 30)) return static_cast<int>(x);
    }
  return fallback;
}

}  // namespace

// OpenMPI's mpirun, MPICH's (Hydra) and Slurm's srun (inside a job step) set one of these in every
// rank's environment.
constexpr std::initializer_list<const char*> kLauncherSizes = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE",
                                                               "SLURM_STEP_NUM_TASKS"};

int launched_ranks() { return std::max(1, env_int(kLauncherSizes, 1)); }

#ifdef SANDGLASS_WITH_MPI

StudyRanks::StudyRanks() {
  if (env_int(kLauncherSizes, 0) == 0) return;  // not launched by mpirun: one process, no MPI
  int ready = 0;
  MPI_Initialized(&ready);
  if (!ready && MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("study: MPI_Init failed");
  mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;  // the ranks that share this host's memory (and its GPUs)
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_rank(local, &local_rank_);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

StudyRanks::~StudyRanks() {
  if (mpi_) MPI_Finalize();
}

std::vector<std::string> StudyRanks::gather(const std::string& mine) const {
  if (!mpi_) return {mine};
  // Point to point in pieces of at most 1 GiB: MPI counts are ints.
  constexpr long long kPiece = 1LL << 30;
  std::vector<std::string> all;
  if (rank_ != 0) {
    long long n = static_cast<long long>(mine.size());
    MPI_Send(&n, 1, MPI_LONG_LONG, 0, 0, MPI_COMM_WORLD);
    for (long long at = 0; at < n; at += kPiece)
      MPI_Send(mine.data() + at, static_cast<int>(std::min(kPiece, n - at)), MPI_CHAR, 0, 1, MPI_COMM_WORLD);
    return all;
  }
  all.push_back(mine);
  for (int r = 1; r < size_; ++r) {
    long long n = 0;
    MPI_Recv(&n, 1, MPI_LONG_LONG, r, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string bytes(static_cast<std::size_t>(n), '\0');
    for (long long at = 0; at < n; at += kPiece)
      MPI_Recv(bytes.data() + at, static_cast<int>(std::min(kPiece, n - at)), MPI_CHAR, r, 1, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
    all.push_back(std::move(bytes));
  }
  return all;
}

int StudyRanks::broadcast(int value) const {
  if (mpi_) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

void StudyRanks::abort(const std::string& what, int code) const {
  std::fprintf(stderr, "error: rank %d of %d: %s\n", rank_, size_, what.c_str());
  std::fflush(stderr);
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

#else  // a build without MPI

StudyRanks::StudyRanks() {
  if (const int n = launched_ranks(); n > 1)
    throw std::runtime_error("study: launched as one of " + std::to_string(n) +
                             " MPI ranks, but this sandglass was built without MPI: install libopenmpi-dev "
                             "(tools/bootstrap.sh does) and build again, or run `sandglass study` without mpirun");
}

StudyRanks::~StudyRanks() = default;

std::vector<std::string> StudyRanks::gather(const std::string& mine) const { return {mine}; }

int StudyRanks::broadcast(int value) const { return value; }

void StudyRanks::abort(const std::string& what, int code) const {
  std::fprintf(stderr, "error: %s\n", what.c_str());
  std::exit(code);
}

#endif

}  // namespace sg::app
