#include "io/state_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <vector>

#include "io/atomic_file.hpp"

namespace screendem {
namespace {

std::vector<std::uint32_t> id_order(const ParticleStore& p) {
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
  return order;
}

}  // namespace

std::string state_digest(const ParticleStore& p) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  auto mix = [&hash](const void* data, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) {
      hash ^= c[k];
      hash *= 0x100000001b3ull;
    }
  };
  for (std::uint32_t i : id_order(p)) {
    mix(&p.id[i], sizeof(GlobalId));
    for (const auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
      mix(&(*a)[i], sizeof(double));
  }
  return fmt::format("{:016x}", hash);
}

void write_final_state(const std::filesystem::path& path, const ParticleStore& p) {
  write_atomically(path, [&](std::ostream& out) {
    out << "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,mass\n";
    for (std::uint32_t i : id_order(p))
      out << fmt::format(
          "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
          "{:.17g},{:.17g}\n",
          p.id[i], p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i],
          p.radius[i], p.mass[i]);
  });
}

void write_trace_header(std::ostream& out) {
  out << "t,id,x,y,z,vx,vy,vz,wx,wy,wz\n";
}

void write_trace_rows(std::ostream& out, double t, const ParticleStore& p) {
  for (std::uint32_t i : id_order(p))
    out << fmt::format(
        "{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
        "{:.17g}\n",
        t, p.id[i], p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]);
}

}  // namespace screendem
