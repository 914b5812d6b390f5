#include "io/scene_config.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string_view>

#include "io/config_error.hpp"
#include "io/screen_config.hpp"
#include "io/toml_reader.hpp"

namespace screendem {
namespace {

const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
const auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
const auto finite = [](double v) { return std::isfinite(v); };

// [contact], [contact.wall] or an [[interactions]] entry (base: the law whose values are the
// defaults, and whose kind it takes unless it names its own `law`; a linear law under a
// Hertz-Mindlin base has no normal_stiffness to inherit). The Hertz-Mindlin law's moduli come from
// the materials later (resolve_laws).
ContactLaw read_law(TomlReader& r, const ContactLaw* base) {
  ContactLaw law;
  if (!base || r.has("law")) {
    if (r.choice("law", base ? std::nullopt : std::optional<std::string>("linear"),
                 {"linear", "hertz_mindlin"},
                 "(the linear spring-dashpot from k_n, or Hertz-Mindlin from the materials' "
                 "youngs_modulus and poisson_ratio)") == 1)
      law.model = ContactModel::hertz_mindlin;
  } else {
    law.model = base->model;
  }
  auto from_base = [&](double ContactLaw::*field) -> std::optional<double> {
    // the stiffness only from a base of the same kind
    if (base && (field != &ContactLaw::normal_stiffness || base->model == law.model))
      return (*base).*field;
    return std::nullopt;
  };
  if (law.hertz()) {
    for (const char* linear : {"normal_stiffness", "tangential_stiffness_ratio"})
      if (r.has(linear))
        r.fail(linear,
               "belongs to the linear law; Hertz-Mindlin's stiffnesses follow from the "
               "materials' youngs_modulus and poisson_ratio and the overlap");
    law.restitution = r.number(
        "restitution", from_base(&ContactLaw::restitution),
        [](double e) { return e > 0.0 && e <= 1.0; }, "0 < e <= 1");
    law.friction = r.number("friction", base ? std::optional(base->friction) : std::optional(0.0),
                            non_negative, ">= 0");
    law.rolling_friction = r.number(
        "rolling_friction", base ? std::optional(base->rolling_friction) : std::optional(0.0),
        non_negative, ">= 0");
    return law;
  }
  law.normal_stiffness =
      r.number("normal_stiffness", from_base(&ContactLaw::normal_stiffness), positive, "> 0 N/m");
  law.restitution = r.number(
      "restitution", from_base(&ContactLaw::restitution),
      [](double e) { return e > 0.0 && e <= 1.0; }, "0 < e <= 1");
  const double ratio = r.number(
      "tangential_stiffness_ratio",
      base && !base->hertz() ? std::optional(base->tangential_stiffness / base->normal_stiffness)
                             : std::optional(2.0 / 7.0),
      non_negative, ">= 0 (k_t / k_n)");
  law.tangential_stiffness = ratio * law.normal_stiffness;
  law.friction = r.number("friction", base ? std::optional(base->friction) : std::optional(0.0),
                          non_negative, ">= 0");
  law.rolling_friction = r.number("rolling_friction",
                                  base ? std::optional(base->rolling_friction) : std::optional(0.0),
                                  non_negative, ">= 0");
  if (law.friction > 0.0 && law.tangential_stiffness == 0.0)
    r.fail("tangential_stiffness_ratio", "must be > 0 when friction > 0");
  return law;
}

// [contact.cohesion]: between particles, a surface energy (simplified JKR) or liquid bridges.
CohesionLaw read_cohesion(TomlReader& r) {
  CohesionLaw c;
  const std::size_t law = r.choice(
      "law", std::nullopt, {"surface_energy", "liquid_bridge"},
      "(surface_energy: JKR's pull-off force 1.5 pi gamma R* while touching; liquid_bridge: a "
      "pendular bridge formed at contact, Willett et al.'s force up to the rupture distance)");
  const auto belongs = [&r](std::initializer_list<const char*> keys, const char* other) {
    for (const char* key : keys)
      if (r.has(key)) r.fail(key, fmt::format("belongs to law = \"{}\"", other));
  };
  if (law == 0) {
    belongs({"liquid_volume", "surface_tension", "contact_angle_deg"}, "liquid_bridge");
    c.model = CohesionModel::surface_energy;
    c.surface_energy =
        r.number("surface_energy", std::nullopt, positive, "> 0 J/m^2 (the work of adhesion)");
    return c;
  }
  belongs({"surface_energy"}, "surface_energy");
  c.model = CohesionModel::liquid_bridge;
  c.liquid_volume = r.number("liquid_volume", std::nullopt, positive, "> 0 m^3 per bridge");
  c.surface_tension = r.number("surface_tension", std::nullopt, positive, "> 0 N/m (water: 0.072)");
  constexpr double degree = std::numbers::pi / 180.0;
  c.contact_angle =
      degree * r.number(
                   "contact_angle_deg", 0.0, [](double a) { return a >= 0.0 && a < 90.0; },
                   "0 <= theta < 90 degrees (a wetting liquid)");
  return c;
}

Eigen::Vector3d unit(TomlReader& r, const std::string& key,
                     std::optional<Eigen::Vector3d> fallback) {
  const Eigen::Vector3d v = r.vector3(key, fallback);
  if (!(v.norm() > 0.0) || !v.allFinite()) r.fail(key, "must be a non-zero vector");
  return v.normalized();
}

void check_inside(const Scene& s, TomlReader& r, const std::string& key, const Eigen::Vector3d& x) {
  for (int a = 0; a < 3; ++a)
    if (!s.periodic[a] && (x[a] < s.domain_lower[a] || x[a] > s.domain_upper[a]))
      r.fail(key, fmt::format("[{:g}, {:g}, {:g}] is outside the domain [{:g}, {:g}] along {}",
                              x.x(), x.y(), x.z(), s.domain_lower[a], s.domain_upper[a], "xyz"[a]));
}

// One [[interactions]] entry: the law between two materials, and where it was given.
struct Interaction {
  int a = 0, b = 0;
  ContactLaw law;  // its keys default to [contact]'s between particles, else [contact.wall]'s
  std::string at;
  std::string law_chosen;  // "file:line:column: interactions.law" when it names its own law
  // the entry: its law is read once the particles' materials are known (resolve_laws), since
  // they decide its defaults
  std::shared_ptr<TomlReader> reader;
};

// The materials the particles are of (explicit, lattices, feed), sorted, each once.
std::vector<int> particle_materials(const Scene& s) {
  std::vector<int> used;
  for (const auto& p : s.particles) used.push_back(p.material);
  for (const auto& l : s.lattices) used.push_back(l.material);
  if (s.feed) used.push_back(s.feed->material);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  return used;
}

// The E* and G* of a Hertz-Mindlin law between two materials; chosen: where that law was chosen
// ("file:line:column: contact.law").
void set_moduli(const Scene& s, ContactLaw& law, int one, int other, const std::string& chosen) {
  for (const int m : {one, other}) {
    const Material& k = s.materials[m];
    if (!(k.youngs_modulus > 0.0) || !std::isfinite(k.poisson_ratio))
      throw ConfigError(chosen + fmt::format(": hertz_mindlin needs youngs_modulus and "
                                             "poisson_ratio of material \"{}\" ([[materials]])",
                                             k.name));
  }
  const Material &a = s.materials[one], &b = s.materials[other];
  law.effective_modulus =
      effective_modulus(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus, b.poisson_ratio);
  law.effective_shear_modulus =
      effective_shear_modulus(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus, b.poisson_ratio);
}

// Where the law of a pair was chosen: its entry's own `law` key, else where its default's kind was.
std::string chosen_at(const Interaction* i, const std::string& fallback) {
  return i && !i->law_chosen.empty() ? i->law_chosen : fallback;
}

// The [[interactions]] entry of two materials, if any.
const Interaction* entry_of(const std::vector<Interaction>& interactions, int one, int other) {
  for (const Interaction& i : interactions)
    if ((i.a == one && i.b == other) || (i.a == other && i.b == one)) return &i;
  return nullptr;
}

// Particles of several materials: the law of every pair of them, its [[interactions]] entry's or
// else [contact]'s (with Hertz-Mindlin each with its pair's E* and G*). When the pairs that can
// meet all take one law, it is the particles' law and the scene has no table (the single-law
// kernel runs).
void resolve_pair_laws(Scene& s, const std::vector<Interaction>& interactions,
                       const std::vector<int>& used, const std::string& hertz_chosen) {
  PairLaws t;
  t.materials = s.materials.size();
  t.law_of.assign(t.materials * t.materials, 0);
  for (const int a : used)
    for (const int b : used) {
      if (b < a) continue;
      const Interaction* i = entry_of(interactions, a, b);
      ContactLaw law = i ? i->law : s.particle_law;
      if (law.hertz()) set_moduli(s, law, a, b, chosen_at(i, hertz_chosen));
      auto same = std::find(t.laws.begin(), t.laws.end(), law);
      if (same == t.laws.end()) {
        if (t.laws.size() == PairLaws::most)
          throw ConfigError((i ? i->at : "") +
                            fmt::format("interactions: more than {} different laws between "
                                        "particle materials; allowed: at most {}",
                                        PairLaws::most, PairLaws::most));
        same = t.laws.insert(t.laws.end(), law);
      }
      const auto index = static_cast<std::uint8_t>(same - t.laws.begin());
      t.law_of[static_cast<std::size_t>(a) * t.materials + static_cast<std::size_t>(b)] = index;
      t.law_of[static_cast<std::size_t>(b) * t.materials + static_cast<std::size_t>(a)] = index;
    }
  if (t.laws.size() == 1) {
    s.particle_law = t.laws.front();
    return;
  }
  s.pair_laws = std::move(t);
}

// Each surface's law against the particles of each of their materials (the [[interactions]]
// entry of the particles' material with the surface's, else contact.wall's), the laws between
// particles of several materials, and the Hertz-Mindlin law's E* and G* of every pair from its
// two materials; hertz_chosen, wall_chosen: where [contact]'s and [contact.wall]'s kinds of law
// were chosen ("file:line:column: contact.law"), for the messages.
void resolve_laws(Scene& s, std::vector<Interaction>& interactions, const std::string& hertz_chosen,
                  const std::string& wall_chosen) {
  const std::vector<int> used = particle_materials(s);
  const bool several = used.size() > 1;
  const auto is_particle = [&used](int m) {
    return std::binary_search(used.begin(), used.end(), m);
  };
  const int particles = used.empty() ? 0 : used.front();
  for (Interaction& i : interactions) {
    const bool between_particles = several && is_particle(i.a) && is_particle(i.b);
    i.law = read_law(*i.reader, between_particles ? &s.particle_law : &s.wall_law);
    i.reader->finish();
  }
  std::string names;  // the particles' materials, for the messages
  for (const int m : used) names += (names.empty() ? "\"" : ", \"") + s.materials[m].name + "\"";
  for (const Interaction& i : interactions) {
    const std::string& a = s.materials[i.a].name;
    const std::string& b = s.materials[i.b].name;
    if (!several && i.a == particles && i.b == particles)
      throw ConfigError(i.at + fmt::format("interactions.materials: [\"{}\", \"{}\"] is the "
                                           "particles' law with themselves; give it in [contact]",
                                           a, b));
    if (!is_particle(i.a) && !is_particle(i.b))
      throw ConfigError(
          i.at + fmt::format("interactions.materials: [\"{}\", \"{}\"] never meet: the particles "
                             "are of {}; allowed: pairs of {} with a wall's or a deck's material{}",
                             a, b, names, several ? "one of them" : "it",
                             several ? " or with each other" : ""));
  }
  if (s.particle_law.hertz()) set_moduli(s, s.particle_law, particles, particles, hertz_chosen);
  if (several) resolve_pair_laws(s, interactions, used, hertz_chosen);
  // a surface of `material` against particles of m
  auto law_against = [&](int m, int material) {
    const Interaction* i = entry_of(interactions, m, material);
    ContactLaw law = i ? i->law : s.wall_law;
    if (law.hertz()) set_moduli(s, law, m, material, chosen_at(i, wall_chosen));
    return law;
  };
  const auto materials = static_cast<int>(s.materials.size());
  s.wall_law_by_material.clear();
  for (int m = 0; m < materials; ++m) {
    ContactLaw law = s.wall_law;
    if (law.hertz() && is_particle(m)) set_moduli(s, law, m, s.wall_material, wall_chosen);
    s.wall_law_by_material.push_back(law);
  }
  auto by_material = [&](int surface) {
    std::vector<ContactLaw> laws;
    for (int m = 0; m < materials; ++m)
      laws.push_back(is_particle(m) ? law_against(m, surface) : s.wall_law);
    return laws;
  };
  s.wall_laws.clear();
  for (const PlaneWall& w : s.walls) s.wall_laws.push_back(by_material(w.material));
  s.deck_laws.clear();
  for (std::size_t k = 0; k < s.decks(); ++k)
    s.deck_laws.push_back(by_material(s.deck(k).material));
}

}  // namespace

namespace {

// The index of the material called `name`, which `key` gave.
int material_named(const Scene& scene, TomlReader& r, const std::string& key,
                   const std::string& name) {
  for (std::size_t m = 0; m < scene.materials.size(); ++m)
    if (scene.materials[m].name == name) return static_cast<int>(m);
  std::string names;
  for (const auto& m : scene.materials) names += (names.empty() ? "" : ", ") + m.name;
  r.fail(key, fmt::format("\"{}\" is not a material; defined: {}", name, names));
}

}  // namespace

int material_index(const Scene& scene, TomlReader& r, int fallback) {
  return material_named(scene, r, "material",
                        r.string("material", scene.materials.at(fallback).name));
}

int shape_index(const Scene& scene, TomlReader& r) {
  const std::string name = r.string("shape", std::nullopt);
  for (std::size_t k = 0; k < scene.shapes.size(); ++k)
    if (scene.shapes[k].name == name) return static_cast<int>(k);
  r.fail("shape", fmt::format("\"{}\" is not one of the [[shapes]]", name));
}

void assign_value(toml::table& table, const std::string& key, toml::node&& value,
                  const std::string& what) {
  std::vector<std::string> parts;
  std::stringstream stream(key);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); }))
    throw ConfigError(
        fmt::format("{}: '{}' is not a dotted key (e.g. screen.aperture)", what, key));
  toml::node* here = &table;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    if (auto t = here->as_table()) {
      if (!t->contains(parts[k])) t->insert(parts[k], toml::table{});
      here = t->get(parts[k]);
    } else if (auto a = here->as_array()) {
      std::size_t index = 0;
      try {
        index = std::stoul(parts[k]);
      } catch (const std::exception&) {
        index = a->size();
      }
      if (index >= a->size())
        throw ConfigError(fmt::format("{}: '{}' is not an index of that array (0..{})", what,
                                      parts[k], a->size() == 0 ? 0 : a->size() - 1));
      here = a->get(index);
    } else {
      throw ConfigError(fmt::format("{}: '{}' is not a table", what, parts[k]));
    }
  }
  auto t = here->as_table();
  if (!t)
    throw ConfigError(fmt::format("{}: the parent of '{}' is not a table", what, parts.back()));
  // moved, not copied: the value keeps its source (toml++ copies drop it), so that a message about
  // it names the file and line it came from
  value.visit([&](auto& v) { t->insert_or_assign(parts.back(), std::move(v)); });
}

