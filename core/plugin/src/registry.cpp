#include "belay/plugin/registry.hpp"

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <deque>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>
#include <utility>

#include "belay/config/error.hpp"
#include "belay/config/json.hpp"
#include "belay/config/suggest.hpp"

#ifndef BELAY_PLUGIN_BUILD_DIR
#define BELAY_PLUGIN_BUILD_DIR ""
#endif
#ifndef BELAY_PLUGIN_BUILD_ROOT
#define BELAY_PLUGIN_BUILD_ROOT ""
#endif
#ifndef BELAY_PLUGIN_INSTALL_DIR
#define BELAY_PLUGIN_INSTALL_DIR ""
#endif
#ifndef BELAY_PLUGIN_INSTALL_LIBDIR
#define BELAY_PLUGIN_INSTALL_LIBDIR "lib"
#endif

namespace fs = std::filesystem;

namespace belay::plugin {

int api_version() {
  return BELAY_PLUGIN_API_VERSION;
}

const char* belay_version() {
  return BELAY_VERSION;
}

const char* abi_tag() {
  return BELAY_PLUGIN_ABI_TAG;
}

PluginError::~PluginError() = default;

namespace {

constexpr const char* kEnvVar = "BELAY_PLUGIN_PATH";

/// Boost.DLL wraps dlerror()'s text: "...load() failed (dlerror system message: TEXT): reason".
std::string loader_message(const std::exception& e) {
  std::string s = e.what();
  const std::string marker = "dlerror system message: ";
  const auto start = s.find(marker);
  if (start == std::string::npos) return s;
  std::string inner = s.substr(start + marker.size());
  const auto end = inner.rfind(')');
  if (end != std::string::npos) inner.erase(end);
  return inner;
}

fs::path normal(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

bool is_plugin_file_name(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() > 6 && name.rfind("lib", 0) == 0 && name.substr(name.size() - 3) == ".so";
}

std::string text(const char* s) {
  return s ? s : "";
}

/// What a plugin was built against (or this belay is).
struct Build {
  int api = 0;
  std::string belay;  ///< empty: not recorded (API version 1)
  std::string abi;
};

Build own_build() {
  return {api_version(), belay_version(), abi_tag()};
}

std::string describe_build(const Build& b) {
  if (b.belay.empty())
    return "plugin API version " + std::to_string(b.api) +
           " (which records neither the belay version nor the ABI tag)";
  return "belay " + b.belay + ", plugin API version " + std::to_string(b.api) + ", ABI '" + b.abi +
         "'";
}

/// "<kind> plugin '<name>' <version> was built against <theirs>, but this is <ours>".
std::string built_against(const RecordHeader& h, const Build& theirs) {
  const std::string version = text(h.version);
  const Build ours = own_build();
  const bool same = theirs.api == ours.api && theirs.belay == ours.belay && theirs.abi == ours.abi;
  return text(h.kind) + " plugin '" + text(h.name) + "'" + (version.empty() ? "" : " " + version) +
         " was built against " + describe_build(theirs) +
         (same ? " (the same as this belay)" : ", but this is " + describe_build(ours));
}

std::string refusal(const RecordHeader& h, const Build& theirs, const std::string& what) {
  return "refused, built for " + what + ": " + built_against(h, theirs) +
         "; rebuild the plugin against this belay";
}

std::string interface_refusal(const RecordHeader& h, const Build& theirs, const fs::path& path,
                              const std::string& theirs_interface,
                              const std::string& wanted_interface) {
  return text(h.kind) + " plugin '" + text(h.name) + "' (" + path.string() +
         ") implements interface '" + theirs_interface + "', but '" + wanted_interface +
         "' was requested: " + built_against(h, theirs) +
         "; rebuild the plugin against this belay's headers";
}

struct Loaded {
  std::shared_ptr<boost::dll::shared_library> library;
  const Record* record = nullptr;
  PluginInfo info;
};

/// Keeps the library loaded as long as the object: members are destroyed in reverse order, so the
/// object (whose destructor and deleter live in the library) goes first.
struct Holder {
  std::shared_ptr<boost::dll::shared_library> library;
  std::shared_ptr<void> object;
};

}  // namespace

struct Registry::Impl {
  SearchOptions options;
  std::vector<fs::path> dirs;
  std::vector<std::string> dir_origins;
  std::deque<Loaded> plugins;  // a deque: references stay valid as plugins are added
  std::vector<Problem> problems;
  std::set<fs::path> seen;  // canonical paths of libraries already looked at

