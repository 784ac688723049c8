#include "sweep.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "belay/config/load.hpp"
#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/run/setup.hpp"

namespace belay::app::bench {

namespace fs = std::filesystem;
using config::ConfigError;
using config::Location;
using config::Node;
using config::Option;
using config::Options;
using config::Schema;

const char* const sweep_format_help =
    R"(Sweep file (YAML; paths are relative to the file that names them):
  time_limit: 600          # s of wall time per run (default 600); a problem may set its own
  jobs: 2                  # runs at once (default: the number of cores; -j overrides)
  repeat: 1                # runs per combination (tables show the median times)
  set: {key.path: value}   # --set assignments for every run
  solve: {jit: true, threads: 2}   # belay solve's --jit and --threads for every run
  problems:                # required
    - name: B1                              # required, unique
      config: ../problems/cart_pole.yaml    # the problem config
      set: {solver.options.max_iter: 500}   # --set assignments for this problem
      time_limit: 120
      sizes: {name: N, key: horizon.intervals, values: [25, 50, 100]}   # --set key=value
    - name: B4
      sizes:                                # or one entry per size
        name: n
        values:
          - {value: 1, config: hanging_chain_n1.yaml}     # another config,
          - {value: 2, overlays: [n2.yaml], set: {...}}  # files merged over it, --set
  transcriptions:          # each: name (default: the plugin), plugin, options, only, exclude,
    - {name: ms, plugin: multiple_shooting}              # optional
    - {name: hs, plugin: direct_collocation, options: {method: hermite_simpson},
       uses_integrator: false}              # one run, whatever the integrators
  integrators: [{plugin: rk4}]
  solvers: [{plugin: ipopt, options: {tol: 1.0e-8}}]
  exclude: [{problem: B4, transcription: hs}]   # runs matching any pattern are left out
  only: [...]              # if given, runs must match one of these patterns
An axis left out keeps the problem's own section. An axis entry whose plugin is the problem's
merges its options over the problem's; another plugin replaces the section. A pattern maps
problem, size, transcription, integrator, solver to a name or a list of names (entry names or
plugin names; sizes by value); problems and axis entries may carry their own only: and
exclude: (a pattern or a list), which apply to their runs. optional: true leaves an entry out,
with a note, when its plugin is not installed.)";

