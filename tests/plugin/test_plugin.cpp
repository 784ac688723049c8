// Tests of belay::plugin: discovery, listing, refusals with explanations, options validation and
// library lifetime.
#include <dlfcn.h>
#include <unistd.h>

#include <belay/config.hpp>
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "greeter.hpp"

namespace fs = std::filesystem;
namespace cfg = belay::config;
namespace plugin = belay::plugin;
using belay::test::Greeter;

namespace {

const fs::path dir_a = BELAY_TEST_PLUGIN_DIR_A;
const fs::path dir_b = BELAY_TEST_PLUGIN_DIR_B;
const fs::path dir_c = BELAY_TEST_PLUGIN_DIR_C;

/// A registry that sees only directory A (and B if asked), never the environment or defaults.
plugin::Registry registry_a(bool with_b = false) {
  auto o = plugin::SearchOptions::only({dir_a});
  if (with_b) o.directories.push_back(dir_b);
  return plugin::Registry(o);
}

template <class E, class F>
E error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e;
  }
  FAIL("expected exception was not thrown");
  throw std::logic_error("unreachable");
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// Whether the library at `path` is currently loaded in this process.
bool is_loaded(const fs::path& path) {
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (!h) return false;
  dlclose(h);
  return true;
}

struct OtherInterface {
  static constexpr const char* plugin_interface = "belay::test::Other/1";
  virtual ~OtherInterface() = default;
};

}  // namespace

TEST_CASE("the registry lists the plugins of its search path", "[plugin]") {
  const auto registry = registry_a(true);
  const auto all = registry.list();
  REQUIRE(all.size() == 2);
  CHECK(all[0].kind == "greeter");
  CHECK(all[0].name == "hello");
  CHECK(all[0].version == "1.2.0");
  CHECK(all[0].doc == "Says hello");
  CHECK(all[0].interface == Greeter::plugin_interface);
  CHECK(all[0].api_version == plugin::api_version());
  CHECK(all[0].api_version == 2);
  CHECK(all[0].belay_version == plugin::belay_version());
  CHECK(all[0].abi_tag == plugin::abi_tag());
  CHECK(all[0].path == dir_a / "libbelay_test_hello.so");
  CHECK(all[0].schema.find("repeat") != nullptr);
  CHECK(all[1].name == "polite");
  CHECK(registry.list("greeter").size() == 2);
  CHECK(registry.list("model").empty());
  CHECK(registry.kinds() == std::vector<std::string>{"greeter"});

  const std::string text = registry.describe();
  CHECK(contains(text, "greeter hello 1.2.0"));
  CHECK(contains(text, "repeat (int, default 1)"));
  const auto j = plugin::to_json(all[0]);
  CHECK(j["name"] == "hello");
  CHECK(j["options"][1]["max"] == 5.0);
  CHECK(j["belay_version"] == plugin::belay_version());
  CHECK(j["abi_tag"] == plugin::abi_tag());
}

TEST_CASE("unusable libraries are reported, each with its reason", "[plugin]") {
  const auto registry = registry_a();
  const auto& problems = registry.problems();
  auto reason = [&](const std::string& file) -> std::string {
    for (const auto& p : problems)
      if (p.path.filename() == file) return p.reason;
    return "(not reported)";
  };
  CHECK(contains(reason("libbelay_test_norecord.so"), "not a belay plugin"));
  CHECK(contains(reason("libbelay_test_norecord.so"), "exports no 'belay_plugin_records'"));
  CHECK(contains(reason("libbelay_test_broken.so"), "cannot load"));
  CHECK(contains(reason("libbelay_test_broken.so"), "belay_test_symbol_that_does_not_exist"));
  const std::string future = reason("libbelay_test_future.so");
  CHECK(contains(future, "plugin API version 1000"));
  CHECK(contains(future, "but this is belay " + std::string(plugin::belay_version()) +
                             ", plugin API version " + std::to_string(plugin::api_version())));
}

TEST_CASE("a plugin built against another API version is refused, naming both versions",
          "[plugin]") {
  const auto registry = registry_a();
  const auto e =
      error_of<plugin::PluginError>([&] { (void)registry.create<Greeter>("greeter", "future"); });
  const std::string msg = e.what();
  CHECK(contains(msg, "greeter plugin 'future'"));
  CHECK(contains(msg, (dir_a / "libbelay_test_future.so").string()));
  CHECK(contains(msg, "greeter plugin 'future' 9.0.0 was built against belay " +
                          std::string(plugin::belay_version()) + ", plugin API version 1000"));
  CHECK(contains(msg, "but this is belay " + std::string(plugin::belay_version()) +
                          ", plugin API version " + std::to_string(plugin::api_version()) +
                          ", ABI '" + plugin::abi_tag() + "'"));

  const auto direct = error_of<plugin::PluginError>([&] {
    (void)const_cast<plugin::Registry&>(registry).load_library(dir_a / "libbelay_test_future.so");
  });
  CHECK(contains(direct.what(), "API version 1000"));
}

