#pragma once
// Per-particle outputs of a run: the id-sorted final state, the trace, and the state digest.

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>

#include "solver/particles/particle_store.hpp"

namespace screendem {

// A hash (FNV-1a, 64 bit) of the raw bits of id, position, velocity and angular velocity of every
// particle in id order: equal digests mean bit-identical states, whatever the storage order.
std::string state_digest(const ParticleStore& particles);

// final_state.csv: id,x,y,z,vx,vy,vz,wx,wy,wz,radius,mass, sorted by id, 17 significant digits.
void write_final_state(const std::filesystem::path& path, const ParticleStore& particles);

// trace.csv rows at time t (the header is written by write_trace_header).
void write_trace_header(std::ostream& out);
void write_trace_rows(std::ostream& out, double t, const ParticleStore& particles);

}  // namespace screendem
