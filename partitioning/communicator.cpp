#include "partitioning/communicator.hpp"

#include <mpi.h>

#include <algorithm>
#include <stdexcept>

namespace screendem {
namespace {

int initialised() {
  int flag = 0;
  MPI_Initialized(&flag);
  return flag;
}

std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) d[r] = d[r - 1] + counts[r - 1];
  return d;
}

MPI_Comm comm_of(int handle) {
  return MPI_Comm_f2c(static_cast<MPI_Fint>(handle));
}

int byte_count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT32_MAX))
    throw std::runtime_error("a message above 2 GB between ranks");
  return static_cast<int>(n);
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!initialised()) {
    MPI_Init(&argc, &argv);
    initialised_here_ = true;
  }
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (initialised_here_ && !finalized) MPI_Finalize();
}

int Communicator::world_size() {
  if (!initialised()) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

int Communicator::world_rank() {
  if (!initialised()) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

Communicator Communicator::world() {
  if (!initialised()) MPI_Init(nullptr, nullptr);
  return over(static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD)));
}

Communicator Communicator::single() {
  return Communicator(no_mpi, 0, 1);
}

Communicator Communicator::of_this_process() {
  return world_size() > 1 ? world() : single();
}

Communicator Communicator::over(int fortran_handle) {
  const MPI_Comm comm = MPI_Comm_f2c(static_cast<MPI_Fint>(fortran_handle));
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  return Communicator(fortran_handle, rank, size);
}

std::uint32_t Communicator::any(std::uint32_t flags) const {
  if (single_rank()) return flags;
  std::uint32_t all = 0;
  MPI_Allreduce(&flags, &all, 1, MPI_UINT32_T, MPI_BOR, comm_of(handle_));
  return all;
}

void Communicator::sum(std::vector<std::int64_t>& values) const {
  if (single_rank()) return;
  MPI_Allreduce(MPI_IN_PLACE, values.data(), byte_count(values.size()), MPI_INT64_T, MPI_SUM,
                comm_of(handle_));
}

std::int64_t Communicator::sum(std::int64_t value) const {
  if (single_rank()) return value;
  std::int64_t all = 0;
  MPI_Allreduce(&value, &all, 1, MPI_INT64_T, MPI_SUM, comm_of(handle_));
  return all;
}

std::int64_t Communicator::max(std::int64_t value) const {
  if (single_rank()) return value;
  std::int64_t all = 0;
  MPI_Allreduce(&value, &all, 1, MPI_INT64_T, MPI_MAX, comm_of(handle_));
  return all;
}

double Communicator::max(double value) const {
  if (single_rank()) return value;
  double all = 0;
  MPI_Allreduce(&value, &all, 1, MPI_DOUBLE, MPI_MAX, comm_of(handle_));
  return all;
}

double Communicator::min(double value) const {
  if (single_rank()) return value;
  double all = 0;
  MPI_Allreduce(&value, &all, 1, MPI_DOUBLE, MPI_MIN, comm_of(handle_));
  return all;
}

std::vector<std::byte> Communicator::all_gather(const std::vector<std::byte>& mine) const {
  if (single_rank()) return mine;
  const int count = byte_count(mine.size());
  std::vector<int> counts(size_);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_of(handle_));
  const auto offsets = displacements(counts);
  std::vector<std::byte> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE,
                 comm_of(handle_));
  return all;
}

std::vector<std::byte> Communicator::gather(const std::vector<std::byte>& mine) const {
  if (single_rank()) return mine;
  const int count = byte_count(mine.size());
  std::vector<int> counts(size_);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_of(handle_));
  std::vector<std::byte> all;
  std::vector<int> offsets(size_, 0);
  if (rank_ == 0) {
    offsets = displacements(counts);
    all.resize(static_cast<std::size_t>(offsets.back() + counts.back()));
  }
  MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, 0,
              comm_of(handle_));
  return all;
}

std::vector<std::byte> Communicator::exchange(
    const std::vector<std::vector<std::byte>>& outgoing) const {
  if (single_rank()) return outgoing.front();
  std::vector<int> send_counts(size_), receive_counts(size_);
  std::vector<std::byte> send;
  for (int r = 0; r < size_; ++r) {
    send_counts[r] = byte_count(outgoing[r].size());
    send.insert(send.end(), outgoing[r].begin(), outgoing[r].end());
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, comm_of(handle_));
  const auto send_offsets = displacements(send_counts);
  const auto receive_offsets = displacements(receive_counts);
  std::vector<std::byte> received(
      static_cast<std::size_t>(receive_offsets.back() + receive_counts.back()));
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_BYTE, received.data(),
                receive_counts.data(), receive_offsets.data(), MPI_BYTE, comm_of(handle_));
  return received;
}

void Communicator::swap_with_neighbours(const std::vector<std::byte>& to_lower,
                                        const std::vector<std::byte>& to_upper,
                                        std::vector<std::byte>& from_lower,
                                        std::vector<std::byte>& from_upper, bool around) const {
  if (single_rank()) {  // no neighbours
    from_lower.clear();
    from_upper.clear();
    return;
  }
  const int lower = rank_ > 0 ? rank_ - 1 : around ? size_ - 1 : MPI_PROC_NULL;
  const int upper = rank_ + 1 < size_ ? rank_ + 1 : around ? 0 : MPI_PROC_NULL;
  // sizes first, then the data
  int send_sizes[2] = {byte_count(to_lower.size()), byte_count(to_upper.size())};
  int receive_sizes[2] = {0, 0};
  MPI_Request requests[4];
  MPI_Irecv(&receive_sizes[0], 1, MPI_INT, lower, 1, comm_of(handle_), &requests[0]);
  MPI_Irecv(&receive_sizes[1], 1, MPI_INT, upper, 0, comm_of(handle_), &requests[1]);
  MPI_Isend(&send_sizes[0], 1, MPI_INT, lower, 0, comm_of(handle_), &requests[2]);
  MPI_Isend(&send_sizes[1], 1, MPI_INT, upper, 1, comm_of(handle_), &requests[3]);
  MPI_Waitall(4, requests, MPI_STATUSES_IGNORE);
  from_lower.resize(static_cast<std::size_t>(receive_sizes[0]));
  from_upper.resize(static_cast<std::size_t>(receive_sizes[1]));
  MPI_Irecv(from_lower.data(), receive_sizes[0], MPI_BYTE, lower, 3, comm_of(handle_),
            &requests[0]);
  MPI_Irecv(from_upper.data(), receive_sizes[1], MPI_BYTE, upper, 2, comm_of(handle_),
            &requests[1]);
  MPI_Isend(to_lower.data(), send_sizes[0], MPI_BYTE, lower, 2, comm_of(handle_), &requests[2]);
  MPI_Isend(to_upper.data(), send_sizes[1], MPI_BYTE, upper, 3, comm_of(handle_), &requests[3]);
  MPI_Waitall(4, requests, MPI_STATUSES_IGNORE);
}

void Communicator::broadcast(std::vector<std::byte>& bytes) const {
  if (single_rank()) return;
  std::uint64_t n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm_of(handle_));
  bytes.resize(n);
  MPI_Bcast(bytes.data(), byte_count(n), MPI_BYTE, 0, comm_of(handle_));
}

}  // namespace screendem