  void build_search_path() {
    dirs.clear();
    dir_origins.clear();
    auto add = [&](const fs::path& d, const std::string& origin) {
      if (d.empty()) return;
      const fs::path n = normal(d);
      if (std::find(dirs.begin(), dirs.end(), n) != dirs.end()) return;
      dirs.push_back(n);
      dir_origins.push_back(origin);
    };
    for (const auto& d : options.directories) add(d, "explicit");
    if (options.use_environment) {
      if (const char* env = std::getenv(kEnvVar)) {
        std::string_view s(env);
        while (!s.empty()) {
          const auto colon = s.find(':');
          const std::string_view part = s.substr(0, colon);
          if (!part.empty()) add(fs::path(std::string(part)), kEnvVar);
          if (colon == std::string_view::npos) break;
          s.remove_prefix(colon + 1);
        }
      }
    }
    if (options.use_default_directories)
      for (const auto& d : default_directories()) add(d, "default");
  }

  /// Opens one library and adds its usable plugins; records a problem for the library or for each
  /// refused plugin. With `throw_on_error`, the first problem is thrown as a PluginError instead.
  std::vector<const Loaded*> open(const fs::path& path, bool throw_on_error) {
    std::vector<const Loaded*> added;
    auto fail = [&](std::string reason, std::string kind = {}, std::string name = {},
                    bool incompatible = false) {
      Problem p{path, std::move(reason), std::move(kind), std::move(name), incompatible};
      if (throw_on_error) throw PluginError(p.path.string() + ": " + p.reason);
      problems.push_back(std::move(p));
    };
    const std::string no_record = std::string("not a belay plugin: the library exports no '") +
                                  records_symbol +
                                  "' symbol (a plugin declares itself with BELAY_PLUGIN)";
    // Check the symbol table before running any code of the library. Boost.DLL reads the static
    // symbol table (.symtab), which `strip` removes: without one, the check is done after loading.
    try {
      boost::dll::library_info info(boost::dll::fs::path(path.string()));
      const auto symbols = info.symbols();
      auto has = [&](const char* s) {
        return std::find(symbols.begin(), symbols.end(), s) != symbols.end();
      };
      if (!symbols.empty() && !has(records_symbol) && !has(legacy_record_symbol)) {
        fail(no_record);
        return added;
      }
    } catch (const std::exception& e) {
      fail(std::string("not a loadable shared library (") + e.what() + ")");
      return added;
    }
    auto library = std::make_shared<boost::dll::shared_library>();
    try {
      library->load(boost::dll::fs::path(path.string()),
                    boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
    } catch (const std::exception& e) {
      fail("cannot load: " + loader_message(e));
      return added;
    }
    // dlsym() also searches the library's dependencies; none of belay's libraries defines these
    // symbols, so a hit is the plugin's own.
    if (!library->has(records_symbol)) {
      if (library->has(legacy_record_symbol)) {
        // API version 1: one Record, through a Boost.DLL alias; only its frozen header is read.
        const RecordHeader* header = nullptr;
        try {
          header = library->get_alias<const RecordHeader*()>(legacy_record_symbol)();
        } catch (const std::exception& e) {
          fail(std::string("cannot read the plugin record: ") + e.what());
          return added;
        }
        if (!header) {
          fail("the plugin record function returned null");
          return added;
        }
        const Build theirs{header->api_version, "", ""};
        fail(refusal(*header, theirs, "another plugin API version"), text(header->kind),
             text(header->name), true);
        return added;
      }
      fail(no_record);
      return added;
    }
    const RecordList* list = nullptr;
    try {
      list = library->get<const RecordList*()>(records_symbol)();
    } catch (const std::exception& e) {
      fail(std::string("cannot read the plugin records: ") + e.what());
      return added;
    }
    if (!list || list->count == 0 || !list->records) {
      fail("the library exports '" + std::string(records_symbol) + "' but no plugin record");
      return added;
    }
    for (std::size_t i = 0; i < list->count; ++i) {
      const Record* record = list->records[i];
      if (!record) {
        fail("plugin record " + std::to_string(i) + " is null");
        continue;
      }
      const RecordHeader header{record->api_version, record->kind, record->name, record->version};
      const std::string kind = text(record->kind);
      const std::string name = text(record->name);
      // belay_version and abi_tag are frozen from API version 2 on, which introduced this
      // symbol: every record reached through it has them.
      const Build theirs{record->api_version, text(record->belay_version), text(record->abi_tag)};
      const Build ours = own_build();
      if (theirs.api != ours.api) {
        fail(refusal(header, theirs, "another plugin API version"), kind, name, true);
        continue;
      }
      if (theirs.belay != ours.belay) {
        fail(refusal(header, theirs, "another belay version"), kind, name, true);
        continue;
      }
      if (theirs.abi != ours.abi) {
        fail(refusal(header, theirs, "another compiler or standard library (ABI tag)"), kind, name,
             true);
        continue;
      }
      if (kind.empty() || name.empty()) {
        fail("plugin record " + std::to_string(i) + " has an empty kind or name", kind, name);
        continue;
      }
      const std::string interface = text(record->interface);
      const auto required =
          std::find_if(options.interfaces.begin(), options.interfaces.end(),
                       [&](const auto& ki) { return ki.first == kind && ki.second != interface; });
      if (required != options.interfaces.end()) {
        fail(interface_refusal(header, theirs, path, interface, required->second), kind, name,
             true);
        continue;
      }
      const Loaded* other = nullptr;
      for (const auto& p : plugins)
        if (p.info.kind == kind && p.info.name == name) other = &p;
      if (other) {
        fail(kind + " plugin '" + name + "' is already provided by " + other->info.path.string() +
                 (other->info.path == path ? "" : " (earlier in the search path)") + "; ignored",
             kind, name);
        continue;
      }
      Loaded loaded;
      loaded.library = library;
      loaded.record = record;
      loaded.info.kind = kind;
      loaded.info.name = name;
      loaded.info.version = text(record->version);
      loaded.info.doc = text(record->doc);
      loaded.info.interface = interface;
      loaded.info.api_version = record->api_version;
      loaded.info.belay_version = theirs.belay;
      loaded.info.abi_tag = theirs.abi;
      loaded.info.path = path;
      if (record->schema) {
        try {
          loaded.info.schema = record->schema();
        } catch (const std::exception& e) {
          fail(std::string("the plugin's options schema is invalid: ") + e.what(), kind, name);
          continue;
        }
      }
      plugins.push_back(std::move(loaded));
      added.push_back(&plugins.back());
    }
    return added;
  }

  void scan() {
    for (const auto& dir : dirs) {
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) continue;
      std::vector<fs::path> files;
      for (const auto& entry : fs::directory_iterator(dir, ec)) {
        if (is_plugin_file_name(entry.path()) && entry.is_regular_file(ec))
          files.push_back(entry.path());
      }
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        const fs::path c = normal(f);
        if (!seen.insert(c).second) continue;
        open(f, false);
      }
    }
  }