const toml::node* node_at(const toml::table& table, const std::string& key) {
  const toml::node* here = &table;
  std::stringstream stream(key);
  for (std::string part; std::getline(stream, part, '.');) {
    if (!here) return nullptr;
    // a number is an index inside an array and a key inside a table
    const bool index = !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit);
    if (here->is_array() && index)
      here = here->as_array()->get(static_cast<std::size_t>(std::stoul(part)));
    else if (here->is_table())
      here = here->as_table()->get(part);
    else
      return nullptr;
  }
  return here;
}

void apply_override(toml::table& table, const std::string& assignment, const std::string& file) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw ConfigError(fmt::format("{}: --set {}: expected KEY=VALUE, e.g. simulation.end_time=0.5",
                                  file, assignment));
  const std::string path = assignment.substr(0, equals), text = assignment.substr(equals + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert("value", text);  // a bare word, e.g. auto
  }
  // the value keeps its source (line 1 of "value = ...", no file), which marks it as from --set
  assign_value(table, path, std::move(*parsed.get("value")),
               fmt::format("{}: --set {}", file, assignment));
}

namespace {

constexpr std::size_t most_key_parts = 1000;

// The TOML library recurses once per part of a dotted key or table header, so that a key of tens
// of thousands of parts overflows the stack: such a line is refused before parsing. Counting the
// dots before a line's '=' (or in a header) overestimates, which only matters past the limit.
void refuse_deep_keys(const std::string& text, const std::string& path) {
  std::size_t line = 1, start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view row(text.data() + start, end - start);
    const std::size_t first = row.find_first_not_of(" \t");
    const bool header = first != std::string_view::npos && row[first] == '[';
    const std::string_view key = header ? row : row.substr(0, std::min(row.find('='), row.size()));
    const std::size_t parts = 1 + static_cast<std::size_t>(std::count(key.begin(), key.end(), '.'));
    if (parts > most_key_parts)
      throw ConfigError(fmt::format("{}:{}:1: a key of {} dotted parts; allowed: at most {}", path,
                                    line, parts, most_key_parts));
    start = end + 1;
    ++line;
  }
}

}  // namespace