namespace {

const std::vector<std::string> axes = {"problem", "size", "transcription", "integrator", "solver"};

// ---- flow YAML ----

bool plain_ok(const std::string& s) {
  if (s.empty() || s == "-" || s == "~") return false;
  if (s.find_first_of(",[]{}#&*!|>'\"%@`:\n\r\t\\") != std::string::npos) return false;
  if (s.front() == ' ' || s.back() == ' ' || s.front() == '?' || s.front() == '-') {
    // "-1.5" is a number; "- x" and "-x" would not survive every YAML context.
    const bool number = s.size() > 1 && s.front() == '-' &&
                        (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.');
    if (!number) return false;
  }
  return true;
}

std::string quote(const std::string& s) {
  std::string r = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        r += "\\\"";
        break;
      case '\\':
        r += "\\\\";
        break;
      case '\n':
        r += "\\n";
        break;
      case '\t':
        r += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          r += fmt::format("\\x{:02x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          r += c;
    }
  }
  return r + "\"";
}

// ---- rules ----

struct PatternKey {
  std::string axis;
  std::vector<std::string> values;
  Location where;
  std::string path;
};
using Pattern = std::vector<PatternKey>;

struct Rules {
  std::vector<Pattern> only, exclude;
};

// Which names a run has on each axis: an entry's name and its plugin both match.
struct RunNames {
  std::map<std::string, std::vector<std::string>> names;
};

bool matches(const Pattern& p, const RunNames& r) {
  for (const auto& k : p) {
    const auto& have = r.names.at(k.axis);
    const bool any = std::any_of(k.values.begin(), k.values.end(), [&](const std::string& v) {
      return std::find(have.begin(), have.end(), v) != have.end();
    });
    if (!any) return false;
  }
  return true;
}

bool allowed(const Rules& rules, const RunNames& r) {
  if (!rules.only.empty() && std::none_of(rules.only.begin(), rules.only.end(),
                                          [&](const Pattern& p) { return matches(p, r); }))
    return false;
  return std::none_of(rules.exclude.begin(), rules.exclude.end(),
                      [&](const Pattern& p) { return matches(p, r); });
}

Schema pattern_schema() {
  Schema s;
  for (const auto& a : axes) s.add(Option::any(a).doc("A name or a list of names"));
  return s;
}

// A pattern (a map) or a list of them.
std::vector<Pattern> parse_patterns(const Node* node, const std::string& path) {
  std::vector<Pattern> out;
  if (!node || node->is_null()) return out;
  std::vector<std::pair<const Node*, std::string>> maps;
  if (node->is_map()) {
    maps.emplace_back(node, path);
  } else if (node->is_sequence()) {
    for (std::size_t i = 0; i < node->items().size(); ++i)
      maps.emplace_back(&node->items()[i], config::index_key(path, i));
  } else {
    throw ConfigError(node->location(), path,
                      "expected a pattern {problem: ..., solver: ...} or a list of them, got " +
                          node->describe());
  }
  for (const auto& [m, p] : maps) {
    if (!m->is_map())
      throw ConfigError(m->location(), p, "expected a pattern (a map), got " + m->describe());
    (void)config::validate(*m, pattern_schema(), p);  // unknown keys
    if (m->entries().empty()) throw ConfigError(m->location(), p, "an empty pattern matches all");
    Pattern pat;
    for (const auto& e : m->entries()) {
      PatternKey k{e.key, {}, e.value.location(), config::join_key(p, e.key)};
      if (e.value.is_scalar()) {
        k.values.push_back(e.value.text());
      } else if (e.value.is_sequence() && !e.value.items().empty()) {
        for (const auto& v : e.value.items()) {
          if (!v.is_scalar())
            throw ConfigError(v.location(), k.path, "expected a name, got " + v.describe());
          k.values.push_back(v.text());
        }
      } else {
        throw ConfigError(e.value.location(), k.path,
                          "expected a name or a list of names, got " + e.value.describe());
      }
      pat.push_back(std::move(k));
    }
    out.push_back(std::move(pat));
  }
  return out;
}

Rules parse_rules(const Options& o) {
  Rules r;
  if (o.has("only")) {
    const Node n = o.get<Node>("only");
    r.only = parse_patterns(&n, o.path("only"));
  }
  if (o.has("exclude")) {
    const Node n = o.get<Node>("exclude");
    r.exclude = parse_patterns(&n, o.path("exclude"));
  }
  return r;
}

// ---- names, paths, assignments ----

void check_name(const std::string& name, const Location& where, const std::string& path) {
  const bool ok = !name.empty() && name != "-" && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
           c == '+';
  });
  if (!ok)
    throw ConfigError(where, path,
                      "'" + name + "' is not a usable name (letters, digits, _ - . + only)");
}

// A path as written in a config: relative to the file that holds it.
fs::path resolve(const std::string& value, const Location& where, const std::string& path) {
  fs::path p(value);
  if (p.is_relative() && !where.file.empty()) p = fs::path(where.file).parent_path() / p;
  p = p.lexically_normal();
  if (!fs::is_regular_file(p)) throw ConfigError(where, path, "no such file: " + p.string());
  return p;
}

// `set:` — {key.path: value}, each an assignment as --set makes it.
void parse_sets(const Node* node, const std::string& path, std::vector<Assignment>& out) {
  if (!node || node->is_null()) return;
  if (!node->is_map())
    throw ConfigError(node->location(), path,
                      "expected a map {key.path: value}, got " + node->describe());
  for (const auto& e : node->entries()) {
    (void)config::parse_path(e.key, e.key_location);  // a malformed key path is an error here
    out.push_back({e.key + "=" + flow_yaml(e.value), e.value.location()});
  }
}