  std::string search_path_text() const {
    std::string s;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      std::error_code ec;
      s += "\n    " + dirs[i].string() + " [" + dir_origins[i] + "]";
      if (!fs::is_directory(dirs[i], ec)) s += " (does not exist)";
    }
    if (dirs.empty()) s += "\n    (none)";
    if (options.use_environment) {
      const char* env = std::getenv(kEnvVar);
      s += std::string("\n  ") + kEnvVar +
           (env ? "=" + std::string(env) : std::string(" is not set"));
    }
    return s;
  }

  const Loaded& find(std::string_view kind, std::string_view name) const {
    for (const auto& p : plugins)
      if (p.info.kind == kind && p.info.name == name) return p;

    std::string msg;
    bool wrong_version = false;
    for (const auto& pr : problems) {
      if (pr.kind == kind && pr.name == name && pr.incompatible) {
        msg = std::string(kind) + " plugin '" + std::string(name) + "' in " + pr.path.string() +
              " is unusable: " + pr.reason;
        wrong_version = true;
      }
    }
    if (msg.empty()) {
      msg = "no " + std::string(kind) + " plugin named '" + std::string(name) + "'";
      std::vector<std::string> same_kind;
      for (const auto& p : plugins)
        if (p.info.kind == kind) same_kind.push_back(p.info.name);
      std::sort(same_kind.begin(), same_kind.end());
      msg += config::did_you_mean(name, same_kind);
      if (!same_kind.empty()) {
        msg += "\n  known " + std::string(kind) + " plugins:";
        for (const auto& n : same_kind) {
          for (const auto& p : plugins)
            if (p.info.kind == kind && p.info.name == n)
              msg += "\n    " + n + " " + p.info.version + " (" + p.info.path.string() + ")" +
                     (p.info.doc.empty() ? "" : ": " + p.info.doc);
        }
      } else {
        std::set<std::string> kinds;
        for (const auto& p : plugins) kinds.insert(p.info.kind);
        msg += "\n  there are no " + std::string(kind) + " plugins; known kinds: ";
        if (kinds.empty()) msg += "(none: no plugins were found)";
        bool first = true;
        for (const auto& k : kinds) {
          msg += (first ? "" : ", ") + k;
          first = false;
        }
      }
    }
    if (!problems.empty() && !wrong_version) {
      msg += "\n  libraries that could not be used:";
      for (const auto& pr : problems) msg += "\n    " + pr.path.string() + ": " + pr.reason;
    }
    msg += "\n  searched:" + search_path_text();
    throw PluginError(msg);
  }
};

