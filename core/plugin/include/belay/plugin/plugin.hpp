// belay::plugin — what a plugin library exports: one registration Record, written with
// BELAY_PLUGIN. Include this header (and only this one) in a plugin.
#pragma once

#include <boost/dll/alias.hpp>
#include <concepts>
#include <memory>
#include <string_view>
#include <type_traits>

#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"

/// The plugin API version: bumped whenever Record, the plugin interfaces or anything they expose
/// change incompatibly. A registry refuses plugins built against another version.
/// (BELAY_PLUGIN_API_VERSION_OVERRIDE exists only for the tests of that refusal.)
#ifdef BELAY_PLUGIN_API_VERSION_OVERRIDE
#define BELAY_PLUGIN_API_VERSION BELAY_PLUGIN_API_VERSION_OVERRIDE
#else
#define BELAY_PLUGIN_API_VERSION 1
#endif

/// Name of the symbol (a Boost.DLL alias) through which a plugin library exports its Record.
#define BELAY_PLUGIN_RECORD_SYMBOL belay_plugin_record

namespace belay::plugin {

/// The API version of this belay (of libbelay_plugin, not of the including code).
[[nodiscard]] int api_version();

/// The symbol name as a string: "belay_plugin_record".
inline constexpr const char* record_symbol = "belay_plugin_record";

/// A plugin interface: an abstract class naming itself, and optionally its kind.
///
///   struct Greeter {
///     static constexpr const char* plugin_interface = "belay::test::Greeter/1";
///     static constexpr const char* plugin_kind = "greeter";   // optional
///     virtual ~Greeter() = default;
///     virtual std::string greet(const std::string& who) const = 0;
///   };
///
/// The interface name is what makes Registry::create<T> type-safe across library boundaries:
/// a plugin records the name of the interface it implements, and create<T> refuses a plugin whose
/// interface name is not T's. Change the name (e.g. its "/1" suffix) when the interface changes.
template <class T>
concept Interface = requires {
  { T::plugin_interface } -> std::convertible_to<const char*>;
};

template <class T>
concept InterfaceWithKind = Interface<T> && requires {
  { T::plugin_kind } -> std::convertible_to<const char*>;
};

/// The factory signature: returns an object implementing the record's interface, upcast to that
/// interface and type-erased to void (the pointer is the interface subobject).
using Factory = std::shared_ptr<void> (*)(const config::Options& options);
/// Returns the options schema of a plugin.
using SchemaFunction = config::Schema (*)();

/// What a plugin library exports through BELAY_PLUGIN_RECORD_SYMBOL.
///
/// Layout rule: the first four members (api_version, kind, name, version) are frozen for all API
/// versions, so a registry can name a plugin built against any version when it refuses it. The
/// rest belongs to API version BELAY_PLUGIN_API_VERSION.
struct Record {
  // --- frozen header ---
  int api_version;
  const char* kind;     ///< "model", "term", "integrator", "transcription", "nlp_solver", ...
  const char* name;     ///< unique within its kind, e.g. "rope_biped"
  const char* version;  ///< the plugin's own version, e.g. "1.2.0"
  // --- API version 1 ---
  const char* doc;        ///< one line
  const char* interface;  ///< Interface::plugin_interface of what create() returns
  SchemaFunction schema;  ///< may be null: no options
  Factory create;
};

/// The fields a plugin author writes (see BELAY_PLUGIN); kind may be left null when the interface
/// declares plugin_kind.
struct Spec {
  const char* kind = nullptr;
  const char* name = nullptr;
  const char* version = "0.0.0";
  const char* doc = "";
  SchemaFunction schema = nullptr;
};

namespace detail {

template <class I, class Impl>
std::shared_ptr<void> create(const config::Options& options) {
  std::shared_ptr<I> object;
  if constexpr (requires {
                  { Impl::create(options) } -> std::convertible_to<std::shared_ptr<I>>;
                })
    object = Impl::create(options);
  else if constexpr (std::is_constructible_v<Impl, const config::Options&>)
    object = std::make_shared<Impl>(options);
  else
    object = std::make_shared<Impl>();
  return object;
}

template <Interface I, class Impl>
constexpr Record make_record(const Spec& spec) {
  static_assert(std::is_base_of_v<I, Impl>,
                "BELAY_PLUGIN: the implementation must derive from the interface");
  static_assert(!std::is_abstract_v<Impl>, "BELAY_PLUGIN: the implementation is abstract");
  const char* kind = spec.kind;
  if constexpr (InterfaceWithKind<I>)
    if (kind == nullptr) kind = I::plugin_kind;
  return Record{BELAY_PLUGIN_API_VERSION,
                kind ? kind : "",
                spec.name ? spec.name : "",
                spec.version ? spec.version : "",
                spec.doc ? spec.doc : "",
                I::plugin_interface,
                spec.schema,
                &detail::create<I, Impl>};
}

}  // namespace detail

}  // namespace belay::plugin

/// Declares the plugin of this library, once, at global scope in one source file:
///
///   BELAY_PLUGIN(belay::ocp::Model, RopeBiped,
///                .kind = "model", .name = "rope_biped", .version = "1.0.0",
///                .doc = "Planar biped on a rope", .schema = &rope_biped_schema)
///
/// The fields are a designated initializer of belay::plugin::Spec (in that order; kind may be
/// omitted if INTERFACE declares plugin_kind; schema is a function returning config::Schema, or a
/// captureless lambda). IMPL derives from INTERFACE and is built from its validated options: by a
/// static `IMPL::create(const config::Options&)` returning std::shared_ptr<INTERFACE> if it has
/// one, else by a constructor `IMPL(const config::Options&)`, else by its default constructor.
///
/// The convention of belay's own plugins (one way to build a plugin from its options):
///   - IMPL is a class with
///       explicit IMPL(const config::Options& options);  // from the validated options
///       static config::Schema schema();                 // the options it takes
///     and the entry file names nothing else: BELAY_PLUGIN(INTERFACE, IMPL, ...,
///     .schema = &IMPL::schema). A plugin without options has neither (default constructor).
///   - What validation cannot see (a size that depends on the model, a value the backend refuses)
///     is thrown from the constructor, or later from the object, as a config::ConfigError at the
///     option: options.fail(name, message).
///   - The library's class is IMPL itself where its only constructor is that one (models, terms).
///     Where it also has C++ constructors of its own (a settings struct, an nlp::OptionMap), the
///     plugin's source adds one small final class deriving from it with just that constructor
///     (e.g. CvodesPlugin); NLP backends share one, nlp::ConfiguredSolver<Backend>.
///   - No static create(), no free schema function named in the record: the create() route above
///     stays for plugins outside belay.
#define BELAY_PLUGIN(INTERFACE, IMPL, ...)                                                         \
  namespace {                                                                                      \
  const ::belay::plugin::Record* belay_plugin_record_function() {                                  \
    static const ::belay::plugin::Record record =                                                  \
        ::belay::plugin::detail::make_record<INTERFACE, IMPL>(::belay::plugin::Spec{__VA_ARGS__}); \
    return &record;                                                                                \
  }                                                                                                \
  }                                                                                                \
  BOOST_DLL_ALIAS(belay_plugin_record_function, belay_plugin_record)
