#include "io/results_h5.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "io/hdf5_handle.hpp"
#include "io/results_output.hpp"

namespace screendem {
namespace {

using Handle = Hdf5Handle;

template <class T>
void write_dataset(hid_t group, const std::string& name, const std::vector<T>& values) {
  const hsize_t size = values.size();
  Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose, "make a dataspace");
  const hid_t type = std::is_same_v<T, double>          ? H5T_NATIVE_DOUBLE
                     : std::is_same_v<T, std::uint64_t> ? H5T_NATIVE_UINT64
                                                        : H5T_NATIVE_INT;
  Handle set(H5Dcreate2(group, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create " + name);
  if (!values.empty() && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error("HDF5: cannot write " + name);
}

void write_attribute(hid_t object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "make a dataspace");
  Handle a(H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose, "create attribute " + name);
  if (H5Awrite(a, H5T_NATIVE_DOUBLE, &value) < 0)
    throw std::runtime_error("HDF5: cannot write attribute " + name);
}

Handle group(hid_t file, const std::string& name) {
  return Handle(H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "create group " + name);
}

}  // namespace

void write_results_h5(const std::filesystem::path& path, const ScreeningRecord& record,
                      const ScreeningResults& r) {
  const std::filesystem::path staging = path.string() + ".tmp";
  {
    Handle file(H5Fcreate(staging.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "create " + staging.string());
    write_attribute(file, "window_from_s", r.window_from);
    write_attribute(file, "window_to_s", r.window_to);
    write_attribute(file, "steady_state_reached", r.steady ? 1.0 : 0.0);
    write_attribute(file, "cut_size_d50_m", r.d50);
    write_attribute(file, "imperfection", r.imperfection);
    write_attribute(file, "ecart_probable_m", r.ecart_probable);
    {
      Handle g = group(file, "residual_mass_flow");
      write_dataset(g, "x_m", r.bin_edges);
      write_dataset(g, "retained_all", r.retained_all);
      write_dataset(g, "spread_all", r.retained_all_spread);
      for (const auto& c : r.classes) {
        write_dataset(g, "retained_" + class_label(c.diameter), c.retained);
        write_dataset(g, "spread_" + class_label(c.diameter), c.retained_spread);
      }
    }
    {
      Handle g = group(file, "partition");
      std::vector<double> d, feed, over, under, t, spread;
      for (const auto& c : r.classes) {
        d.push_back(c.diameter), feed.push_back(c.feed_kg), over.push_back(c.overflow_kg);
        under.push_back(c.underflow_kg), t.push_back(c.partition);
        spread.push_back(c.partition_spread);
      }
      write_dataset(g, "diameter_m", d);
      write_dataset(g, "feed_kg", feed);
      write_dataset(g, "overflow_kg", over);
      write_dataset(g, "underflow_kg", under);
      write_dataset(g, "partition_number", t);
      write_dataset(g, "spread", spread);
    }
    {
      Handle g = group(file, "transport");
      std::vector<double> x;
      for (std::size_t b = 0; b + 1 < r.bin_edges.size(); ++b)
        x.push_back(0.5 * (r.bin_edges[b] + r.bin_edges[b + 1]));
      write_dataset(g, "x_m", x);
      write_dataset(g, "velocity_all_m_s", r.slice_velocity_all);
      for (const auto& c : r.classes)
        write_dataset(g, "velocity_" + class_label(c.diameter) + "_m_s", c.slice_velocity);
    }
    {
      Handle g = group(file, "residence");
      write_dataset(g, "t_edges_s", r.residence_bin_edges);
      for (const auto& c : r.classes) {
        write_dataset(g, "underflow_kg_" + class_label(c.diameter), c.underflow.histogram_kg);
        write_dataset(g, "overflow_kg_" + class_label(c.diameter), c.overflow.histogram_kg);
      }
    }
    {
      Handle g = group(file, "events");
      std::vector<double> t, x, mass, residence;
      std::vector<std::uint64_t> id;
      std::vector<int> size_class, kind;
      for (const auto& e : record.events()) {
        t.push_back(e.t), x.push_back(e.x), mass.push_back(e.mass);
        residence.push_back(e.residence), id.push_back(e.id);
        size_class.push_back(e.size_class < static_cast<int>(record.classes()) ? e.size_class : -1);
        kind.push_back(static_cast<int>(e.kind));
      }
      write_dataset(g, "t_s", t);
      write_dataset(g, "id", id);
      write_dataset(g, "class", size_class);
      write_dataset(g, "kind", kind);  // 0 underflow, 1 overflow, 2 escaped
      write_dataset(g, "x_m", x);
      write_dataset(g, "mass_kg", mass);
      write_dataset(g, "residence_s", residence);
    }
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5: cannot flush");
  }
  std::filesystem::rename(staging, path);
}

}  // namespace screendem
