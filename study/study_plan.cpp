#include "study/study_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "io/config_error.hpp"
#include "io/scene_config.hpp"
#include "io/toml_reader.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t most_runs = 10000;  // a typo in a grid should not start a million runs

// The node at a path of the study file (const or not), or null.
template <class Table>
auto node_of(Table& root, const StudyNodePath& path) -> decltype(root.get("")) {
  decltype(root.get("")) here = &root;
  for (const auto& step : path) {
    if (!here) return nullptr;
    if (const auto* key = std::get_if<std::string>(&step))
      here = here->as_table() ? here->as_table()->get(*key) : nullptr;
    else
      here = here->as_array() ? here->as_array()->get(std::get<std::size_t>(step)) : nullptr;
  }
  return here;
}

StudyNodePath child(StudyNodePath path, std::variant<std::string, std::size_t> step) {
  path.push_back(std::move(step));
  return path;
}

// A [set] table (or a case's set = { ... }) as one assignment per value: sub-tables are walked
// into (a.b = { c = 1 } sets a.b.c), anything else (arrays of tables too) is set whole.
void flatten(const toml::table& table, const std::string& prefix, const StudyNodePath& at,
             std::vector<StudyAssignment>& out) {
  for (const auto& [key, node] : table) {
    const std::string dotted =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    const StudyNodePath here = child(at, std::string(key.str()));
    if (const auto* sub = node.as_table())
      flatten(*sub, dotted, here, out);
    else
      out.push_back({dotted, here});
  }
}

bool valid_case_name(const std::string& name) {
  if (name.empty() || name.front() == '.' || name.size() > 200) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string("._=+-").find(c) != std::string::npos;
  });
}

// A value in a case's name: its text where that is a short scalar, else its position.
std::string name_part(const toml::node& value, std::size_t index) {
  if (value.is_table() || value.is_array()) return fmt::format("#{}", index + 1);
  std::string text = value_text(value);
  for (char& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '+') c = '_';
  return text.size() > 40 ? fmt::format("#{}", index + 1) : text;
}

// The short name of each varied key in case names: its last part, or the whole key where two
// varied keys end alike.
std::vector<std::string> short_names(const std::vector<std::string>& keys) {
  std::vector<std::string> names;
  for (const auto& k : keys) names.push_back(k.substr(k.rfind('.') + 1));
  for (std::size_t a = 0; a < keys.size(); ++a)
    for (std::size_t b = 0; b < keys.size(); ++b)
      if (a != b &&
          keys[a].substr(keys[a].rfind('.') + 1) == keys[b].substr(keys[b].rfind('.') + 1))
        names[a] = keys[a];
  return names;
}

struct Varied {
  std::string key;
  const toml::array* values;
  StudyNodePath at;  // of the values array
};

}  // namespace