// Merging `overlay` over a document is the same as assigning each of its leaves (maps merge, all
// else replaces), so an overlay becomes assignments that keep their places in the overlay file.
void flatten(const Node& n, const std::string& prefix, std::vector<Assignment>& out) {
  if (n.is_map()) {
    for (const auto& e : n.entries()) {
      if (e.key.find_first_of(".[]=") != std::string::npos)
        throw ConfigError(e.key_location, prefix,
                          "key '" + e.key + "' cannot be given on a command line (. [ ] =)");
      flatten(e.value, prefix.empty() ? e.key : prefix + "." + e.key, out);
    }
    return;
  }
  out.push_back({prefix + "=" + flow_yaml(n), n.location()});
}

// ---- axes ----

struct Entry {
  std::string name, plugin;
  Node options;  // null: none given
  bool uses_integrator = true;
  bool available = true;
  bool implicit = false;  // the axis is not in the sweep: the problem's own section
  Rules rules;
  Location where;
};

Schema entry_schema(bool transcription) {
  Schema s{Option::string("name").doc("Name in tables and patterns (default: the plugin)"),
           Option::string("plugin").required().doc("The plugin"),
           Option::any("options").doc("The plugin's options"),
           Option::any("only").doc("Patterns; this entry's runs must match one"),
           Option::any("exclude").doc("Patterns; this entry's runs must match none"),
           Option::boolean("optional")
               .default_value(false)
               .doc("Leave the entry out (with a note) if its plugin is not installed")};
  if (transcription)
    s.add(Option::boolean("uses_integrator")
              .default_value(true)
              .doc("false: one run per transcription, whatever the integrators"));
  return s;
}

std::vector<Entry> parse_axis(const Node& doc, const Options& top, const std::string& key,
                              const char* kind, plugin::Registry& registry,
                              std::vector<std::string>& notes) {
  std::vector<Entry> out;
  // In the document, not merely defaulted (to an empty list) by the schema.
  if (!doc.find(key)) {
    Entry e;
    e.implicit = true;
    out.push_back(std::move(e));
    return out;
  }
  const auto items = top.get<std::vector<Options>>(key);
  if (items.empty()) throw top.error(key, "is empty (leave it out to keep the problems' own)");
  std::map<std::string, std::string> seen;
  for (const Options& o : items) {
    Entry e;
    e.plugin = o.get<std::string>("plugin");
    e.name = o.get_or<std::string>("name", e.plugin);
    e.where = o.location();
    check_name(e.name, o.has("name") ? o.location("name") : o.location("plugin"),
               o.path(o.has("name") ? "name" : "plugin"));
    if (auto [it, fresh] = seen.emplace(e.name, o.path()); !fresh)
      throw o.error(o.has("name") ? "name" : "plugin", "the name '" + e.name +
                                                           "' is also that of " + it->second +
                                                           "; give each entry its own name");
    if (o.has("options")) {
      e.options = o.get<Node>("options");
      if (!e.options.is_null() && !e.options.is_map())
        throw o.error("options",
                      "expected a map of the plugin's options, got " + e.options.describe());
    }
    if (o.find("uses_integrator")) e.uses_integrator = o.get<bool>("uses_integrator");
    e.rules = parse_rules(o);
    if (!registry.try_find(kind, e.plugin)) {
      if (!o.get<bool>("optional")) {
        try {
          (void)registry.find(kind, e.plugin);
        } catch (const plugin::PluginError& err) {
          throw o.error("plugin", err.what());
        }
      }
      e.available = false;
      notes.push_back(fmt::format("{}: the {} plugin '{}' is not installed; '{}' is left out",
                                  o.path(), kind, e.plugin, e.name));
    }
    out.push_back(std::move(e));
  }
  return out;
}

// ---- problems ----

struct Size {
  std::string value;  // "" when the problem has no sizes
  fs::path config;    // empty: the problem's
  std::vector<Assignment> sets;
};

struct Problem {
  std::string name;
  fs::path config;
  std::string size_name, size_key;
  std::vector<Size> sizes;
  std::vector<Assignment> sets;
  std::optional<double> time_limit;
  Rules rules;
  Location where;
};