TEST_CASE("an unknown name lists the known plugins of that kind", "[plugin]") {
  const auto registry = registry_a(true);
  const auto e =
      error_of<plugin::PluginError>([&] { (void)registry.create<Greeter>("greeter", "helo"); });
  const std::string msg = e.what();
  CHECK(contains(msg, "no greeter plugin named 'helo'; did you mean 'hello'?"));
  CHECK(contains(msg, "hello 1.2.0"));
  CHECK(contains(msg, "polite 0.3.0"));
  CHECK(contains(msg, "libraries that could not be used"));
  CHECK(contains(msg, "searched:"));
  CHECK(contains(msg, dir_a.string()));

  const auto kind =
      error_of<plugin::PluginError>([&] { (void)registry.find("model", "rope_biped"); });
  CHECK(contains(kind.what(), "there are no model plugins; known kinds: greeter"));
}

TEST_CASE("plugins are created with validated options", "[plugin]") {
  const auto registry = registry_a(true);
  const auto hello = registry.create<Greeter>("greeter", "hello");
  CHECK(hello->greet("world") == "Hello, world!");
  const auto twice =
      registry.create<Greeter>("hello", cfg::parse("{greeting: Hi, repeat: 2, punctuation: .}"));
  CHECK(twice->greet("Ada") == "Hi Hi, Ada.");
  cfg::Options built;
  built.set("title", "Dr");
  CHECK(registry.create<Greeter>("greeter", "polite", built)->greet("Who") == "Good day, Dr Who.");

  SECTION("errors are located in the config, with the full key path") {
    const auto doc = cfg::parse(
        "greeters:\n"
        "  - name: hello\n"
        "    options:\n"
        "      repeat: 9\n"
        "      colour: red\n",
        "greet.yaml");
    const cfg::Node& options = *cfg::find_path(doc, "greeters[0].options");
    const auto e = error_of<cfg::ConfigError>([&] {
      (void)registry.create<Greeter>("greeter", "hello", options, "greeters[0].options");
    });
    REQUIRE(e.issues().size() == 2);
    CHECK(e.issues()[0].key == "greeters[0].options.repeat");
    CHECK(e.issues()[0].location == cfg::Location{"greet.yaml", 4, 15});
    CHECK(contains(e.issues()[0].message, "expected an integer in [1, 5]"));
    CHECK(e.issues()[1].key == "greeters[0].options.colour");
    CHECK(e.issues()[1].location == cfg::Location{"greet.yaml", 5, 7});
    CHECK(contains(e.issues()[1].message, "unknown key 'colour'"));
  }
  SECTION("a missing required option") {
    const auto e =
        error_of<cfg::ConfigError>([&] { (void)registry.create<Greeter>("greeter", "polite"); });
    CHECK(e.key() == "title");
    CHECK(contains(e.message(), "missing required key 'title'"));
  }
  SECTION("the wrong interface is refused") {
    const auto e = error_of<plugin::PluginError>(
        [&] { (void)registry.create<OtherInterface>("greeter", "hello"); });
    CHECK(contains(e.what(), "greeter plugin 'hello' (" +
                                 (dir_a / "libbelay_test_hello.so").string() +
                                 ") implements interface 'belay::test::Greeter/1'"));
    CHECK(contains(e.what(), "'belay::test::Other/1' was requested"));
  }
}

TEST_CASE("SearchOptions::only searches exactly the given directories", "[plugin]") {
  const auto o = plugin::SearchOptions::only({dir_a, dir_b});
  CHECK(o.directories == std::vector<std::filesystem::path>{dir_a, dir_b});
  CHECK_FALSE(o.use_environment);
  CHECK_FALSE(o.use_default_directories);
  REQUIRE(setenv("BELAY_PLUGIN_PATH", "/nonexistent/belay/plugins", 1) == 0);
  const plugin::Registry registry(o);
  unsetenv("BELAY_PLUGIN_PATH");
  CHECK(registry.search_path() == o.directories);
}

