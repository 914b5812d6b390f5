#include "io/screen_mesh_writer.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/hdf5_handle.hpp"
#include "io/snapshot_writer.hpp"
#include "solver/geometry/deck_stack.hpp"

namespace screendem {
namespace {

struct Mesh {
  std::vector<double> points;       // x, y, z in the lab frame
  std::vector<std::int64_t> quads;  // four point indices each
  LabFrame frame;
  PanelFrame panel;  // a banana deck's panel being drawn: x along it, z above it

  std::int64_t point(double x, double y, double z) {
    const Eigen::Vector3d in_deck = panel.to_frame({x, y, z});
    const Eigen::Vector3d p =
        frame({panel.origin_x + in_deck.x(), y, panel.origin_z + in_deck.z()});
    points.insert(points.end(), {p.x(), p.y(), p.z()});
    return static_cast<std::int64_t>(points.size() / 3 - 1);
  }
  void quad(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
    quads.insert(quads.end(), {a, b, c, d});
  }
  // An axis-aligned box from (x0, y0, z0) to (x1, y1, z1): its six faces.
  void box(double x0, double y0, double z0, double x1, double y1, double z1) {
    std::int64_t c[8];
    for (int k = 0; k < 8; ++k) c[k] = point(k & 1 ? x1 : x0, k & 2 ? y1 : y0, k & 4 ? z1 : z0);
    quad(c[0], c[2], c[3], c[1]), quad(c[4], c[5], c[7], c[6]);  // bottom, top
    quad(c[0], c[1], c[5], c[4]), quad(c[2], c[6], c[7], c[3]);  // y0, y1
    quad(c[0], c[4], c[6], c[2]), quad(c[1], c[3], c[7], c[5]);  // x0, x1
  }
  // A prism along `axis` (0: x, 1: y) from `from` to `to`, its section a polygon of `sides`
  // corners at `radius` around (u, 0) in the plane across (u is y for axis x, x for axis y).
  void prism(int axis, double u, double from, double to, double radius, int sides,
             double rotation) {
    std::vector<std::int64_t> a, b;
    for (int k = 0; k < sides; ++k) {
      const double phi = rotation + 2 * std::numbers::pi * k / sides;
      const double across = u + radius * std::cos(phi), z = radius * std::sin(phi);
      a.push_back(axis == 0 ? point(from, across, z) : point(across, from, z));
      b.push_back(axis == 0 ? point(to, across, z) : point(across, to, z));
    }
    for (int k = 0; k < sides; ++k) {
      const int n = (k + 1) % sides;
      quad(a[k], a[n], b[n], b[k]);
    }
  }
};

// One deck's panels (its wires or bars, each panel in its own frame) and its feed plate, from x =
// -plate to its start in its first panel's frame.
void draw_deck(Mesh& m, const ScreenSpec& deck, const DeckPath& path, double plate) {
  const double W = deck.width;
  for (std::size_t k = 0; k < path.panels.size(); ++k) {
    const ScreenSpec s = deck.of_panel(k);  // the panel's own openings, or the deck's
    const double p = s.pitch(), rw = s.top();
    const bool square = s.wire_shape == WireShape::square;
    // a box of side d_w is a 4-sided prism of circumradius rw sqrt(2), turned 45 degrees
    const int sides = square ? 4 : 12;
    const double radius = square ? rw * std::numbers::sqrt2 : rw;
    const double turn = square ? std::numbers::pi / 4 : 0.0;
    m.panel = path.panels[k];
    const double L = m.panel.length;
    if (s.panel()) {  // side and cross bars as boxes of the panel's thickness, cut at x = 0 and L
      const double px = s.pitch_x(), py = s.pitch_y(), hx = 0.5 * s.bar_x(), hy = 0.5 * s.bar_y();
      for (int j = 0; j * py <= W * (1 + 1e-12); ++j)
        m.box(0.0, j * py - hy, -rw, L, j * py + hy, rw);
      for (int i = 0; i * px <= L * (1 + 1e-12); ++i)
        m.box(std::max(0.0, i * px - hx), 0.0, -rw, std::min(L, i * px + hx), W, rw);
    } else {
      const int across = static_cast<int>(std::lround(W / p));
      for (int j = 0; j <= across; ++j) m.prism(0, j * p, 0.0, L, radius, sides, turn);
      if (s.mesh == MeshKind::square)
        for (int i = 0; i * p <= L * (1 + 1e-12); ++i)
          m.prism(1, i * p, 0.0, W, radius, sides, turn);
    }
  }
  m.panel = path.panels.front();
  const double rw = deck.of_panel(0).top();
  if (plate > 0)  // the feed plate at the first panel's top
    m.quad(m.point(-plate, 0, rw), m.point(0, 0, rw), m.point(0, W, rw), m.point(-plate, W, rw));
  m.panel = PanelFrame{};
}

}  // namespace

void write_screen_mesh(const std::filesystem::path& directory, const ScreenSpec& s,
                       const std::vector<ScreenSpec>& lower) {
  Mesh m;
  m.frame = LabFrame::of_inclination(s.inclination());
  const double W = s.width, F = s.feed_length;
  const std::vector<DeckPath> paths = deck_paths(s, lower);
  double end = 0.0, low = 0.0;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const DeckPath& path = paths[k];
    draw_deck(m, k == 0 ? s : lower[k - 1], path, path.plate_length(F));
    end = std::max(end, path.x_end()), low = std::min(low, path.lowest_z());
  }
  const double h = 0.05;  // walls drawn 5 cm high
  const double high = paths.front().highest_z() + h;
  m.quad(m.point(-F, 0, paths.size() > 1 ? low : 0.0), m.point(-F, W, paths.size() > 1 ? low : 0.0),
         m.point(-F, W, h), m.point(-F, 0, h));
  // the side walls from the back wall to the decks' end
  if (!s.periodic_width)
    for (double y : {0.0, W})
      m.quad(m.point(-F, y, low), m.point(end, y, low), m.point(end, y, high),
             m.point(-F, y, high));

  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::filesystem::path h5 = directory / "screen.h5", staging = directory / "screen.h5.tmp";
  {
    Hdf5Handle file(H5Fcreate(staging.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                    "create " + staging.string());
    auto write = [&](const char* name, hid_t type, const void* data, hsize_t rows, hsize_t cols) {
      const hsize_t dims[2] = {rows, cols};
      Hdf5Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose, "make a dataspace");
      Hdf5Handle set(H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose, std::string("create ") + name);
      if (H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        throw std::runtime_error(std::string("HDF5: cannot write ") + name);
    };
    write("points", H5T_NATIVE_DOUBLE, m.points.data(), m.points.size() / 3, 3);
    write("quads", H5T_NATIVE_INT64, m.quads.data(), m.quads.size() / 4, 4);
  }
  std::filesystem::rename(staging, h5);
  const std::size_t points = m.points.size() / 3, quads = m.quads.size() / 4;
  write_atomically(directory / "screen.xdmf", [&](std::ostream& out) {
    out << fmt::format(
        "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
        "  <Grid Name=\"screen\" GridType=\"Uniform\">\n"
        "   <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{0}\">\n"
        "    <DataItem Dimensions=\"{0} 4\" NumberType=\"Int\" Precision=\"8\" "
        "Format=\"HDF\">screen.h5:/quads</DataItem>\n   </Topology>\n"
        "   <Geometry GeometryType=\"XYZ\">\n"
        "    <DataItem Dimensions=\"{1} 3\" NumberType=\"Float\" Precision=\"8\" "
        "Format=\"HDF\">screen.h5:/points</DataItem>\n   </Geometry>\n"
        "  </Grid>\n </Domain>\n</Xdmf>\n",
        quads, points);
  });
}

}  // namespace screendem