std::string value_text(const toml::node& node) {
  if (auto s = node.as_string()) return s->get();
  if (auto d = node.as_floating_point()) return fmt::format("{}", d->get());
  if (auto i = node.as_integer()) return fmt::format("{}", i->get());
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  std::ostringstream text;
  node.visit([&](const auto& v) { text << toml::toml_formatter(v, toml::format_flags::none); });
  std::string s = text.str();
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

StudyPlan read_study(const fs::path& file, const std::optional<std::string>& out) {
  StudyPlan plan;
  plan.file = file;
  if (fs::is_directory(file))
    throw ConfigError(fmt::format("{}: is a folder, not a study file", file.string()));
  toml::table root = parse_config_file(file.string());
  TomlReader top(root, "", file.string());
  top.refuse_unknown(
      {"name", "base", "out", "mode", "replicates", "fit_length", "set", "vary", "cases"});
  const fs::path here = file.parent_path();
  plan.name = top.string("name", file.stem().string());
  if (!valid_case_name(plan.name))
    top.fail("name", "allowed: letters, digits and . _ = + - (it names the study's folder)");
  const std::string base = top.string("base", std::nullopt);
  plan.base = here / base;
  if (!fs::is_regular_file(plan.base))
    top.fail("base", fmt::format("\"{}\" is not a file (paths are relative to the study file: {})",
                                 base, plan.base.string()));
  // the file's out is read (and checked) even where --out replaces it
  plan.out =
      top.has("out") ? here / top.string("out", std::nullopt) : fs::path("output") / plan.name;
  if (out) plan.out = *out;
  plan.one_at_a_time =
      top.choice("mode", "grid", {"grid", "one_at_a_time"},
                 "(grid: every combination of the [[vary]] values; one_at_a_time: the base, then "
                 "each value of each key with the others at the base)") == 1;
  plan.replicates = static_cast<int>(top.integer("replicates", 0, 0));
  if (plan.replicates > 1000)
    top.fail("replicates", "is above 1000; allowed: 1 to 1000 (seeds 1..R)");
  if (top.has("fit_length"))
    plan.fit_length = top.number(
        "fit_length", std::nullopt, [](double v) { return v > 0.0 && std::isfinite(v); }, "> 0 m");

  if (top.has("set")) flatten(top.table("set"), "", {std::string("set")}, plan.common);

  std::vector<Varied> varied;
  if (toml::array* vary = top.array_of_tables("vary")) {
    for (std::size_t k = 0; k < vary->size(); ++k) {
      toml::table& entry = *vary->get(k)->as_table();
      TomlReader r(entry, "vary", file.string());
      r.refuse_unknown({"key", "values"});
      const std::string key = r.string("key", std::nullopt);
      if (key.empty() || key.front() == '.' || key.back() == '.' ||
          key.find("..") != std::string::npos)
        r.fail("key", fmt::format("\"{}\" is not a dotted key of the run config (e.g. "
                                  "\"screen.vibration.frequency\")",
                                  key));
      for (const auto& v : varied)
        if (v.key == key) r.fail("key", fmt::format("\"{}\" is varied twice", key));
      const toml::node* values_node = entry.get("values");
      if (!values_node) r.fail("values", "is required (an array of the values to run)");
      const toml::array* values = values_node->as_array();
      if (!values || values->empty()) r.fail("values", "must be a non-empty array of values");
      std::set<std::string> seen;
      for (const auto& v : *values)
        if (!seen.insert(value_text(v)).second)
          r.fail("values", fmt::format("{} stands twice", value_text(v)));
      varied.push_back({key, values, {std::string("vary"), k, std::string("values")}});
      plan.varied_keys.push_back(key);
    }
  }
  if (plan.one_at_a_time && varied.empty())
    top.fail("mode", "\"one_at_a_time\" needs at least one [[vary]] table");

  // the base with the study's [set]: for one_at_a_time, a value equal to the base's is the base
  // case
  toml::table base_table = parse_config_file(plan.base.string());
  const std::vector<std::string> shorts = short_names(plan.varied_keys);
  if (!varied.empty() && plan.one_at_a_time) {
    plan.cases.push_back({"base", {}});
    for (std::size_t v = 0; v < varied.size(); ++v) {
      const toml::node* base_value = node_at(base_table, varied[v].key);
      for (const auto& c : plan.common)
        if (c.key == varied[v].key) base_value = node_of(root, c.value);
      for (std::size_t i = 0; i < varied[v].values->size(); ++i) {
        const toml::node& value = *varied[v].values->get(i);
        if (base_value && value_text(*base_value) == value_text(value)) continue;
        plan.cases.push_back(
            {shorts[v] + "=" + name_part(value, i), {{varied[v].key, child(varied[v].at, i)}}});
      }
    }
  } else if (!varied.empty()) {
    std::size_t count = 1;
    for (const auto& v : varied) {
      count *= v.values->size();
      if (count > most_runs)
        top.fail("vary", fmt::format("the grid has more than {} cases", most_runs));
    }
    for (std::size_t n = 0; n < count; ++n) {
      StudyCase c;
      std::size_t rest = n;
      // the last key varies fastest
      std::vector<std::size_t> index(varied.size());
      for (std::size_t v = varied.size(); v-- > 0;) {
        index[v] = rest % varied[v].values->size();
        rest /= varied[v].values->size();
      }
      for (std::size_t v = 0; v < varied.size(); ++v) {
        const toml::node& value = *varied[v].values->get(index[v]);
        c.name += (v ? "_" : "") + shorts[v] + "=" + name_part(value, index[v]);
        c.assignments.push_back({varied[v].key, child(varied[v].at, index[v])});
      }
      plan.cases.push_back(std::move(c));
    }
  }

  if (toml::array* cases = top.array_of_tables("cases")) {
    for (std::size_t k = 0; k < cases->size(); ++k) {
      TomlReader r(*cases->get(k)->as_table(), "cases", file.string());
      StudyCase c;
      c.name = r.string("name", std::nullopt);
      if (!valid_case_name(c.name))
        r.fail("name", fmt::format("\"{}\": allowed: letters, digits and . _ = + - (it names the "
                                   "case's folder)",
                                   c.name));
      // replace = { "screen.vibration" = { ... } }: a table of the run config replaced whole, for
      // variants whose keys differ (a circular stroke has no stroke angle)
      if (r.has("replace"))
        for (const auto& [key, node] : r.table("replace")) {
          const std::string table(key.str());
          if (!node.is_table())
            throw ConfigError(fmt::format(
                "{}cases.replace.\"{}\": must be a table (the run config's table of that dotted "
                "name, replaced whole)",
                r.where(node), table));
          c.assignments.push_back(
              {table, {std::string("cases"), k, std::string("replace"), table}});
        }
      if (r.has("set"))  // after replace: a case may replace a table and set keys in it
        flatten(r.table("set"), "", {std::string("cases"), k, std::string("set")}, c.assignments);
      r.finish();
      for (const auto& a : c.assignments)
        if (std::find(plan.varied_keys.begin(), plan.varied_keys.end(), a.key) ==
            plan.varied_keys.end())
          plan.varied_keys.push_back(a.key);
      plan.cases.push_back(std::move(c));
    }
  }
  if (plan.cases.empty()) plan.cases.push_back({"base", {}});
  std::set<std::string> names;
  for (std::size_t k = 0; k < plan.cases.size(); ++k)
    if (!names.insert(plan.cases[k].name).second) {
      const std::string what = fmt::format("case \"{}\" stands twice", plan.cases[k].name);
      if (top.has("cases")) top.fail("cases", what);
      top.fail("vary", what);
    }
  if (plan.cases.size() * static_cast<std::size_t>(std::max(plan.replicates, 1)) > most_runs)
    top.fail("replicates", fmt::format("the study would have more than {} runs", most_runs));
  if (plan.replicates > 0) {
    auto sets_seed = [](const std::vector<StudyAssignment>& list) {
      return std::any_of(list.begin(), list.end(),
                         [](const auto& a) { return a.key == "simulation.seed"; });
    };
    bool conflict = sets_seed(plan.common);
    for (const auto& c : plan.cases) conflict |= sets_seed(c.assignments);
    if (conflict)
      top.fail("replicates", "sets simulation.seed (1..replicates); do not set or vary it as well");
  }
  top.finish();
  return plan;
}

std::vector<StudyRun> study_runs(const StudyPlan& plan) {
  std::vector<StudyRun> runs;
  for (std::size_t c = 0; c < plan.cases.size(); ++c) {
    const fs::path dir = plan.out / "cases" / plan.cases[c].name;
    if (plan.replicates == 0) {
      runs.push_back({c, std::nullopt, dir, plan.cases[c].name});
      continue;
    }
    for (int seed = 1; seed <= plan.replicates; ++seed)
      runs.push_back({c, seed, dir / fmt::format("seed{}", seed),
                      fmt::format("{} (seed {})", plan.cases[c].name, seed)});
  }
  return runs;
}

toml::table case_config(const StudyPlan& plan, const StudyRun& run) {
  toml::table config = parse_config_file(plan.base.string());
  // parsed again for every case: a value is moved into the config with its source (line and file)
  toml::table study = parse_config_file(plan.file.string());
  auto apply = [&](const StudyAssignment& a) {
    toml::node* value = node_of(study, a.value);
    const auto& at = value->source();
    assign_value(
        config, a.key, std::move(*value),
        fmt::format("{}:{}:{}: {}", plan.file.string(), at.begin.line, at.begin.column, a.key));
  };
  for (const auto& a : plan.common) apply(a);
  for (const auto& a : plan.cases[run.case_index].assignments) apply(a);
  if (run.seed) {
    if (!config.contains("simulation")) config.insert("simulation", toml::table{});
    if (auto* sim = config.get("simulation")->as_table()) sim->insert_or_assign("seed", *run.seed);
  }
  return config;
}

}  // namespace screendem