TEST_CASE("BELAY_PLUGIN_PATH adds directories to the search path", "[plugin]") {
  const std::string value = "/nonexistent/belay/plugins:" + dir_b.string();
  REQUIRE(setenv("BELAY_PLUGIN_PATH", value.c_str(), 1) == 0);
  plugin::SearchOptions o;
  o.directories = {dir_a};
  o.use_default_directories = false;
  const plugin::Registry registry(o);
  unsetenv("BELAY_PLUGIN_PATH");
  const auto& path = registry.search_path();
  REQUIRE(path.size() == 3);
  CHECK(path[0] == dir_a);
  CHECK(path[2] == fs::weakly_canonical(dir_b));
  CHECK(registry.try_find("greeter", "polite") != nullptr);
  const auto e = error_of<plugin::PluginError>([&] { (void)registry.find("greeter", "nobody"); });
  CHECK(contains(e.what(), "/nonexistent/belay/plugins [BELAY_PLUGIN_PATH] (does not exist)"));

  const plugin::Registry without = registry_a();
  CHECK(without.try_find("greeter", "polite") == nullptr);
}

TEST_CASE("explicit loading lists every path tried with the loader's message", "[plugin]") {
  auto registry = registry_a();
  CHECK(registry.try_find("greeter", "polite") == nullptr);
  const auto infos = registry.load_library(dir_b / "libbelay_test_polite.so");
  REQUIRE(infos.size() == 1);
  CHECK(infos[0].name == "polite");
  CHECK(registry.try_find("greeter", "polite") != nullptr);

  const auto missing =
      error_of<plugin::PluginError>([&] { (void)registry.load_library("nothing_here"); });
  CHECK(contains(missing.what(), (dir_a / "nothing_here").string() + ": no such file"));
  CHECK(contains(missing.what(), (dir_a / "libnothing_here.so").string() + ": no such file"));

  const auto broken =
      error_of<plugin::PluginError>([&] { (void)registry.load_library("belay_test_broken"); });
  CHECK(contains(broken.what(), "libbelay_test_broken.so: cannot load"));
  CHECK(contains(broken.what(), "undefined symbol"));

  const auto norecord =
      error_of<plugin::PluginError>([&] { (void)registry.load_library("belay_test_norecord"); });
  CHECK(contains(norecord.what(), "exports no 'belay_plugin_records' symbol"));

  const fs::path fake = fs::temp_directory_path() / "libbelay_fake_plugin.so";
  std::ofstream(fake) << "INPUT(-lc)\n";
  const auto bad = error_of<plugin::PluginError>([&] { (void)registry.load_library(fake); });
  CHECK(contains(bad.what(), "not a loadable shared library"));
  fs::remove(fake);
}

TEST_CASE("a created object keeps its library loaded", "[plugin]") {
  const fs::path lib = dir_a / "libbelay_test_hello.so";
  std::shared_ptr<Greeter> greeter;
  {
    const auto registry = registry_a();
    greeter = registry.create<Greeter>("greeter", "hello", cfg::parse("greeting: Bye"));
    CHECK(is_loaded(lib));
  }
  // The registry is gone; the object's code and vtable still live in the library.
  CHECK(is_loaded(lib));
  CHECK(greeter->greet("all") == "Bye, all!");
  std::shared_ptr<Greeter> copy = greeter;
  greeter.reset();
  CHECK(copy->greet("you") == "Bye, you!");
  copy.reset();
  CHECK_FALSE(is_loaded(lib));
}

TEST_CASE("default directories", "[plugin]") {
  const auto dirs = plugin::Registry::default_directories();
  REQUIRE_FALSE(dirs.empty());
  // Tests run from the build tree, so its plugin directory is searched.
  CHECK(contains(dirs.front().string(), "lib/belay/plugins"));
}

TEST_CASE("the first provider of a kind and name wins; rescan finds new libraries", "[plugin]") {
  const fs::path extra =
      fs::temp_directory_path() / ("belay_plugin_test_" + std::to_string(::getpid()));
  fs::create_directories(extra);
  fs::copy_file(dir_a / "libbelay_test_hello.so", extra / "libbelay_test_hello_copy.so",
                fs::copy_options::overwrite_existing);
  {
    const auto o = plugin::SearchOptions::only({dir_a, extra});
    plugin::Registry registry(o);
    CHECK(registry.find("greeter", "hello").path == dir_a / "libbelay_test_hello.so");
    bool shadowed = false;
    for (const auto& p : registry.problems())
      shadowed = shadowed || (p.path.filename() == "libbelay_test_hello_copy.so" &&
                              contains(p.reason, "already provided by " +
                                                     (dir_a / "libbelay_test_hello.so").string()));
    CHECK(shadowed);

    CHECK(registry.try_find("greeter", "polite") == nullptr);
    fs::copy_file(dir_b / "libbelay_test_polite.so", extra / "libbelay_test_polite.so",
                  fs::copy_options::overwrite_existing);
    registry.rescan();
    REQUIRE(registry.try_find("greeter", "polite") != nullptr);
    CHECK(registry.find("greeter", "polite").path == extra / "libbelay_test_polite.so");
  }
  std::error_code ec;
  fs::remove_all(extra, ec);
}

