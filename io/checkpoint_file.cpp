#include "io/checkpoint_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/hdf5_handle.hpp"

namespace screendem {
namespace {

// 2: clumps' bodies; 3: liquid bridges; 4: the predicted velocities no longer a particle array of
// their own (they are in the partner view, which every format stores); 5: no inverse mass nor wall
// damping per particle (computed where they are used, from the mass, the body and the view); 6: no
// contact-edge corrections (they act within the step that computes them)
constexpr std::int64_t format_version = 6;

// Each particle row of `bytes` without the byte ranges [begin, end) of `cuts` (ascending, within a
// row): an earlier format's row made the current one's.
std::vector<std::byte> rows_without(const std::vector<std::byte>& bytes, std::uint64_t particles,
                                    const std::vector<std::pair<std::size_t, std::size_t>>& cuts) {
  std::size_t cut = 0, reach = 0;
  for (const auto& [begin, end] : cuts) cut += end - begin, reach = end;
  const std::size_t row = particles > 0 ? bytes.size() / particles : 0;
  if (particles > 0 && (row * particles != bytes.size() || row < reach))
    throw std::runtime_error("its particles are damaged");
  std::vector<std::byte> out(bytes.size() - particles * cut);
  std::byte* to = out.data();
  for (std::size_t k = 0; k < particles; ++k) {
    const std::byte* in = bytes.data() + k * row;
    std::size_t from = 0;
    for (const auto& [begin, end] : cuts) {
      to = std::copy(in + from, in + begin, to);
      from = end;
    }
    to = std::copy(in + from, in + row, to);
  }
  return out;
}

// The particle rows of a checkpoint of an earlier format as the current format's. A row begins
// with the doubles position, velocity, angular velocity (0 to 8), then in formats 2 and 3 the six
// predicted velocities (dropped: the view later in the row has the same values); from there as
// format 4: force, torque (9 to 14), edge correction (15 to 17, dropped in format 6), positions at
// the rebuild (18 to 20), radius, mass, inverse mass (23, dropped), inverse inertia, wall damping
// (25, dropped), ...
std::vector<std::byte> rows_of_format(std::int64_t format, std::vector<std::byte> rows,
                                      std::uint64_t particles) {
  constexpr std::size_t d = sizeof(double);
  if (format < 4) rows = rows_without(rows, particles, {{9 * d, 15 * d}});
  if (format < 5) rows = rows_without(rows, particles, {{23 * d, 24 * d}, {25 * d, 26 * d}});
  if (format < 6) rows = rows_without(rows, particles, {{15 * d, 18 * d}});
  return rows;
}

template <class T>
hid_t type_of() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::uint64_t>) return H5T_NATIVE_UINT64;
  return H5T_NATIVE_UINT8;  // bytes
}

