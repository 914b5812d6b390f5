#pragma once
// An HDF5 identifier closed by its own close function when it goes out of scope.

#include <hdf5.h>

#include <stdexcept>
#include <string>

namespace screendem {

class Hdf5Handle {
 public:
  // Throws std::runtime_error("HDF5: cannot <what>") when id is negative (the call failed).
  Hdf5Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  ~Hdf5Handle() { close_(id_); }
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

}  // namespace screendem