TEST_CASE("stripped plugins (no static symbol table) are found too", "[plugin]") {
  const fs::path extra =
      fs::temp_directory_path() / ("belay_plugin_strip_" + std::to_string(::getpid()));
  fs::create_directories(extra);
  const fs::path lib = extra / "libbelay_test_hello_stripped.so";
  const fs::path norecord = extra / "libbelay_test_norecord_stripped.so";
  fs::copy_file(dir_a / "libbelay_test_hello.so", lib, fs::copy_options::overwrite_existing);
  fs::copy_file(dir_a / "libbelay_test_norecord.so", norecord,
                fs::copy_options::overwrite_existing);
  const std::string cmd = "strip --strip-all '" + lib.string() + "' '" + norecord.string() + "'";
  if (std::system(cmd.c_str()) != 0) {
    WARN("strip is not available; skipped");
  } else {
    const auto o = plugin::SearchOptions::only({extra});
    const plugin::Registry registry(o);
    REQUIRE(registry.try_find("greeter", "hello") != nullptr);
    CHECK(registry.create<Greeter>("hello")->greet("strip") == "Hello, strip!");
    REQUIRE(registry.problems().size() == 1);
    CHECK(contains(registry.problems()[0].reason, "not a belay plugin"));
  }
  std::error_code ec;
  fs::remove_all(extra, ec);
}

TEST_CASE("the ABI tag names the compiler, the standard library and the C++ standard", "[plugin]") {
  const std::string tag = plugin::abi_tag();
  CHECK(tag == BELAY_PLUGIN_ABI_TAG);  // this test is built like libbelay_plugin
#if defined(__clang__)
  CHECK(tag.rfind("clang-" + std::to_string(__clang_major__) + ".", 0) == 0);
#elif defined(__GNUC__)
  CHECK(tag.rfind("gcc-" + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__), 0) ==
        0);
#endif
#if defined(__GLIBCXX__)
  CHECK(contains(
      tag, "libstdc++-" + std::to_string(_GLIBCXX_RELEASE) + "." + std::to_string(__GLIBCXX__)));
#endif
  CHECK(contains(tag, "c++" + std::to_string(__cplusplus) + "L"));
  CHECK(std::string(plugin::belay_version()) == BELAY_VERSION);
  CHECK(plugin::api_version() == BELAY_PLUGIN_API_VERSION);
}

TEST_CASE("a library may export several plugins, from one or more source files", "[plugin]") {
  const auto registry = plugin::Registry(plugin::SearchOptions::only({dir_c}));
  const fs::path lib = dir_c / "libbelay_test_family.so";
  for (const auto& [name, version, greeting] :
       {std::tuple{"cheerful", "2.0.0", "Yay, you"}, std::tuple{"grumpy", "2.1.0", "Go away, you"},
        std::tuple{"sleepy", "2.2.0", "Zzz you"}}) {
    INFO(name);
    const auto* info = registry.try_find("greeter", name);
    REQUIRE(info != nullptr);
    CHECK(info->path == lib);
    CHECK(info->version == version);
    CHECK(registry.create<Greeter>(name)->greet("you") == greeting);
  }
  CHECK(registry.find("greeter", "grumpy").doc == "Grumbles");

  // Loading it again explicitly returns the three plugins, without duplicates.
  auto again = plugin::Registry(plugin::SearchOptions::only({}));
  const auto infos = again.load_library(lib);
  REQUIRE(infos.size() == 3);
  std::vector<std::string> names;
  for (const auto& i : infos) names.push_back(i.name);
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"cheerful", "grumpy", "sleepy"});
  CHECK(again.load_library(lib).size() == 3);
  CHECK(again.list().size() == 3);
}

