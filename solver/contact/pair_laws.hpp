#pragma once
// The laws between particles of several materials: each pair of particle materials meets by one of
// a few laws (its [[interactions]] entry, else [contact]'s). The pair kernel computes each law's
// touching entries as one run with that law's constants (pair_contact.hpp); a scene whose particle
// pairs all meet by one law has none of this and runs the single-law kernel.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/contact/contact_law.hpp"

namespace screendem {

struct PairLaws {
  static constexpr std::size_t most = 64;  // laws, and so runs per block of the pair kernel
  std::vector<ContactLaw> laws;            // the distinct laws the pairs meet by
  std::vector<std::uint8_t> law_of;        // per pair of materials a * materials + b, symmetric
  std::size_t materials = 0;
  bool several() const { return laws.size() > 1; }
  std::uint8_t index(std::size_t a, std::size_t b) const { return law_of[a * materials + b]; }
  const ContactLaw& between(std::size_t a, std::size_t b) const { return laws[index(a, b)]; }
};

}  // namespace screendem
