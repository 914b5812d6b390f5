#pragma once
// A feed's size distribution by mass as engineers give it (a measured sieve table, Rosin-Rammler
// or log-normal, truncated), the size bins it is fed and analysed in, and the rule that turns a
// bin into particle diameters.
//
// Each bin is a size class of the feed: its mass fraction is the distribution's mass between its
// edges, and the feeder keeps every bin at its mass rate (scene/feeder.cpp). Within a bin the mass
// is taken as uniform in ln d - exactly the sieve table's interpolation when the bin lies inside
// one of its intervals, an approximation of the analytic laws' shape inside a bin - so a
// particle's diameter is drawn from the number density that follows, d^-3 per ln d (one uniform
// number per particle, from the counter generator: rank- and restart-independent).

#include <array>
#include <vector>

namespace screendem {

struct SizeDistribution {
  enum class Kind { sieve_table, rosin_rammler, log_normal };
  Kind kind = Kind::sieve_table;
  // sieve_table: (opening m, cumulative mass fraction passing) rows, openings increasing, the first
  // row 0 and the last 1 passing; interpolated linearly in ln d
  std::vector<std::array<double, 2>> table;
  // rosin_rammler: d63 (63.2 % passing) and the uniformity n, passing 1 - exp(-(d/d63)^n);
  // log_normal: the median by mass d50 and sigma, the standard deviation of ln d
  double size = 0.0, spread = 0.0;
  // the truncation: no particle below smallest or above largest (a sieve table's first and last
  // openings)
  double smallest = 0.0, largest = 0.0;

  // The cumulative mass fraction passing d, of the truncated distribution: 0 at smallest, 1 at
  // largest.
  double passing(double d) const;
};

// One bin of a distribution: its edges and its share of the feed's mass.
struct SizeBin {
  double smallest, largest, mass_fraction;
};

// The bins a distribution is fed and analysed in: `count` intervals of equal width in ln d from
// smallest to largest, or, with count 0, a sieve table's own intervals (10 bins for the analytic
// laws). Bins that hold no mass are left out.
std::vector<SizeBin> size_bins(const SizeDistribution& distribution, int count);

// A bin's size on the partition curve and in the results' names: the geometric mean of its edges,
// rounded to the micrometre.
double bin_diameter(double smallest, double largest);

// A particle's diameter in the bin [smallest, largest] from a uniform number u in [0, 1): the
// number density d^-3 per ln d of a mass uniform in ln d.
double bin_particle_diameter(double smallest, double largest, double u);
// The mean volume of those particles, m^3.
double bin_mean_particle_volume(double smallest, double largest);

}  // namespace screendem