TEST_CASE("a library of plugin API version 1 is refused by name", "[plugin]") {
  const auto registry = plugin::Registry(plugin::SearchOptions::only({dir_c}));
  const fs::path lib = dir_c / "libbelay_test_legacy.so";
  const plugin::Problem* problem = nullptr;
  for (const auto& p : registry.problems())
    if (p.path == lib) problem = &p;
  REQUIRE(problem != nullptr);
  CHECK(problem->kind == "greeter");
  CHECK(problem->name == "antique");
  CHECK(problem->incompatible);
  CHECK(contains(problem->reason,
                 "greeter plugin 'antique' 0.9.0 was built against plugin API "
                 "version 1 (which records neither the belay version nor the ABI "
                 "tag)"));
  CHECK(contains(problem->reason, "but this is belay " + std::string(plugin::belay_version())));

  const auto e = error_of<plugin::PluginError>([&] { (void)registry.find("greeter", "antique"); });
  CHECK(contains(e.what(), "greeter plugin 'antique' in " + lib.string() + " is unusable"));
  CHECK(contains(e.what(), "rebuild the plugin against this belay"));
}

TEST_CASE("a plugin built against another belay version or ABI is refused, naming both builds",
          "[plugin]") {
  const auto registry = plugin::Registry(plugin::SearchOptions::only({dir_c}));
  const std::string ours = std::string("belay ") + plugin::belay_version() +
                           ", plugin API version " + std::to_string(plugin::api_version()) +
                           ", ABI '" + plugin::abi_tag() + "'";

  const auto old = error_of<plugin::PluginError>(
      [&] { (void)registry.create<Greeter>("greeter", "old_belay"); });
  const std::string o = old.what();
  CHECK(contains(o, (dir_c / "libbelay_test_stale_old_belay.so").string()));
  CHECK(contains(o, "refused, built for another belay version"));
  CHECK(contains(o,
                 "greeter plugin 'old_belay' 0.5.0 was built against belay 0.0.1, plugin API "
                 "version " +
                     std::to_string(plugin::api_version()) + ", ABI '" + plugin::abi_tag() +
                     "', but this is " + ours));

  const auto abi = error_of<plugin::PluginError>(
      [&] { (void)registry.create<Greeter>("greeter", "other_abi"); });
  const std::string a = abi.what();
  CHECK(contains(a, (dir_c / "libbelay_test_stale_other_abi.so").string()));
  CHECK(contains(a, "refused, built for another compiler or standard library (ABI tag)"));
  CHECK(contains(a, "ABI 'othercc-1.0', but this is " + ours));
}

TEST_CASE("a plugin of another interface version is refused at create, naming both", "[plugin]") {
  const fs::path lib = dir_c / "libbelay_test_stale_old_interface.so";
  {
    const auto registry = plugin::Registry(plugin::SearchOptions::only({dir_c}));
    REQUIRE(registry.try_find("greeter", "old_interface") != nullptr);
    const auto e = error_of<plugin::PluginError>(
        [&] { (void)registry.create<Greeter>("greeter", "old_interface"); });
    const std::string msg = e.what();
    CHECK(contains(msg, "greeter plugin 'old_interface' (" + lib.string() +
                            ") implements interface 'belay::test::Greeter/0', but "
                            "'belay::test::Greeter/1' was requested"));
    CHECK(contains(msg, "'old_interface' 0.5.0 was built against belay " +
                            std::string(plugin::belay_version()) + ", plugin API version " +
                            std::to_string(plugin::api_version()) + ", ABI '" + plugin::abi_tag() +
                            "' (the same as this belay)"));
  }
  // Required interfaces refuse it when scanning (what `belay plugins` uses to show it).
  auto o = plugin::SearchOptions::only({dir_c});
  o.interfaces = {{"greeter", Greeter::plugin_interface}};
  const plugin::Registry registry(o);
  CHECK(registry.try_find("greeter", "old_interface") == nullptr);
  CHECK(registry.try_find("greeter", "cheerful") != nullptr);
  bool refused = false;
  for (const auto& p : registry.problems())
    refused = refused || (p.path == lib && p.incompatible &&
                          contains(p.reason,
                                   "implements interface 'belay::test::Greeter/0', but "
                                   "'belay::test::Greeter/1' was requested"));
  CHECK(refused);
  const auto e = error_of<plugin::PluginError>(
      [&] { (void)registry.create<Greeter>("greeter", "old_interface"); });
  CHECK(contains(e.what(), "greeter plugin 'old_interface' in " + lib.string() + " is unusable"));
  CHECK(contains(registry.describe(false), lib.string() + ": greeter plugin 'old_interface'"));
}
