#pragma once
// Raw bytes of trivially copyable values: the wire format of what ranks send each other and of what
// a checkpoint gathers.

#include <cstddef>
#include <cstring>
#include <vector>

namespace screendem {

template <class T>
void append_bytes(std::vector<std::byte>& out, const T& value) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

template <class T>
T read_bytes(const std::byte*& in) {
  T value;
  std::memcpy(&value, in, sizeof(T));
  in += sizeof(T);
  return value;
}

}  // namespace screendem