Schema problem_entry_schema() {
  return Schema{Option::string("name").required().doc("Name in tables, plots and patterns"),
                Option::string("config").doc("The problem config (YAML)"),
                Option::any("sizes").doc("{name, key, values} or {name, values: [{value, ...}]}"),
                Option::any("set").doc("{key.path: value} for every run of the problem"),
                Option::real("time_limit").min(0).doc("s of wall time per run"),
                Option::any("only").doc("Patterns; this problem's runs must match one"),
                Option::any("exclude").doc("Patterns; this problem's runs must match none")};
}

void parse_sizes(const Node* node, const std::string& path, Problem& p) {
  if (!node || node->is_null()) {
    p.sizes.push_back({});
    return;
  }
  const Schema outer{Option::string("name").doc("What the size is called (N, n, ...)"),
                     Option::string("key").doc("The config key each value is assigned to"),
                     Option::any("values").required().doc("The values")};
  const Options o = config::validate(*node, outer, path);
  const Node values = o.get<Node>("values");
  if (!values.is_sequence() || values.items().empty())
    throw o.error("values", "expected a non-empty list, got " + values.describe());
  std::set<std::string> seen;
  auto add = [&](Size s, const Node& at, const std::string& at_path) {
    if (!seen.insert(s.value).second)
      throw ConfigError(at.location(), at_path, "the size '" + s.value + "' is given twice");
    p.sizes.push_back(std::move(s));
  };
  if (o.has("key")) {
    p.size_key = o.get<std::string>("key");
    (void)config::parse_path(p.size_key, o.location("key"));
    const auto dot = p.size_key.find_last_of('.');
    p.size_name = o.get_or<std::string>(
        "name", dot == std::string::npos ? p.size_key : p.size_key.substr(dot + 1));
    for (std::size_t i = 0; i < values.items().size(); ++i) {
      const Node& v = values.items()[i];
      const std::string vp = config::index_key(o.path("values"), i);
      if (!v.is_scalar())
        throw ConfigError(v.location(), vp,
                          "expected a value for '" + p.size_key + "', got " + v.describe() +
                              " (entries are maps without key:)");
      Size s;
      s.value = v.text();
      s.sets.push_back({p.size_key + "=" + flow_yaml(v), v.location()});
      add(std::move(s), v, vp);
    }
    return;
  }
  p.size_name = o.get_or<std::string>("name", "size");
  const Schema inner{Option::any("value").required().doc("The size, in tables and plots"),
                     Option::string("config").doc("A config replacing the problem's"),
                     Option::string_vector("overlays").doc("Files merged over the config"),
                     Option::any("set").doc("{key.path: value}")};
  for (std::size_t i = 0; i < values.items().size(); ++i) {
    const Node& v = values.items()[i];
    const std::string vp = config::index_key(o.path("values"), i);
    const Options so = config::validate(v, inner, vp);
    const Node value = so.get<Node>("value");
    if (!value.is_scalar())
      throw so.error("value", "expected a number or a word, got " + value.describe());
    Size s;
    s.value = value.text();
    if (so.has("config"))
      s.config = resolve(so.get<std::string>("config"), so.location("config"), so.path("config"));
    if (so.has("overlays")) {
      const auto files = so.get<std::vector<std::string>>("overlays");
      for (std::size_t k = 0; k < files.size(); ++k) {
        const std::string fp = config::index_key(so.path("overlays"), k);
        const Node overlay = config::load_file(resolve(files[k], so.location("overlays"), fp));
        if (!overlay.is_map())
          throw ConfigError(overlay.location(), "",
                            "an overlay must be a map, got " + overlay.describe());
        flatten(overlay, "", s.sets);
      }
    }
    if (so.has("set")) {
      const Node n = so.get<Node>("set");
      parse_sets(&n, so.path("set"), s.sets);
    }
    add(std::move(s), value, so.path("value"));
  }
}

// ---- building every run once, as the child will ----

std::string section_plugin(const Node& doc, const std::string& section) {
  const Node* s = doc.find(section);
  const Node* p = s && s->is_map() ? s->find("plugin") : nullptr;
  return p && p->is_scalar() ? p->text() : std::string();
}

