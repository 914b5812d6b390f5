#pragma once
// The few collective operations the time loop needs, as verbs over a communicator that is passed
// in: the world, any MPI communicator (mpi_communicator.hpp: several independent runs can share
// one mpirun), or a single rank without MPI, on which every verb is the identity. Every one of them
// is exact (integer or bitwise reductions, or data moved unchanged), so no result depends on the
// rank count (DESIGN.md §2).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "solver/particles/bytes.hpp"  // the messages' format

namespace screendem {

class Communicator {
 public:
  // The number of ranks of MPI_COMM_WORLD, 1 when MPI was not initialised (tests and benchmarks of
  // one rank).
  static int world_size();
  // This process's rank in MPI_COMM_WORLD, 0 when MPI was not initialised.
  static int world_rank();
  // MPI_COMM_WORLD (MPI_Init if needed: the executable's main owns the lifetime, see MpiSession).
  static Communicator world();
  // One rank and no MPI call: every verb is the identity.
  static Communicator single();
  // The world when MPI runs with several ranks, else single().
  static Communicator of_this_process();
  // Any MPI communicator by its Fortran handle (MPI_Comm_c2f; see mpi_communicator.hpp).
  static Communicator over(int fortran_handle);

  int rank() const { return rank_; }
  int size() const { return size_; }

  // Bitwise OR of the flags over all ranks.
  std::uint32_t any(std::uint32_t flags) const;
  // Element-wise integer sums over all ranks, in place.
  void sum(std::vector<std::int64_t>& values) const;
  std::int64_t sum(std::int64_t value) const;
  std::int64_t max(std::int64_t value) const;
  double max(double value) const;
  double min(double value) const;
  // Every rank's bytes, concatenated in rank order, on every rank.
  std::vector<std::byte> all_gather(const std::vector<std::byte>& mine) const;
  // Every rank's bytes on rank 0, concatenated in rank order (empty elsewhere).
  std::vector<std::byte> gather(const std::vector<std::byte>& mine) const;
  // outgoing[r] goes to rank r; returns what each rank sent here, concatenated in rank order.
  std::vector<std::byte> exchange(const std::vector<std::vector<std::byte>>& outgoing) const;
  // Sends to the lower and upper neighbour (rank - 1, rank + 1; none at the ends, or with around
  // the ends' each other's: a periodic x, the last rank below rank 0) and receives from them in
  // the same call, into from_lower and from_upper (resized; their capacity is reused, so a call
  // every step does not allocate once the messages have their size). On two ranks around, both
  // neighbours are the other rank: its to_upper arrives in from_lower, its to_lower in from_upper.
  void swap_with_neighbours(const std::vector<std::byte>& to_lower,
                            const std::vector<std::byte>& to_upper,
                            std::vector<std::byte>& from_lower, std::vector<std::byte>& from_upper,
                            bool around = false) const;
  // Rank 0's bytes on every rank.
  void broadcast(std::vector<std::byte>& bytes) const;

 private:
  Communicator(int handle, int rank, int size) : handle_(handle), rank_(rank), size_(size) {}
  bool single_rank() const { return handle_ == no_mpi; }
  static constexpr int no_mpi = -1;
  int handle_ = no_mpi;  // the MPI communicator's Fortran handle, or no_mpi
  int rank_ = 0, size_ = 1;
};

// MPI_Init in the constructor, MPI_Finalize in the destructor (only if this session initialised).
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 private:
  bool initialised_here_ = false;
};

}  // namespace screendem