Registry::Registry() : Registry(SearchOptions{}) {}

Registry::Registry(SearchOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->build_search_path();
  impl_->scan();
}

Registry::~Registry() = default;
Registry::Registry(Registry&&) noexcept = default;
Registry& Registry::operator=(Registry&&) noexcept = default;

std::vector<fs::path> Registry::default_directories() {
  std::vector<fs::path> out;
  fs::path self;
  try {
    self = fs::path(boost::dll::this_line_location().string());
  } catch (const std::exception&) {
  }
  const std::string build_root = BELAY_PLUGIN_BUILD_ROOT;
  const bool in_build_tree =
      !build_root.empty() && !self.empty() &&
      normal(self).string().rfind(normal(fs::path(build_root)).string(), 0) == 0;
  if (in_build_tree) {
    out.emplace_back(BELAY_PLUGIN_BUILD_DIR);
  } else {
    if (!self.empty()) {
      // Relocatable install: <prefix>/lib/libbelay_plugin.so or <prefix>/bin/<program>.
      out.push_back((self.parent_path() / "belay" / "plugins").lexically_normal());
      out.push_back((self.parent_path() / ".." / BELAY_PLUGIN_INSTALL_LIBDIR / "belay" / "plugins")
                        .lexically_normal());
    }
    if (std::string(BELAY_PLUGIN_INSTALL_DIR).size() > 0)
      out.emplace_back(BELAY_PLUGIN_INSTALL_DIR);
  }
  return out;
}

const std::vector<fs::path>& Registry::search_path() const {
  return impl_->dirs;
}

void Registry::rescan() {
  impl_->build_search_path();
  // Problems are recomputed for libraries not yet loaded.
  for (auto& p : impl_->problems) impl_->seen.erase(normal(p.path));
  impl_->problems.clear();
  impl_->scan();
}

std::vector<PluginInfo> Registry::list(std::string_view kind) const {
  std::vector<PluginInfo> out;
  for (const auto& p : impl_->plugins)
    if (kind.empty() || p.info.kind == kind) out.push_back(p.info);
  std::sort(out.begin(), out.end(), [](const PluginInfo& a, const PluginInfo& b) {
    return std::tie(a.kind, a.name) < std::tie(b.kind, b.name);
  });
  return out;
}

std::vector<std::string> Registry::kinds() const {
  std::set<std::string> k;
  for (const auto& p : impl_->plugins) k.insert(p.info.kind);
  return {k.begin(), k.end()};
}