// Every dataset with data carries HDF5's Fletcher32 checksum (it needs a chunked layout), so that
// a damaged checkpoint is refused on reading instead of restarting from other numbers.
template <class T>
void put(hid_t file, const char* name, const std::vector<T>& values) {
  const hsize_t size = values.size();
  Hdf5Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose, "make a dataspace");
  Hdf5Handle layout(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "make a dataset property list");
  if (size > 0) {
    const hsize_t chunk = std::min<hsize_t>(size, hsize_t{1} << 16);
    if (H5Pset_chunk(layout, 1, &chunk) < 0 || H5Pset_fletcher32(layout) < 0)
      throw std::runtime_error(std::string("HDF5: cannot set the checksum of ") + name);
  }
  Hdf5Handle set(H5Dcreate2(file, name, type_of<T>(), space, H5P_DEFAULT, layout, H5P_DEFAULT),
                 H5Dclose, std::string("create ") + name);
  if (size && H5Dwrite(set, type_of<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error(std::string("HDF5: cannot write ") + name);
}

template <class T>
std::vector<T> get(hid_t file, const char* name) {
  const hid_t id = H5Dopen2(file, name, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(fmt::format("it has no dataset '{}'", name));
  Hdf5Handle set(id, H5Dclose, "open");
  Hdf5Handle space(H5Dget_space(set), H5Sclose, "get a dataspace");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> values(static_cast<std::size_t>(std::max<hssize_t>(0, n)));
  if (n > 0 && H5Dread(set, type_of<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error(fmt::format(
        "dataset '{}' cannot be read or fails its checksum: the file is damaged", name));
  return values;
}

std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}
std::vector<std::uint8_t> bytes_of(const std::vector<std::byte>& b) {
  std::vector<std::uint8_t> v(b.size());
  if (!b.empty()) std::memcpy(v.data(), b.data(), b.size());
  return v;
}

// Every leaf of a TOML table as "dotted.key" -> its TOML text.
void flatten(const toml::node& node, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  if (const auto* t = node.as_table()) {
    for (const auto& [k, v] : *t)
      flatten(v, prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str()), out);
  } else if (const auto* a = node.as_array()) {
    if (!a->empty() && a->front().is_table()) {
      for (std::size_t i = 0; i < a->size(); ++i)
        flatten(*a->get(i), prefix + "." + std::to_string(i), out);
    } else {
      std::ostringstream s;
      s << *a;
      out[prefix] = s.str();
    }
  } else {
    std::ostringstream s;
    node.visit([&](const auto& v) { s << v; });
    out[prefix] = s.str();
  }
}

}  // namespace

std::string restart_relevant_config(const toml::table& effective) {
  toml::table t = effective;
  if (auto* simulation = t["simulation"].as_table()) simulation->erase("end_time");
  t.erase("output");
  std::ostringstream s;
  s << t;
  return s.str();
}

// The checkpoint is built in memory (HDF5's core driver, no backing file) and written by
// write_atomically: HDF5 never meets a full disk (a failed flush left its file open and crashed
// the program at exit), and a failed write says why and leaves the previous checkpoint.
void write_checkpoint(const std::filesystem::path& path, const CheckpointState& s) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::vector<char> image;
  {
    Hdf5Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "make a file access list");
    if (H5Pset_fapl_core(access, std::size_t{1} << 20, false) < 0)
      throw std::runtime_error("HDF5: cannot use the in-memory driver");
    Hdf5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access), H5Fclose,
                    "create a checkpoint in memory");
    put(file, "format", std::vector<std::int64_t>{format_version});
    put(file, "config", bytes_of(s.config));
    put(file, "scalars",
        std::vector<std::int64_t>{s.step, static_cast<std::int64_t>(s.next_id),
                                  static_cast<std::int64_t>(s.feeder_attempts),
                                  static_cast<std::int64_t>(s.particle_count)});
    put(file, "time_step", std::vector<double>{s.time_step});
    put(file, "feeder_inserted", s.feeder_inserted);
    put(file, "particles", bytes_of(s.particles));
    put(file, "history_owner", s.history.owner);
    put(file, "history_partner", s.history.partner);
    put(file, "history_shear_x", s.history.shear_x);
    put(file, "history_shear_y", s.history.shear_y);
    put(file, "history_shear_z", s.history.shear_z);
    put(file, "history_bridged", s.history.bridged);
    put(file, "balance", s.balance);
    put(file, "balance_samples", s.balance_samples);
    put(file, "record", bytes_of(s.record));
    put(file, "bodies", bytes_of(s.bodies));
    put(file, "counters", s.counters);
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5: cannot flush");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size < 0) throw std::runtime_error("HDF5: cannot take the checkpoint's image");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file, image.data(), image.size()) != size)
      throw std::runtime_error("HDF5: cannot take the checkpoint's image");
  }
  // the previous checkpoint stays valid until the new one is complete
  write_atomically(path, [&](std::ostream& out) {
    out.write(image.data(), static_cast<std::streamsize>(image.size()));
  });
}

