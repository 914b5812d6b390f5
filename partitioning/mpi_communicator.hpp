#pragma once
// A Communicator over any MPI communicator (a split of the world for an ensemble of runs sharing
// one mpirun, or the world itself); the only header of the parallel layer that needs mpi.h.

#include <mpi.h>

#include "partitioning/communicator.hpp"

namespace screendem {

inline Communicator communicator_over(MPI_Comm comm) {
  return Communicator::over(static_cast<int>(MPI_Comm_c2f(comm)));
}

}  // namespace screendem
