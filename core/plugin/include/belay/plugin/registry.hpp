// belay::plugin — finding, listing and loading plugins at run time.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "belay/config/node.hpp"
#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/plugin/plugin.hpp"

namespace belay::plugin {

/// A plugin that cannot be found, loaded or used. The message says why and what was tried.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~PluginError() override;
};

/// What a registry knows about one plugin (copied from its Record).
struct PluginInfo {
  std::string kind;
  std::string name;
  std::string version;
  std::string doc;
  std::string interface;
  int api_version = 0;
  std::string belay_version;   ///< the belay the plugin was built against (= belay_version())
  std::string abi_tag;         ///< its compiler's ABI tag (= abi_tag())
  std::filesystem::path path;  ///< the library
  config::Schema schema;
};

/// A library (or one plugin of a library) that was looked at but is not usable, and why.
struct Problem {
  std::filesystem::path path;
  std::string reason;
  std::string kind;  ///< known when the library has a record (e.g. wrong API version)
  std::string name;
  /// The plugin was refused as built against another plugin API version, belay version, ABI or
  /// interface version (it needs a rebuild); find() then names it instead of "no such plugin".
  bool incompatible = false;
};

/// Where to look for plugins.
struct SearchOptions {
  /// Searched first, in this order.
  std::vector<std::filesystem::path> directories;
  /// Then the directories of the BELAY_PLUGIN_PATH environment variable (colon-separated).
  bool use_environment = true;
  /// Then the default directories: the build tree's plugin directory (<build>/lib/belay/plugins),
  /// <dir of libbelay_plugin>/belay/plugins and the install prefix's lib/belay/plugins.
  bool use_default_directories = true;

  /// Interfaces required of plugins by kind ({"model", ocp::Model::plugin_interface}, ...): a
  /// plugin of such a kind that implements another interface (e.g. an older version of it) is
  /// refused when scanned, and reported in problems(). create<T>() checks T's name in any case;
  /// this makes listings (`belay plugins`) show the mismatch too.
  std::vector<std::pair<std::string, std::string>> interfaces;

  /// Exactly these directories: no environment variable, no default directories (tests,
  /// sandboxes, an application that ships its plugins).
  static SearchOptions only(std::vector<std::filesystem::path> dirs) {
    SearchOptions o;
    o.directories = std::move(dirs);
    o.use_environment = false;
    o.use_default_directories = false;
    return o;
  }
};

/// Finds plugins: every lib*.so in the search directories that exports `belay_plugin_records`
/// (looked up in the symbol table before the library is loaded; in stripped libraries, after) is
/// loaded and all its Records read. A Record built against another plugin API version, belay
/// version or ABI tag is refused (problems()) with a message naming the plugin, its library, its
/// version and both builds; so is a library of API version 1 (symbol `belay_plugin_record`).
/// When two libraries provide the same kind and name, the first in search order wins and the
/// other is reported in problems(). Libraries stay loaded while the registry, or any object one
/// of their plugins created, is alive.
///
///   belay::plugin::Registry registry;
///   auto model = registry.create<ocp::Model>("model", "rope_biped", node, "model.options");
class Registry {
 public:
  Registry();
  explicit Registry(SearchOptions options);
  ~Registry();
  Registry(Registry&&) noexcept;
  Registry& operator=(Registry&&) noexcept;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// Built-in default directories (see SearchOptions), whether or not they exist.
  [[nodiscard]] static std::vector<std::filesystem::path> default_directories();
  /// The directories searched, in order.
  [[nodiscard]] const std::vector<std::filesystem::path>& search_path() const;

  /// Scans the search path again (new libraries are added; known ones are kept).
  void rescan();

  /// Every usable plugin, or those of one kind, sorted by kind then name.
  [[nodiscard]] std::vector<PluginInfo> list(std::string_view kind = {}) const;
  /// Kinds of the known plugins, sorted.
  [[nodiscard]] std::vector<std::string> kinds() const;
  /// Libraries or plugins that were skipped: not loadable (with the loader's message), no record
  /// symbol, another API version / belay version / ABI tag / interface, duplicate kind+name.
  [[nodiscard]] const std::vector<Problem>& problems() const;

  [[nodiscard]] const PluginInfo* try_find(std::string_view kind, std::string_view name) const;
  /// The plugin, or a PluginError that explains: the known plugins of that kind (and a close
  /// name), a library providing it built against another API version, libraries that could not
  /// be loaded, and the directories searched.
  [[nodiscard]] const PluginInfo& find(std::string_view kind, std::string_view name) const;

  /// Loads one library explicitly, by path (if it contains a '/') or by name, looked up as
  /// <dir>/<name> and <dir>/lib<name>.so in every search directory, and returns its plugins.
  /// Throws a PluginError listing every path tried with the loader's message, or saying that the
  /// library has no record or why a plugin of it is refused.
  std::vector<PluginInfo> load_library(const std::filesystem::path& file_or_name);

  /// Creates a plugin object. The options (a map, or null for all defaults) are validated against
  /// the plugin's schema; errors are config::ConfigError with locations and full key paths
  /// (`key_path` is where the options are in the whole config, e.g. "terms[3].options"). Throws
  /// PluginError if the plugin is unknown or does not implement T. The returned pointer keeps the
  /// plugin's library loaded.
  template <Interface T>
  [[nodiscard]] std::shared_ptr<T> create(std::string_view kind, std::string_view name,
                                          const config::Node& options = {},
                                          std::string_view key_path = {}) const {
    auto p = create_erased(kind, name, T::plugin_interface, options, key_path);
    return std::shared_ptr<T>(p, static_cast<T*>(p.get()));
  }
  /// Same, with options built in code (re-validated against the plugin's schema).
  template <Interface T>
  [[nodiscard]] std::shared_ptr<T> create(std::string_view kind, std::string_view name,
                                          const config::Options& options) const {
    return create<T>(kind, name, options.to_node(), options.path());
  }
  /// Same, with the kind declared by the interface (T::plugin_kind).
  template <InterfaceWithKind T>
  [[nodiscard]] std::shared_ptr<T> create(std::string_view name, const config::Node& options = {},
                                          std::string_view key_path = {}) const {
    return create<T>(T::plugin_kind, name, options, key_path);
  }

  /// A human-readable listing (kind, name, version, path, doc, options) and the problems.
  [[nodiscard]] std::string describe(bool with_options = true) const;

  /// Type-erased creation: checks the interface name, validates, calls the factory. The returned
  /// pointer's control block owns the object and the library.
  [[nodiscard]] std::shared_ptr<void> create_erased(std::string_view kind, std::string_view name,
                                                    std::string_view interface,
                                                    const config::Node& options,
                                                    std::string_view key_path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// JSON of a plugin's description (kind, name, version, doc, interface, api_version,
/// belay_version, abi_tag, path, options).
[[nodiscard]] nlohmann::json to_json(const PluginInfo& info);

}  // namespace belay::plugin