CheckpointState read_checkpoint(const std::filesystem::path& path, const std::string& config) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string where = path.string() + ": ";
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(where + "no such checkpoint file");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0)
    throw std::runtime_error(where + "not a readable HDF5 checkpoint (truncated or corrupt?)");
  Hdf5Handle file(id, H5Fclose, "open");
  CheckpointState s;
  try {
    const auto format = get<std::int64_t>(file, "format");
    if (format.size() != 1 || format[0] < 2 || format[0] > format_version)
      throw std::runtime_error(fmt::format(
          "its format is not one this version reads (formats 2 to {})", format_version));
    const auto text = get<std::uint8_t>(file, "config");
    s.config.assign(text.begin(), text.end());
    if (s.config != config) {
      std::map<std::string, std::string> mine, theirs;
      flatten(toml::parse(config), "", mine);
      flatten(toml::parse(s.config), "", theirs);
      std::string differences;
      for (const auto& [key, value] : mine) {
        const auto it = theirs.find(key);
        const std::string other = it == theirs.end() ? "(absent)" : it->second;
        if (other != value)
          differences += fmt::format("\n  {} = {} here, {} in the checkpoint", key, value, other);
      }
      for (const auto& [key, value] : theirs)
        if (!mine.count(key))
          differences += fmt::format("\n  {} is only in the checkpoint ({})", key, value);
      throw std::runtime_error("it comes from another configuration:" + differences);
    }
    const auto scalars = get<std::int64_t>(file, "scalars");
    const auto dt = get<double>(file, "time_step");
    if (scalars.size() != 4 || dt.size() != 1) throw std::runtime_error("its scalars are damaged");
    s.step = scalars[0];
    s.next_id = static_cast<std::uint64_t>(scalars[1]);
    s.feeder_attempts = static_cast<std::uint64_t>(scalars[2]);
    s.particle_count = static_cast<std::uint64_t>(scalars[3]);
    s.time_step = dt[0];
    s.feeder_inserted = get<std::int64_t>(file, "feeder_inserted");
    const auto particles = get<std::uint8_t>(file, "particles");
    std::vector<std::byte> particle_rows(particles.size());
    if (!particles.empty()) std::memcpy(particle_rows.data(), particles.data(), particles.size());
    s.particles = rows_of_format(format[0], std::move(particle_rows), s.particle_count);
    s.history.owner = get<std::uint64_t>(file, "history_owner");
    s.history.partner = get<std::uint64_t>(file, "history_partner");
    s.history.shear_x = get<double>(file, "history_shear_x");
    s.history.shear_y = get<double>(file, "history_shear_y");
    s.history.shear_z = get<double>(file, "history_shear_z");
    const std::size_t rows = s.history.owner.size();
    // format 2 had no bridges
    s.history.bridged = format[0] == 2 ? std::vector<std::uint8_t>(rows, 0)
                                       : get<std::uint8_t>(file, "history_bridged");
    if (s.history.partner.size() != rows || s.history.shear_x.size() != rows ||
        s.history.shear_y.size() != rows || s.history.shear_z.size() != rows ||
        s.history.bridged.size() != rows)
      throw std::runtime_error("its contact history is damaged");
    s.balance = get<std::int64_t>(file, "balance");
    s.balance_samples = get<std::int64_t>(file, "balance_samples");
    const auto record = get<std::uint8_t>(file, "record");
    s.record.resize(record.size());
    if (!record.empty()) std::memcpy(s.record.data(), record.data(), record.size());
    const auto bodies = get<std::uint8_t>(file, "bodies");
    s.bodies.resize(bodies.size());
    if (!bodies.empty()) std::memcpy(s.bodies.data(), bodies.data(), bodies.size());
    s.counters = get<std::int64_t>(file, "counters");
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(where +
                             "its configuration cannot be read: " + std::string(e.description()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + e.what());
  }
  return s;
}

}  // namespace screendem
