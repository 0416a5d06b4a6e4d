#include "common/parallel/comm.hpp"

#include "common/core/error.hpp"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#ifdef SPH_HAVE_MPI
#define OMPI_SKIP_MPICXX 1 // the C API only (no deprecated C++ bindings to link)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace sph {

namespace {
struct Timer { // adds the wall time of a scope to the counters
  CommStats& s;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  ~Timer() {
    s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

#ifdef SPH_HAVE_MPI
bool g_mpi_on = false;

// MPI_Comm is a pointer in Open MPI and an int in MPICH: stored as its bytes.
static_assert(sizeof(MPI_Comm) <= sizeof(std::intptr_t));
MPI_Comm to_mpi(std::intptr_t h) {
  MPI_Comm c;
  std::memcpy(&c, &h, sizeof c);
  return c;
}
std::intptr_t from_mpi(MPI_Comm c) {
  std::intptr_t h = 0;
  std::memcpy(&h, &c, sizeof c);
  return h;
}
MPI_Op to_op(Comm::Op op) {
  return op == Comm::Op::sum ? MPI_SUM : op == Comm::Op::min ? MPI_MIN : MPI_MAX;
}
void check_count(std::uint64_t n) {
  if (n > std::uint64_t(std::numeric_limits<int>::max()))
    throw RuntimeFailure("one MPI message would exceed 2 GiB (" + std::to_string(n) +
                         " bytes); run on more ranks");
}
#endif
} // namespace

Comm::Comm() : stats_(std::make_shared<CommStats>()) {}

bool Comm::built_with_mpi() {
#ifdef SPH_HAVE_MPI
  return true;
#else
  return false;
#endif
}

Comm Comm::world() {
  Comm c;
#ifdef SPH_HAVE_MPI
  if (g_mpi_on) {
    c.handle_ = from_mpi(MPI_COMM_WORLD);
    MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  }
#endif
  return c;
}

namespace {
#ifdef SPH_HAVE_MPI
void allreduce_in_place(void* v, int n, MPI_Datatype t, Comm::Op op, std::intptr_t h,
                        CommStats& st) {
  Timer timer{st};
  ++st.reductions;
  MPI_Allreduce(MPI_IN_PLACE, v, n, t, to_op(op), to_mpi(h));
}
#endif
} // namespace

void Comm::allreduce(double* v, int n, Op op) const {
  if (size_ == 1) return;
#ifdef SPH_HAVE_MPI
  allreduce_in_place(v, n, MPI_DOUBLE, op, handle_, *stats_);
#else
  (void)v, (void)n, (void)op;
#endif
}

void Comm::allreduce(std::uint64_t* v, int n, Op op) const {
  if (size_ == 1) return;
#ifdef SPH_HAVE_MPI
  allreduce_in_place(v, n, MPI_UINT64_T, op, handle_, *stats_);
#else
  (void)v, (void)n, (void)op;
#endif
}

std::uint64_t Comm::sum(std::uint64_t v) const {
  allreduce(&v, 1, Op::sum);
  return v;
}

bool Comm::any(bool v) const {
  std::uint64_t x = v ? 1 : 0;
  allreduce(&x, 1, Op::max);
  return x != 0;
}

std::vector<std::vector<char>> Comm::exchange(const std::vector<std::vector<char>>& send) const {
  std::vector<std::vector<char>> recv(size_);
  if (size_ == 1) {
    recv[0] = send[0];
    return recv;
  }
#ifdef SPH_HAVE_MPI
  std::vector<std::uint64_t> out(size_), in(size_);
  for (int r = 0; r < size_; ++r)
    out[r] = send[r].size();
  {
    Timer t{*stats_};
    ++stats_->reductions;
    MPI_Alltoall(out.data(), 1, MPI_UINT64_T, in.data(), 1, MPI_UINT64_T, to_mpi(handle_));
  }
  for (int r = 0; r < size_; ++r)
    recv[r].resize(in[r]);
  exchange_known(send, recv);
#endif
  return recv;
}

void Comm::exchange_known(const std::vector<std::vector<char>>& send,
                          std::vector<std::vector<char>>& recv) const {
  if (size_ == 1) {
    recv[0] = send[0];
    return;
  }
#ifdef SPH_HAVE_MPI
  Timer t{*stats_};
  std::vector<MPI_Request> req;
  req.reserve(2 * size_);
  for (int r = 0; r < size_; ++r) {
    if (r == rank_ || recv[r].empty()) continue;
    check_count(recv[r].size());
    req.emplace_back();
    MPI_Irecv(recv[r].data(), int(recv[r].size()), MPI_BYTE, r, 7, to_mpi(handle_), &req.back());
  }
  for (int r = 0; r < size_; ++r) {
    if (r == rank_ || send[r].empty()) continue;
    check_count(send[r].size());
    req.emplace_back();
    MPI_Isend(send[r].data(), int(send[r].size()), MPI_BYTE, r, 7, to_mpi(handle_), &req.back());
    stats_->bytes += send[r].size();
    ++stats_->messages;
  }
  if (!send[rank_].empty()) recv[rank_] = send[rank_];
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
#endif
}

std::vector<std::vector<char>> Comm::allgather(const std::vector<char>& mine) const {
  std::vector<std::vector<char>> all(size_);
  if (size_ == 1) {
    all[0] = mine;
    return all;
  }
#ifdef SPH_HAVE_MPI
  Timer t{*stats_};
  ++stats_->reductions;
  check_count(mine.size());
  int n = int(mine.size());
  std::vector<int> counts(size_), displs(size_);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, to_mpi(handle_));
  std::uint64_t total = 0;
  for (int r = 0; r < size_; ++r)
    displs[r] = int(total), total += std::uint64_t(counts[r]);
  check_count(total);
  std::vector<char> buf(total);
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, buf.data(), counts.data(), displs.data(), MPI_BYTE,
                 to_mpi(handle_));
  stats_->bytes += mine.size() * std::uint64_t(size_ - 1);
  for (int r = 0; r < size_; ++r)
    all[r].assign(buf.begin() + displs[r], buf.begin() + displs[r] + counts[r]);
#endif
  return all;
}