const std::vector<Problem>& Registry::problems() const {
  return impl_->problems;
}

const PluginInfo* Registry::try_find(std::string_view kind, std::string_view name) const {
  for (const auto& p : impl_->plugins)
    if (p.info.kind == kind && p.info.name == name) return &p.info;
  return nullptr;
}

const PluginInfo& Registry::find(std::string_view kind, std::string_view name) const {
  return impl_->find(kind, name).info;
}

std::vector<PluginInfo> Registry::load_library(const fs::path& file_or_name) {
  std::vector<fs::path> candidates;
  const std::string text = file_or_name.string();
  if (text.find('/') != std::string::npos) {
    candidates.push_back(file_or_name);
  } else {
    for (const auto& d : impl_->dirs) {
      candidates.push_back(d / file_or_name);
      if (!is_plugin_file_name(file_or_name)) candidates.push_back(d / ("lib" + text + ".so"));
    }
  }
  std::string tried;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (!fs::exists(c, ec)) {
      tried += "\n    " + c.string() + ": no such file";
      continue;
    }
    const fs::path n = normal(c);
    std::vector<PluginInfo> known;
    for (const auto& p : impl_->plugins)
      if (normal(p.info.path) == n) known.push_back(p.info);
    if (!known.empty()) return known;
    try {
      std::vector<PluginInfo> out;
      for (const Loaded* l : impl_->open(c, true)) out.push_back(l->info);
      impl_->seen.insert(n);
      return out;
    } catch (const PluginError& e) {
      tried += "\n    " + std::string(e.what());
    }
  }
  throw PluginError("cannot load plugin library '" + text + "'; tried:" +
                    (tried.empty() ? std::string("\n    (no search directories)") : tried) +
                    "\n  search path:" + impl_->search_path_text());
}

std::shared_ptr<void> Registry::create_erased(std::string_view kind, std::string_view name,
                                              std::string_view interface,
                                              const config::Node& options,
                                              std::string_view key_path) const {
  const Loaded& p = impl_->find(kind, name);
  if (p.info.interface != interface)
    throw PluginError(interface_refusal(
        RecordHeader{p.info.api_version, p.record->kind, p.record->name, p.record->version},
        Build{p.info.api_version, p.info.belay_version, p.info.abi_tag}, p.info.path,
        p.info.interface, std::string(interface)));
  const config::Options validated = config::validate(options, p.info.schema, key_path);
  std::shared_ptr<void> object;
  try {
    object = p.record->create(validated);
  } catch (const config::ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(std::string(kind) + " plugin '" + std::string(name) + "' (" +
                      p.info.path.string() + ") failed to create its object: " + e.what());
  }
  if (!object)
    throw PluginError(std::string(kind) + " plugin '" + std::string(name) + "' (" +
                      p.info.path.string() + ") returned no object");
  auto holder = std::make_shared<Holder>(Holder{p.library, std::move(object)});
  void* raw = holder->object.get();
  return std::shared_ptr<void>(std::move(holder), raw);
}

std::string Registry::describe(bool with_options) const {
  std::string s;
  const auto all = list();
  if (all.empty()) s += "no plugins found\n";
  for (const auto& p : all) {
    s += p.kind + " " + p.name + " " + p.version + "  " + p.path.string() + "\n";
    if (!p.doc.empty()) s += "    " + p.doc + "\n";
    if (with_options && !p.schema.empty()) s += p.schema.describe(4);
  }
  if (!impl_->problems.empty()) {
    s += "libraries that could not be used:\n";
    for (const auto& pr : impl_->problems) s += "    " + pr.path.string() + ": " + pr.reason + "\n";
  }
  s += "searched:" + impl_->search_path_text() + "\n";
  return s;
}

nlohmann::json to_json(const PluginInfo& info) {
  return nlohmann::json{{"kind", info.kind},
                        {"name", info.name},
                        {"version", info.version},
                        {"doc", info.doc},
                        {"interface", info.interface},
                        {"api_version", info.api_version},
                        {"belay_version", info.belay_version},
                        {"abi_tag", info.abi_tag},
                        {"path", info.path.string()},
                        {"options", config::to_json(info.schema)}};
}

}  // namespace belay::plugin