void axis_sets(const Node& doc, const std::string& section, const Entry& e,
               std::vector<Assignment>& out) {
  if (e.implicit) return;
  if (section_plugin(doc, section) == e.plugin) {
    if (e.options.is_map()) flatten(e.options, section + ".options", out);
    return;
  }
  Node n = Node::map();
  n.set("plugin", Node::scalar(e.plugin));
  if (!e.options.is_null()) n.set("options", e.options);
  // The plugin is known by now, so what can still be wrong is in the options.
  out.push_back(
      {section + "=" + flow_yaml(n), e.options.is_null() ? e.where : e.options.location()});
}

// A config error found while building a run, moved to where the sweep wrote the assignment.
[[noreturn]] void relocate(const ConfigError& e, const std::vector<Assignment>& sets,
                           const std::string& label) {
  std::vector<config::Issue> issues;
  for (config::Issue is : e.issues()) {
    const std::string& f = is.location.file;
    if (f.rfind("--set ", 0) == 0) {
      const std::string text = f.substr(6);
      for (const auto& a : sets)
        if (a.text == text) {
          is.location = a.where;
          break;
        }
      is.message += " (in run " + label + ", as --set " + text + ")";
    } else {
      is.message += " (in run " + label + ")";
    }
    issues.push_back(std::move(is));
  }
  throw ConfigError(std::move(issues));
}

std::string slug(const std::string& s) {
  std::string r;
  for (char c : s)
    r += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
  return r;
}

}  // namespace

std::vector<std::string> solve_command(const std::string& exe, const Run& run,
                                       const fs::path& out_dir) {
  std::vector<std::string> argv = {exe, "solve", run.config.string()};
  argv.insert(argv.end(), run.solve_flags.begin(), run.solve_flags.end());
  for (const auto& a : run.sets) {
    argv.push_back("--set");
    argv.push_back(a.text);
  }
  argv.push_back("-o");
  argv.push_back(out_dir.string());
  return argv;
}

std::string flow_yaml(const Node& n) {
  switch (n.kind()) {
    case Node::Kind::null:
      return "null";
    case Node::Kind::scalar:
      return n.quoted() || !plain_ok(n.text()) ? quote(n.text()) : n.text();
    case Node::Kind::sequence: {
      std::string r = "[";
      for (std::size_t i = 0; i < n.items().size(); ++i)
        r += (i ? ", " : "") + flow_yaml(n.items()[i]);
      return r + "]";
    }
    case Node::Kind::map: {
      std::string r = "{";
      for (std::size_t i = 0; i < n.entries().size(); ++i) {
        const auto& e = n.entries()[i];
        r += (i ? ", " : "") + (plain_ok(e.key) ? e.key : quote(e.key)) + ": " + flow_yaml(e.value);
      }
      return r + "}";
    }
  }
  return "null";
}

