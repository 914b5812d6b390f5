#include "io/snapshot_writer.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <mpi.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/hdf5_handle.hpp"

namespace screendem {
namespace {

bool mpi_running() {
  int flag = 0;
  MPI_Initialized(&flag);
  int size = 1;
  if (flag) MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size > 1;
}

std::string group_name(std::int64_t step) {
  return fmt::format("step_{:010d}", step);
}

// One dataset of `total` rows of `columns` values; this rank writes rows [offset, offset+rows).
template <class T>
void write_rows(hid_t group, const char* name, hid_t type, const std::vector<T>& values,
                std::uint64_t total, std::uint64_t offset, int columns, int compression,
                hid_t transfer) {
  const hsize_t dims[2] = {total, static_cast<hsize_t>(columns)};
  const int rank = columns > 1 ? 2 : 1;
  Hdf5Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "make a dataspace");
  Hdf5Handle create(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "make a property list");
  if (total > 0) {
    const hsize_t chunk[2] = {std::min<hsize_t>(total, 65536), dims[1]};
    H5Pset_chunk(create, rank, chunk);
    if (compression > 0) H5Pset_deflate(create, static_cast<unsigned>(compression));
  }
  Hdf5Handle set(H5Dcreate2(group, name, type, space, H5P_DEFAULT, create, H5P_DEFAULT), H5Dclose,
                 std::string("create ") + name);
  if (total == 0) return;  // nothing to write (and an empty collective write fails in 1.10)
  const hsize_t rows = values.size() / static_cast<std::size_t>(columns);
  const hsize_t start[2] = {offset, 0}, count[2] = {rows, dims[1]};
  Hdf5Handle file_space(H5Dget_space(set), H5Sclose, "get a dataspace");
  Hdf5Handle memory(H5Screate_simple(rank, count, nullptr), H5Sclose, "make a dataspace");
  if (rows > 0) {
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  } else {
    H5Sselect_none(file_space);
    H5Sselect_none(memory);
  }
  if (H5Dwrite(set, type, memory, file_space, transfer, values.data()) < 0)
    throw std::runtime_error(std::string("HDF5: cannot write ") + name);
}

}  // namespace

LabFrame LabFrame::of_inclination(double alpha) {
  LabFrame f;
  f.rotation.col(0) = Eigen::Vector3d(std::cos(alpha), 0.0, -std::sin(alpha));
  f.rotation.col(1) = Eigen::Vector3d(0.0, 1.0, 0.0);
  f.rotation.col(2) = Eigen::Vector3d(std::sin(alpha), 0.0, std::cos(alpha));
  return f;
}

SnapshotWriter::SnapshotWriter(std::filesystem::path directory, int compression, LabFrame frame)
    : directory_(std::move(directory)), compression_(compression), frame_(frame) {}