toml::table parse_config_file(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw ConfigError(fmt::format("{}: is a directory; a TOML file is needed", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot read the file (no such file?)", path));
  std::ostringstream content;
  content << in.rdbuf();
  const std::string text = content.str();
  refuse_deep_keys(text, path);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    if (e.source().begin.line == 0)
      throw ConfigError(fmt::format("{}: cannot read the file: {}", path, e.description()));
    throw ConfigError(fmt::format("{}:{}:{}: {}", path, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
}

LoadedScene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root = parse_config_file(path);
  for (const auto& o : overrides) apply_override(root, o, path);
  return read_scene(std::move(root), path);
}

LoadedScene read_scene(toml::table table, const std::string& path) {
  LoadedScene loaded;
  toml::table& root = loaded.effective;
  root = std::move(table);

  Scene& s = loaded.scene;
  s.name = std::filesystem::path(path).stem().string();
  TomlReader top(root, "", path);
  top.refuse_unknown({"simulation", "materials", "contact", "interactions", "domain", "particles",
                      "lattices", "walls", "output", "screen", "decks", "feed", "shapes",
                      "analysis", "parallel"});

  {
    TomlReader r(top.table("simulation"), "simulation", path);
    s.end_time = r.number("end_time", std::nullopt, non_negative, ">= 0 s");
    s.time_step = r.number_or_auto("time_step", positive, "a time step > 0 s");
    s.time_step_fraction = r.number(
        "time_step_fraction", 1.0 / 50.0, [](double f) { return f > 0.0 && f <= 1.0; },
        "0 < fraction <= 1 (of the shortest contact duration)");
    s.gravity = r.vector3("gravity", Eigen::Vector3d(0, 0, -9.81));
    if (!s.gravity.allFinite()) r.fail("gravity", "must be finite");
    s.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0));
    s.skin = r.number_or_auto("skin", positive, "a neighbour skin > 0 m");
    s.canonical_order = r.boolean("canonical_order", true);
    r.finish();
  }

  if (toml::array* materials = top.array_of_tables("materials")) {
    for (auto& node : *materials) {
      TomlReader r(*node.as_table(), "materials", path);
      Material m;
      m.name = r.string("name", std::nullopt);
      m.density = r.number("density", std::nullopt, positive, "> 0 kg/m^3");
      if (r.has("youngs_modulus"))
        m.youngs_modulus = r.number("youngs_modulus", std::nullopt, positive,
                                    "> 0 Pa (the Hertz-Mindlin law's E)");
      if (r.has("poisson_ratio"))
        m.poisson_ratio = r.number(
            "poisson_ratio", std::nullopt, [](double v) { return v > -1.0 && v < 0.5; },
            "-1 < nu < 0.5");
      for (const auto& other : s.materials)
        if (other.name == m.name) r.fail("name", fmt::format("\"{}\" is defined twice", m.name));
      s.materials.push_back(m);
      r.finish();
    }
  }
  if (s.materials.empty())
    throw ConfigError(
        fmt::format("{}: [[materials]]: at least one material (name, density) is required", path));

  if (toml::array* shapes = top.array_of_tables("shapes")) {
    for (auto& node : *shapes) {
      TomlReader r(*node.as_table(), "shapes", path);
      ClumpTemplate t;
      t.name = r.string("name", std::nullopt);
      for (const auto& other : s.shapes)
        if (other.name == t.name) r.fail("name", fmt::format("\"{}\" is defined twice", t.name));
      if (r.has("spheres") && r.has("builtin"))
        r.fail("builtin",
               "and spheres both given; allowed: one of them (a built-in shape, or "
               "the member spheres)");
      if (r.has("spheres")) {
        toml::array* spheres = r.table_array_of_arrays("spheres");
        for (auto& row : *spheres) {
          const auto* a = row.as_array();
          if (!a || a->size() != 4)
            r.fail("spheres", "each member is [x, y, z, radius] in the body frame");
          double v[4];
          for (std::size_t k = 0; k < 4; ++k) {
            const auto value = a->get(k)->value<double>();
            if (!value || !std::isfinite(*value))
              r.fail("spheres", "each member is [x, y, z, radius]: four numbers");
            v[k] = *value;
          }
          if (!(v[3] > 0.0)) r.fail("spheres", "a member's radius must be > 0");
          t.members.push_back({{v[0], v[1], v[2]}, v[3]});
        }
        if (t.members.empty()) r.fail("spheres", "at least one member sphere");
      } else {
        const std::string builtin = r.string("builtin", std::nullopt);
        const double aspect = r.number(
            "aspect", 1.5, [](double a) { return a >= 1.0 && a <= 2.0; },
            "1..2 (dimer: length / width)");
        const int count = static_cast<int>(r.integer("count", 4, 2));
        if (count > 1000) r.fail("count", fmt::format("is {}; allowed: 2 to 1000 spheres", count));
        try {
          t.members = builtin_template(builtin, aspect, count).members;
        } catch (const std::invalid_argument& e) {
          r.fail("builtin", e.what());
        }
      }
      s.shapes.push_back(t);
      r.finish();
    }
  }

  // where [contact]'s and [contact.wall]'s kinds of law were chosen, for the messages
  std::string hertz_chosen, wall_chosen;
  {
    TomlReader r(top.table("contact"), "contact", path);
    toml::table* wall_table = nullptr;
    s.particle_law = read_law(r, nullptr);
    if (s.particle_law.hertz()) hertz_chosen = r.where("law") + "contact.law";
    wall_table = &r.table("wall");
    if (r.has("cohesion")) {
      TomlReader c(r.table("cohesion"), "contact.cohesion", path);
      s.cohesion = read_cohesion(c);
      c.finish();
    }
    r.finish();
    TomlReader w(*wall_table, "contact.wall", path);
    s.wall_law = read_law(w, &s.particle_law);
    wall_chosen = w.has("law") ? w.where("law") + "contact.wall.law" : hertz_chosen;
    s.wall_material = material_index(s, w, 0);
    w.finish();
  }

  std::vector<Interaction> interactions;
  if (toml::array* list = top.array_of_tables("interactions")) {
    for (auto& node : *list) {
      TomlReader r(*node.as_table(), "interactions", path);
      Interaction i;
      i.at = r.where("materials");
      const auto names = r.string_pair("materials");
      i.a = material_named(s, r, "materials", names[0]);
      i.b = material_named(s, r, "materials", names[1]);
      for (const Interaction& other : interactions)
        if ((other.a == i.a && other.b == i.b) || (other.a == i.b && other.b == i.a))
          r.fail("materials", fmt::format("[\"{}\", \"{}\"] is given twice; allowed: each pair "
                                          "once, in either order",
                                          names[0], names[1]));
      if (r.has("law")) i.law_chosen = r.where("law") + "interactions.law";
      i.reader = std::make_shared<TomlReader>(std::move(r));
      interactions.push_back(i);
    }
  }

  if (top.has("screen")) {
    if (top.has("domain"))
      top.fail("domain", "a screen scene derives its domain from [screen]; remove [domain]");
    TomlReader screen(top.table("screen"), "screen", path);
    read_screen(screen, s);
    if (top.has("feed")) {
      TomlReader feed(top.table("feed"), "feed", path);
      read_feed(feed, s);
    }
    if (toml::array* decks = top.array_of_tables("decks")) read_lower_decks(top, *decks, s);
    TomlReader analysis(top.table("analysis"), "analysis", path);
    read_analysis(analysis, s);
    derive_screen_domain(s);
  } else {
    for (const char* needs_screen : {"feed", "analysis", "decks"})
      if (top.has(needs_screen)) top.fail(needs_screen, "needs a [screen] to feed and to analyse");
    {
      TomlReader r(top.table("domain"), "domain", path);
      s.domain_lower = r.vector3("lower", std::nullopt);
      s.domain_upper = r.vector3("upper", std::nullopt);
      s.periodic = r.bool3("periodic", {false, false, false});
      for (int a = 0; a < 3; ++a)
        if (!(s.domain_upper[a] > s.domain_lower[a]))
          r.fail("upper", fmt::format("must be above domain.lower along {}", "xyz"[a]));
      r.finish();
    }
  }

  if (toml::array* particles = top.array_of_tables("particles")) {
    for (auto& node : *particles) {
      TomlReader r(*node.as_table(), "particles", path);
      ParticleSpec p;
      p.position = r.vector3("position", std::nullopt);
      check_inside(s, r, "position", p.position);
      p.velocity = r.vector3("velocity", Eigen::Vector3d::Zero());
      p.angular_velocity = r.vector3("angular_velocity", Eigen::Vector3d::Zero());
      if (r.has("shape") && r.has("radius"))
        r.fail("radius",
               "and shape both given; allowed: one of them (a sphere's radius, or a "
               "clump's shape with its diameter)");
      if (r.has("shape")) {
        p.shape = shape_index(s, r);
        p.diameter = r.number("diameter", 0.0, non_negative,
                              ">= 0 m (volume-equivalent; 0: the shape as given)");
        const Eigen::Vector3d xyz = r.vector3("orientation_axis", Eigen::Vector3d(1, 0, 0));
        const double angle = r.number("orientation_angle_deg", 0.0, finite, "degrees");
        if (!(xyz.norm() > 0)) r.fail("orientation_axis", "must be a non-zero vector");
        const Eigen::AngleAxisd turn(angle * std::numbers::pi / 180.0, xyz.normalized());
        const Eigen::Quaterniond q(turn);
        p.orientation = {q.w(), q.x(), q.y(), q.z()};
        const MassProperties m = mass_properties(s.shapes[p.shape].members);
        p.radius = 0.5 * (p.diameter > 0 ? p.diameter : m.volume_equivalent_diameter);
      } else {
        p.radius = r.number("radius", std::nullopt, positive, "> 0 m");
      }
      p.material = material_index(s, r, 0);
      p.fixed_rotation = r.boolean("fixed_rotation", false);
      if (!p.position.allFinite() || !p.velocity.allFinite() || !p.angular_velocity.allFinite())
        r.fail("position", "position and velocities must be finite");
      s.particles.push_back(p);
      r.finish();
    }
  }

  if (toml::array* lattices = top.array_of_tables("lattices")) {
    for (auto& node : *lattices) {
      TomlReader r(*node.as_table(), "lattices", path);
      LatticeSpec l;
      l.origin = r.vector3("origin", std::nullopt);
      l.counts = r.int3("counts", 1);
      l.spacing = r.number("spacing", std::nullopt, positive, "> 0 m");
      l.radius = r.number("radius", std::nullopt, positive, "> 0 m");
      l.material = material_index(s, r, 0);
      l.jitter = r.number("jitter", 0.0, non_negative, ">= 0 m");
      l.velocity = r.vector3("velocity", Eigen::Vector3d::Zero());
      l.random_speed = r.number("random_speed", 0.0, non_negative, ">= 0 m/s");
      if (2.0 * l.radius + 2.0 * l.jitter > l.spacing)
        r.fail("spacing",
               fmt::format("must be at least 2 (radius + jitter) = {:g} m so that no two "
                           "spheres start overlapping",
                           2.0 * (l.radius + l.jitter)));
      check_inside(s, r, "origin", l.origin);
      const Eigen::Vector3d last =
          l.origin + l.spacing * Eigen::Vector3d(l.counts[0] - 1, l.counts[1] - 1, l.counts[2] - 1);
      check_inside(s, r, "counts", last);
      s.lattices.push_back(l);
      r.finish();
    }
  }

  if (toml::array* walls = top.array_of_tables("walls")) {
    for (auto& node : *walls) {
      TomlReader r(*node.as_table(), "walls", path);
      PlaneWall w;
      w.point = r.vector3("point", std::nullopt);
      w.normal = unit(r, "normal", std::nullopt);
      w.material = material_index(s, r, s.wall_material);
      if (r.has("vibration")) {
        TomlReader v(r.table("vibration"), "walls.vibration", path);
        const double amplitude = v.number("amplitude", std::nullopt, non_negative, ">= 0 m");
        const double frequency = v.number("frequency", std::nullopt, non_negative, ">= 0 Hz");
        w.motion = HarmonicMotion::linear(amplitude, frequency, unit(v, "direction", w.normal));
        v.finish();
      }
      s.walls.push_back(w);
      r.finish();
    }
  }

  {
    TomlReader r(top.table("output"), "output", path);
    s.checkpoint_interval = r.number("checkpoint_interval", 0.0, non_negative,
                                     ">= 0 s (0: at the end of the run and on exit 3 only)");
    s.snapshot_interval =
        r.number("snapshot_interval", 0.0, non_negative, ">= 0 s (0: no particles.h5)");
    s.compression = static_cast<int>(r.integer("compression", 4, 0));
    if (s.compression > 9)
      r.fail("compression", "is above 9; allowed: deflate level 0 (none) to 9");
    s.final_state = r.boolean("final_state", true);
    s.trace_interval = r.number("trace_interval", 0.0, non_negative, ">= 0 s (0: no trace)");
    r.finish();
  }

  {
    TomlReader r(top.table("parallel"), "parallel", path);
    s.parallel.metis = r.choice("partitioner", "metis", {"metis", "prefix"}) == 0;
    s.parallel.rebalance_interval = r.integer("rebalance_interval", 2000, 1);
    s.parallel.imbalance_tolerance = r.number(
        "imbalance_tolerance", 1.1, [](double v) { return v >= 1.0 && std::isfinite(v); },
        ">= 1 (max / mean cost per rank)");
    r.finish();
  }

  top.finish();
  if (!std::isfinite(s.end_time)) top.fail("simulation", "end_time must be finite");
  resolve_laws(s, interactions, hertz_chosen, wall_chosen);
  return loaded;
}

}  // namespace screendem