Sweep load_sweep(const fs::path& file, plugin::Registry& registry) {
  Sweep sw;
  sw.file = file;
  const Node doc = config::load_file(file);
  const Schema top_schema{
      Option::list("problems", problem_entry_schema()).required().doc("The problems"),
      Option::list("transcriptions", entry_schema(true)),
      Option::list("integrators", entry_schema(false)),
      Option::list("solvers", entry_schema(false)),
      Option::any("only").doc("Patterns; every run must match one"),
      Option::any("exclude").doc("Patterns; no run may match one"),
      Option::any("set").doc("{key.path: value} for every run"),
      Option::map("solve", Schema{Option::boolean("jit").doc("belay solve --jit for every run"),
                                  Option::integer("threads").min(1).max(64).doc(
                                      "belay solve --threads for every run")})
          .doc("belay solve's own flags for every run"),
      Option::real("time_limit").default_value(600.0).min(0).doc("s of wall time per run"),
      Option::integer("jobs").min(1).doc("Runs at once (default: the number of cores)"),
      Option::integer("repeat").default_value(1).min(1).doc("Runs per combination")};
  const Options top = config::validate(doc, top_schema);
  sw.time_limit = top.get<double>("time_limit");
  if (!(sw.time_limit > 0)) throw top.error("time_limit", "must be > 0");
  sw.jobs = top.get_or<int>("jobs", 0);
  sw.repeat = top.get<int>("repeat");
  std::vector<std::string> flags;
  if (top.has("solve")) {
    const Options so = top.get<Options>("solve");
    if (so.get_or<bool>("jit", false)) flags.push_back("--jit");
    if (so.has("threads")) {
      flags.push_back("--threads");
      flags.push_back(std::to_string(so.get<int>("threads")));
    }
  }
  const Rules global = parse_rules(top);
  std::vector<Assignment> global_sets;
  if (top.has("set")) {
    const Node n = top.get<Node>("set");
    parse_sets(&n, "set", global_sets);
  }

  // Problems.
  std::vector<Problem> problems;
  std::map<std::string, std::string> seen;
  const auto items = top.get<std::vector<Options>>("problems");
  if (items.empty()) throw top.error("problems", "is empty");
  for (const Options& o : items) {
    Problem p;
    p.name = o.get<std::string>("name");
    p.where = o.location();
    check_name(p.name, o.location("name"), o.path("name"));
    if (auto [it, fresh] = seen.emplace(p.name, o.path()); !fresh)
      throw o.error("name", "the name '" + p.name + "' is also that of " + it->second);
    if (o.has("config"))
      p.config = resolve(o.get<std::string>("config"), o.location("config"), o.path("config"));
    if (o.has("set")) {
      const Node n = o.get<Node>("set");
      parse_sets(&n, o.path("set"), p.sets);
    }
    if (o.has("time_limit")) {
      p.time_limit = o.get<double>("time_limit");
      if (!(*p.time_limit > 0)) throw o.error("time_limit", "must be > 0");
    }
    p.rules = parse_rules(o);
    const Node sizes = o.get_or<Node>("sizes", Node{});
    parse_sizes(&sizes, o.path("sizes"), p);
    for (const Size& s : p.sizes)
      if (p.config.empty() && s.config.empty())
        throw o.error("config", "missing: give the problem a config (or every size its own)");
    problems.push_back(std::move(p));
  }

  // Axes.
  const std::vector<Entry> transcriptions =
      parse_axis(doc, top, "transcriptions", "transcription", registry, sw.notes);
  const std::vector<Entry> integrators =
      parse_axis(doc, top, "integrators", "integrator", registry, sw.notes);
  const std::vector<Entry> solvers =
      parse_axis(doc, top, "solvers", "nlp_solver", registry, sw.notes);

  // Every name a pattern uses must exist (a typo would silently match nothing).
  std::map<std::string, std::set<std::string>> known;
  for (const auto& p : problems) known["problem"].insert(p.name);
  auto add_axis = [&](const std::string& axis, const std::vector<Entry>& es) {
    for (const auto& e : es)
      if (!e.implicit) known[axis].insert({e.name, e.plugin});
  };
  add_axis("transcription", transcriptions);
  add_axis("integrator", integrators);
  add_axis("solver", solvers);
  for (const auto& p : problems)
    for (const auto& s : p.sizes) known["size"].insert(s.value);
  auto check_rules = [&](const Rules& r) {
    for (const auto* list : {&r.only, &r.exclude})
      for (const auto& pat : *list)
        for (const auto& k : pat) {
          if (!known.count(k.axis) || known.at(k.axis).empty()) continue;  // an implicit axis
          for (const auto& v : k.values)
            if (!known.at(k.axis).count(v)) {
              std::string names;
              for (const auto& n : known.at(k.axis)) names += (names.empty() ? "" : ", ") + n;
              throw ConfigError(k.where, k.path,
                                "no " + k.axis + " is called '" + v + "' (known: " + names + ")");
            }
        }
  };
  check_rules(global);
  for (const auto& p : problems) check_rules(p.rules);
  for (const auto* axis : {&transcriptions, &integrators, &solvers})
    for (const auto& e : *axis) check_rules(e.rules);

  // Expansion: every combination the rules allow, each built once here.
  const Entry no_integrator = [] {
    Entry e;
    e.implicit = true;
    e.name = "-";
    return e;
  }();
  std::map<fs::path, Node> loaded;
  std::set<std::string> slugs;
  int index = 0;
  for (const Problem& p : problems) {
    sw.problems.push_back({p.name, p.config.string(), p.size_name, p.size_key});
    for (const Size& size : p.sizes) {
      const fs::path cfg = size.config.empty() ? p.config : size.config;
      if (!loaded.count(cfg)) loaded.emplace(cfg, config::load_file(cfg));
      // The problem as the sweep-wide, problem and size assignments leave it.
      std::vector<Assignment> base_sets = global_sets;
      base_sets.insert(base_sets.end(), p.sets.begin(), p.sets.end());
      base_sets.insert(base_sets.end(), size.sets.begin(), size.sets.end());
      Node base = loaded.at(cfg);
      const std::string where_label =
          p.name + (size.value.empty() ? "" : " " + p.size_name + "=" + size.value);
      try {
        for (const auto& a : base_sets) config::apply_override(base, a.text);
      } catch (const ConfigError& e) {
        relocate(e, base_sets, where_label);
      }
      for (const Entry& t : transcriptions) {
        if (!t.available) continue;
        std::vector<const Entry*> ints;
        if (t.uses_integrator) {
          for (const Entry& i : integrators)
            if (i.available) ints.push_back(&i);
        } else {
          ints.push_back(&no_integrator);
        }
        for (const Entry* in : ints)
          for (const Entry& s : solvers) {
            if (!s.available) continue;
            auto shown = [&](const Entry& e, const std::string& section) {
              if (!e.implicit) return e.name;
              if (!e.name.empty()) return e.name;
              const std::string n = section_plugin(base, section);
              return n.empty() ? std::string("-") : n;
            };
            Run r;
            r.problem = p.name;
            r.size_name = size.value.empty() ? "" : p.size_name;
            r.size = size.value;
            r.transcription = shown(t, "transcription");
            r.integrator = shown(*in, "integrator");
            r.solver = shown(s, "solver");
            RunNames names;
            names.names["problem"] = {r.problem};
            names.names["size"] = {r.size};
            names.names["transcription"] = {r.transcription, t.plugin};
            names.names["integrator"] = {r.integrator, in->plugin};
            names.names["solver"] = {r.solver, s.plugin};
            if (!allowed(global, names) || !allowed(p.rules, names) || !allowed(t.rules, names) ||
                (in != &no_integrator && !allowed(in->rules, names)) || !allowed(s.rules, names))
              continue;
            r.config = cfg;
            r.sets = base_sets;
            axis_sets(base, "transcription", t, r.sets);
            axis_sets(base, "integrator", *in, r.sets);
            axis_sets(base, "solver", s, r.sets);
            r.time_limit = p.time_limit.value_or(sw.time_limit);
            r.solve_flags = flags;
            const std::string combo = r.transcription + "/" + r.integrator + "/" + r.solver;
            r.label = where_label + " " + combo;
            r.slug = slug(p.name + (size.value.empty() ? "" : "-" + p.size_name + size.value) +
                          "-" + r.transcription + (r.integrator == "-" ? "" : "-" + r.integrator) +
                          "-" + r.solver);
            // Built as the child will build it: same file, same assignments, same plugins.
            Node d = loaded.at(cfg);
            try {
              for (const auto& a : r.sets) config::apply_override(d, a.text);
              (void)run::build_setup(std::move(d), registry);
            } catch (const ConfigError& e) {
              relocate(e, r.sets, r.label);
            } catch (const std::exception& e) {
              throw ConfigError(p.where, "", "run " + r.label + ": " + e.what());
            }
            // Names that differ only in characters a directory name cannot hold stay apart.
            if (!slugs.insert(r.slug).second) r.slug += fmt::format("-{}", index + 1);
            slugs.insert(r.slug);
            for (int k = 0; k < sw.repeat; ++k) {
              Run rk = r;
              rk.index = index++;
              rk.repeat = k;
              if (sw.repeat > 1) {
                rk.label += fmt::format(" #{}", k + 1);
                rk.slug += fmt::format("-r{}", k + 1);
              }
              sw.runs.push_back(std::move(rk));
            }
          }
      }
    }
  }
  if (sw.runs.empty())
    throw ConfigError(doc.location(), "", "the only/exclude rules leave no run to do");
  return sw;
}

}  // namespace belay::app::bench