std::vector<std::vector<char>> Comm::gather(const std::vector<char>& mine) const {
  std::vector<std::vector<char>> all(rank_ == 0 ? size_ : 0);
  if (size_ == 1) {
    all[0] = mine;
    return all;
  }
#ifdef SPH_HAVE_MPI
  // Rank by rank, so that no single message (or displacement) needs more than 2 GiB.
  Timer t{*stats_};
  ++stats_->reductions;
  std::uint64_t n = mine.size();
  std::vector<std::uint64_t> counts(size_);
  MPI_Gather(&n, 1, MPI_UINT64_T, counts.data(), 1, MPI_UINT64_T, 0, to_mpi(handle_));
  if (rank_ == 0) {
    all[0] = mine;
    for (int r = 1; r < size_; ++r) {
      all[r].resize(counts[r]);
      check_count(counts[r]);
      MPI_Recv(all[r].data(), int(counts[r]), MPI_BYTE, r, 9, to_mpi(handle_), MPI_STATUS_IGNORE);
    }
  } else {
    check_count(n);
    MPI_Send(mine.data(), int(n), MPI_BYTE, 0, 9, to_mpi(handle_));
    stats_->bytes += n;
    ++stats_->messages;
  }
#endif
  return all;
}

void Comm::broadcast(void* data, std::uint64_t bytes, int root) const {
  if (size_ == 1) return;
#ifdef SPH_HAVE_MPI
  Timer t{*stats_};
  ++stats_->reductions;
  check_count(bytes);
  MPI_Bcast(data, int(bytes), MPI_BYTE, root, to_mpi(handle_));
#else
  (void)data, (void)bytes, (void)root;
#endif
}

void Comm::barrier() const {
  if (size_ == 1) return;
#ifdef SPH_HAVE_MPI
  Timer t{*stats_};
  MPI_Barrier(to_mpi(handle_));
#endif
}

void Comm::abort(int code) const {
#ifdef SPH_HAVE_MPI
  if (size_ > 1) MPI_Abort(to_mpi(handle_), code);
#endif
  std::exit(code);
}

MpiSession::MpiSession(int& argc, char**& argv) {
#ifdef SPH_HAVE_MPI
  // Launchers announce themselves through their rank variables (Open MPI, PMIx, MPICH/Slurm).
  const char* vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"};
  bool launched = false;
  for (const char* v : vars)
    launched |= std::getenv(v) != nullptr;
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  g_mpi_on = true;
#else
  (void)argc, (void)argv;
#endif
}

MpiSession::~MpiSession() {
#ifdef SPH_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

} // namespace sph
