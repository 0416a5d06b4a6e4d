// A thin communicator over MPI for sphsolve's domain decomposition (docs/mpi.md). Built without
// MPI (or run without a launcher) it is a one-rank communicator whose collectives are the
// identity, so the serial code path makes no MPI call at all. Every call that communicates
// adds its wall time, bytes and messages to counters shared by all copies of the communicator:
// the communication share that the scaling table and model of docs/mpi.md are made from.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

namespace sph {

struct CommStats {
  double seconds = 0;           ///< wall time spent in communication calls (waits included)
  std::uint64_t bytes = 0;      ///< bytes this rank sent
  std::uint64_t messages = 0;   ///< point-to-point messages this rank sent
  std::uint64_t reductions = 0; ///< collective reductions / gathers / broadcasts
};

class Comm {
public:
  /// One rank, no MPI.
  Comm();
  /// MPI_COMM_WORLD when MPI was initialised (MpiSession under a launcher), else one rank.
  static Comm world();
  /// True when this build can run on several ranks.
  static bool built_with_mpi();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  enum class Op { sum, min, max };
  void allreduce(double* v, int n, Op op) const;
  void allreduce(std::uint64_t* v, int n, Op op) const;
  double sum(double v) const { return reduce1(v, Op::sum); }
  double min(double v) const { return reduce1(v, Op::min); }
  double max(double v) const { return reduce1(v, Op::max); }
  std::uint64_t sum(std::uint64_t v) const;
  bool any(bool v) const;

  /// Each rank sends send[r] to rank r (empty ones are not sent) and returns what it got
  /// from every rank (sizes exchanged first).
  std::vector<std::vector<char>> exchange(const std::vector<std::vector<char>>& send) const;
  /// As exchange(), with the receive sizes known (recv[r] already sized).
  void exchange_known(const std::vector<std::vector<char>>& send,
                      std::vector<std::vector<char>>& recv) const;
  /// Everyone's buffer, in rank order, on every rank.
  std::vector<std::vector<char>> allgather(const std::vector<char>& mine) const;
  /// Everyone's buffer on rank 0 (empty elsewhere).
  std::vector<std::vector<char>> gather(const std::vector<char>& mine) const;
  void broadcast(void* data, std::uint64_t bytes, int root = 0) const;
  void barrier() const;
  [[noreturn]] void abort(int code) const;

  /// The MPI communicator's bits (an MPI_Comm), for a library that takes one (HDF5's MPI-IO
  /// driver); 0 on one rank without MPI.
  std::intptr_t native_handle() const { return handle_; }

  const CommStats& stats() const { return *stats_; }
  void reset_stats() const { *stats_ = CommStats{}; }

private:
  double reduce1(double v, Op op) const {
    allreduce(&v, 1, op);
    return v;
  }
  std::intptr_t handle_ = 0;
  int rank_ = 0, size_ = 1;
  std::shared_ptr<CommStats> stats_;
};

/// MPI_Init / MPI_Finalize for a tool's main(). MPI is started only under a launcher
/// (mpirun / srun set their rank variables), so a plain `sphsolve ...` never touches MPI.
class MpiSession {
public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }

private:
  bool active_ = false;
};

} // namespace sph
