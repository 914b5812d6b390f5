#pragma once
// particles.h5 + particles.xdmf (DESIGN.md §4): every snapshot all ranks write one group
// /step_NNNNNNNN collectively (parallel HDF5 through MPI-IO, each rank its rows from an exclusive
// scan of the counts, no gather), in the lab frame, chunked and optionally compressed. Rank 0
// then rewrites particles.xdmf (XDMF 3, a temporal collection of Polyvertex grids with their
// connectivity), so a run that stops early is still viewable.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "solver/particles/particle_store.hpp"

namespace screendem {

// Deck frame to lab frame: x along the deck inclined by alpha, sloping down toward the discharge.
struct LabFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: the deck axes in the lab
  static LabFrame of_inclination(double alpha_radians);
  Eigen::Vector3d operator()(const Eigen::Vector3d& deck) const { return rotation * deck; }
};

class SnapshotWriter {
 public:
  // compression: deflate level 0 (none) .. 9.
  SnapshotWriter(std::filesystem::path directory, int compression, LabFrame frame);

  // Collective over all ranks: writes the owned particles of p at time t. Per particle in storage
  // order: orientation, the unit quaternion (w, x, y, z) of its clump, deck frame (identity for
  // free spheres; empty: all identity), written in the lab frame; clump, its clump's number, the
  // same on any rank count (`body`; 0: a free sphere; empty: all 0).
  void write(double t, std::int64_t step, const ParticleStore& p,
             const std::vector<Eigen::Vector4d>& orientation = {},
             const std::vector<std::uint64_t>& clump = {});
  std::size_t snapshots() const { return steps_.size(); }

 private:
  void write_xdmf() const;

  struct Written {
    double t;
    std::int64_t step;
    std::uint64_t count;
  };
  std::filesystem::path directory_;
  int compression_;
  LabFrame frame_;
  std::vector<Written> steps_;
};

}  // namespace screendem