void SnapshotWriter::write(double t, std::int64_t step, const ParticleStore& p,
                           const std::vector<Eigen::Vector4d>& orientation,
                           const std::vector<std::uint64_t>& clump) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const bool parallel = mpi_running();
  const std::uint64_t mine = p.size() - p.first_owned;
  std::uint64_t offset = 0, total = mine;
  int rank = 0;
  if (parallel) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Exscan(&mine, &offset, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (rank == 0) offset = 0;  // MPI_Exscan leaves rank 0's result undefined
    MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  }
  std::vector<double> position, velocity, angular, radius;
  std::vector<std::uint64_t> id;
  std::vector<std::int32_t> size_class, material;
  std::vector<std::uint64_t> body;
  std::vector<double> quaternion;
  const Eigen::Quaterniond frame(frame_.rotation);
  std::vector<std::int64_t> connectivity;
  for (std::size_t i = p.first_owned; i < p.size(); ++i) {
    const Eigen::Vector3d x = frame_({p.x[i], p.y[i], p.z[i]});
    const Eigen::Vector3d v = frame_({p.vx[i], p.vy[i], p.vz[i]});
    const Eigen::Vector3d w = frame_({p.wx[i], p.wy[i], p.wz[i]});
    position.insert(position.end(), {x.x(), x.y(), x.z()});
    velocity.insert(velocity.end(), {v.x(), v.y(), v.z()});
    angular.insert(angular.end(), {w.x(), w.y(), w.z()});
    radius.push_back(p.radius[i]);
    id.push_back(p.id[i]);
    size_class.push_back(p.size_class[i]);
    material.push_back(p.material_of(i));
    body.push_back(i < clump.size() ? clump[i] : 0);
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (i < orientation.size())
      q = Eigen::Quaterniond(orientation[i][0], orientation[i][1], orientation[i][2],
                             orientation[i][3]);
    q = frame * q;  // body -> deck -> lab
    quaternion.insert(quaternion.end(), {q.w(), q.x(), q.y(), q.z()});
    connectivity.push_back(static_cast<std::int64_t>(offset + connectivity.size()));
  }

  const std::filesystem::path file = directory_ / "particles.h5";
  Hdf5Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "make a property list");
  Hdf5Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "make a property list");
  if (parallel) {
    H5Pset_fapl_mpio(access, MPI_COMM_WORLD, MPI_INFO_NULL);
    H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE);  // filters need collective writes
  }
  {
    Hdf5Handle h5(steps_.empty() ? H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access)
                                 : H5Fopen(file.c_str(), H5F_ACC_RDWR, access),
                  H5Fclose, "open " + file.string());
    Hdf5Handle group(
        H5Gcreate2(h5, group_name(step).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
        "create a snapshot group");
    write_rows(group, "position", H5T_NATIVE_DOUBLE, position, total, offset, 3, compression_,
               transfer);
    write_rows(group, "velocity", H5T_NATIVE_DOUBLE, velocity, total, offset, 3, compression_,
               transfer);
    write_rows(group, "angular_velocity", H5T_NATIVE_DOUBLE, angular, total, offset, 3,
               compression_, transfer);
    write_rows(group, "radius", H5T_NATIVE_DOUBLE, radius, total, offset, 1, compression_,
               transfer);
    write_rows(group, "id", H5T_NATIVE_UINT64, id, total, offset, 1, compression_, transfer);
    write_rows(group, "size_class", H5T_NATIVE_INT32, size_class, total, offset, 1, compression_,
               transfer);
    write_rows(group, "material", H5T_NATIVE_INT32, material, total, offset, 1, compression_,
               transfer);
    write_rows(group, "body", H5T_NATIVE_UINT64, body, total, offset, 1, compression_, transfer);
    write_rows(group, "orientation", H5T_NATIVE_DOUBLE, quaternion, total, offset, 4, compression_,
               transfer);
    write_rows(group, "connectivity", H5T_NATIVE_INT64, connectivity, total, offset, 1,
               compression_, transfer);
    H5Fflush(h5, H5F_SCOPE_GLOBAL);
  }
  steps_.push_back({t, step, total});
  if (rank == 0) write_xdmf();
}

void SnapshotWriter::write_xdmf() const {
  write_atomically(directory_ / "particles.xdmf", [&](std::ostream& s) {
    s << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
         "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& w : steps_) {
      const std::string g = group_name(w.step);
      auto item = [&](const char* name, const char* type, int precision, int columns) {
        const std::string dims =
            columns > 1 ? fmt::format("{} {}", w.count, columns) : fmt::format("{}", w.count);
        return fmt::format(
            "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">"
            "particles.h5:/{}/{}</DataItem>",
            dims, type, precision, g, name);
      };
      s << fmt::format(
          "   <Grid Name=\"{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n", g, w.t);
      s << fmt::format(
          "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
          "NodesPerElement=\"1\">\n     {}\n    </Topology>\n",
          w.count, item("connectivity", "Int", 8, 1));
      s << fmt::format("    <Geometry GeometryType=\"XYZ\">\n     {}\n    </Geometry>\n",
                       item("position", "Float", 8, 3));
      for (const auto& [name, type, precision, columns, kind] :
           {std::tuple{"velocity", "Float", 8, 3, "Vector"},
            std::tuple{"angular_velocity", "Float", 8, 3, "Vector"},
            std::tuple{"radius", "Float", 8, 1, "Scalar"}, std::tuple{"id", "UInt", 8, 1, "Scalar"},
            std::tuple{"size_class", "Int", 4, 1, "Scalar"},
            std::tuple{"material", "Int", 4, 1, "Scalar"},
            std::tuple{"body", "UInt", 8, 1, "Scalar"},
            std::tuple{"orientation", "Float", 8, 4, "Matrix"}})
        s << fmt::format(
            "    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n     {}\n"
            "    </Attribute>\n",
            name, kind, item(name, type, precision, columns));
      s << "   </Grid>\n";
    }
    s << "  </Grid>\n </Domain>\n</Xdmf>\n";
  });
}

}  // namespace screendem
