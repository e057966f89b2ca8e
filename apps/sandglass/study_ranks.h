// The processes of a study: one, or the ranks of an MPI job (`mpirun -n K sandglass study ...`). MPI is
// started only when the environment says that mpirun (OpenMPI, MPICH or Slurm's PMI) launched this
// process, so a plain `sandglass study` never touches MPI; a build without MPI (no libopenmpi-dev at
// configure time) that finds itself launched as several ranks refuses to run, since each rank would
// otherwise run the whole study into the same folder.
//
// Ranks exchange only results (bytes, core/study/replica_result.h): each sends its share to rank 0.
#pragma once

#include <string>
#include <vector>

namespace sg::app {

class StudyRanks {
 public:
  StudyRanks();   // MPI_Init where launched by mpirun; throws std::runtime_error where MPI is missing
  ~StudyRanks();  // MPI_Finalize
  StudyRanks(const StudyRanks&) = delete;
  StudyRanks& operator=(const StudyRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  int local_rank() const { return local_rank_; }  // among the ranks on this host: picks the GPU
  int local_size() const { return local_size_; }

  // Rank 0 gets every rank's bytes in rank order; the others get an empty list.
  std::vector<std::string> gather(const std::string& mine) const;
  // Rank 0's value on every rank.
  int broadcast(int value) const;
  // Ends every rank of the job at once (a failure on one rank would leave the others waiting in
  // gather()): prints "error: rank R of K: what" and exits with `code`.
  [[noreturn]] void abort(const std::string& what, int code) const;

 private:
  bool mpi_ = false;
  int rank_ = 0, size_ = 1, local_rank_ = 0, local_size_ = 1;
};

// The ranks mpirun (or srun) says this process has, from its environment: 1 when it was not launched
// as one of several.
int launched_ranks();

}  // namespace sg::app
