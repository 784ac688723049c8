// belay::plugin — what a plugin library exports: a list of registration Records, one per
// BELAY_PLUGIN. Include this header (and only this one) in a plugin.
//
// Plugin kinds and their interfaces (each interface names itself with a versioned string,
// Interface::plugin_interface; the registry refuses a plugin whose string is not the host's):
//
//   kind            interface                  header
//   model           belay::ocp::Model          belay/ocp/model.hpp
//   term            belay::ocp::Term           belay/ocp/term.hpp
//   integrator      belay::ocp::Integrator     belay/ocp/integrator.hpp
//   transcription   belay::ocp::Transcription  belay/ocp/transcription.hpp
//   nlp_solver      belay::nlp::Solver         belay/nlp/solver.hpp
//
// Three versions decide whether a plugin library can be used by a belay, all compiled into the
// plugin (by BELAY_PLUGIN, in the plugin's translation unit) and compared by the registry with
// its own:
//   * BELAY_PLUGIN_API_VERSION: the layout of Record and of the exported list;
//   * the belay version (BELAY_VERSION, belay/plugin/version.hpp, the project version that
//     `belay --version` prints): the interfaces and everything they expose (ocp, nlp, sym,
//     config) are C++ classes without a stable ABI, so a plugin works only with the belay it was
//     built against;
//   * the ABI tag (BELAY_PLUGIN_ABI_TAG): compiler and version, standard library and version,
//     __cplusplus; std::string, std::shared_ptr and vtables cross the library boundary.
// On top of these, each interface's name (e.g. "belay::ocp::Model/2") is checked when an object is
// created, so that an interface change is caught even between builds of one version.
// scripts/check-plugin-abi (CI) fails when this header, an interface header or a header they
// include changes while neither BELAY_PLUGIN_API_VERSION nor an interface name does.
#pragma once

#include <boost/dll/alias.hpp>
#include <concepts>
#include <cstddef>
#include <memory>
#include <string_view>
#include <type_traits>
#include <vector>
#include <version>

#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/plugin/version.hpp"

/// The plugin API version: bumped whenever Record, the exported list or the registry's reading of
/// them change incompatibly. A registry refuses plugins built against another version.
/// (BELAY_PLUGIN_API_VERSION_OVERRIDE exists only for the tests of that refusal.)
///   1: one Record per library, exported as `belay_plugin_record`.
///   2: a list of Records per library (`belay_plugin_records`); Record carries the belay version
///      and the ABI tag in its frozen header.
#ifdef BELAY_PLUGIN_API_VERSION_OVERRIDE
#define BELAY_PLUGIN_API_VERSION BELAY_PLUGIN_API_VERSION_OVERRIDE
#else
#define BELAY_PLUGIN_API_VERSION 2
#endif

#define BELAY_PLUGIN_STRINGIFY_(x) #x
#define BELAY_PLUGIN_STRINGIFY(x) BELAY_PLUGIN_STRINGIFY_(x)

// The ABI tag: "<compiler>-<version> <standard library>-<version> c++<__cplusplus>", e.g.
// "gcc-12.2.0 libstdc++-12.20220819-cxx11abi1 c++202002L". Expanded where it is used, so a plugin
// records its own compiler's tag and libbelay_plugin its own.
#if defined(__clang__)
#define BELAY_PLUGIN_COMPILER_TAG                                              \
  "clang-" BELAY_PLUGIN_STRINGIFY(__clang_major__) "." BELAY_PLUGIN_STRINGIFY( \
      __clang_minor__) "." BELAY_PLUGIN_STRINGIFY(__clang_patchlevel__)
#elif defined(__GNUC__)
#define BELAY_PLUGIN_COMPILER_TAG                                     \
  "gcc-" BELAY_PLUGIN_STRINGIFY(__GNUC__) "." BELAY_PLUGIN_STRINGIFY( \
      __GNUC_MINOR__) "." BELAY_PLUGIN_STRINGIFY(__GNUC_PATCHLEVEL__)
#elif defined(_MSC_VER)
#define BELAY_PLUGIN_COMPILER_TAG "msvc-" BELAY_PLUGIN_STRINGIFY(_MSC_FULL_VER)
#else
#define BELAY_PLUGIN_COMPILER_TAG "unknown-compiler"
#endif

#if defined(_LIBCPP_VERSION)
#define BELAY_PLUGIN_STDLIB_TAG "libc++-" BELAY_PLUGIN_STRINGIFY(_LIBCPP_VERSION)
#elif defined(__GLIBCXX__)
// _GLIBCXX_USE_CXX11_ABI selects std::string's layout: it must match too.
#define BELAY_PLUGIN_STDLIB_TAG                                                     \
  "libstdc++-" BELAY_PLUGIN_STRINGIFY(_GLIBCXX_RELEASE) "." BELAY_PLUGIN_STRINGIFY( \
      __GLIBCXX__) "-cxx11abi" BELAY_PLUGIN_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)
#elif defined(_MSVC_STL_UPDATE)
#define BELAY_PLUGIN_STDLIB_TAG "msvc-stl-" BELAY_PLUGIN_STRINGIFY(_MSVC_STL_UPDATE)
#else
#define BELAY_PLUGIN_STDLIB_TAG "unknown-stdlib"
#endif

#define BELAY_PLUGIN_ABI_TAG \
  BELAY_PLUGIN_COMPILER_TAG " " BELAY_PLUGIN_STDLIB_TAG " c++" BELAY_PLUGIN_STRINGIFY(__cplusplus)

// What BELAY_PLUGIN records. The overrides exist only for the tests of the refusals.
#ifdef BELAY_PLUGIN_BELAY_VERSION_OVERRIDE
#define BELAY_PLUGIN_RECORDED_BELAY_VERSION BELAY_PLUGIN_BELAY_VERSION_OVERRIDE
#else
#define BELAY_PLUGIN_RECORDED_BELAY_VERSION BELAY_VERSION
#endif
#ifdef BELAY_PLUGIN_ABI_TAG_OVERRIDE
#define BELAY_PLUGIN_RECORDED_ABI_TAG BELAY_PLUGIN_ABI_TAG_OVERRIDE
#else
#define BELAY_PLUGIN_RECORDED_ABI_TAG BELAY_PLUGIN_ABI_TAG
#endif

/// Name of the symbol through which a plugin library exports its list of Records (API >= 2).
#define BELAY_PLUGIN_RECORDS_SYMBOL belay_plugin_records

namespace belay::plugin {

/// The API version of this belay (of libbelay_plugin, not of the including code).
[[nodiscard]] int api_version();
/// The belay version libbelay_plugin was built as (BELAY_VERSION when it was compiled).
[[nodiscard]] const char* belay_version();
/// The ABI tag of libbelay_plugin (BELAY_PLUGIN_ABI_TAG when it was compiled).
[[nodiscard]] const char* abi_tag();

/// The symbol name as a string: "belay_plugin_records", a function `const RecordList* ()`.
inline constexpr const char* records_symbol = "belay_plugin_records";
/// The symbol of API version 1 (a Boost.DLL alias of a function returning one Record): still
/// looked for, so that an old plugin is refused by name rather than ignored.
inline constexpr const char* legacy_record_symbol = "belay_plugin_record";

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

/// The members of Record that every API version has, at the same place: enough for a registry to
/// name a plugin it refuses, whatever it was built against.
struct RecordHeader {
  int api_version;
  const char* kind;
  const char* name;
  const char* version;
};

/// One plugin of a library.
///
/// Layout rule: the first four members (api_version, kind, name, version; RecordHeader) are frozen
/// for all API versions; belay_version and abi_tag are frozen from API version 2 on. A registry
/// reads only those before it has checked all three versions. The rest belongs to API version
/// BELAY_PLUGIN_API_VERSION.
struct Record {
  // --- frozen header (all API versions) ---
  int api_version;
  const char* kind;     ///< "model", "term", "integrator", "transcription", "nlp_solver", ...
  const char* name;     ///< unique within its kind, e.g. "rope_biped"
  const char* version;  ///< the plugin's own version, e.g. "1.2.0"
  // --- frozen from API version 2 ---
  const char* belay_version;  ///< BELAY_VERSION of the headers the plugin was compiled with
  const char* abi_tag;        ///< BELAY_PLUGIN_ABI_TAG of the plugin's compiler
  // --- API version 2 ---
  const char* doc;        ///< one line
  const char* interface;  ///< Interface::plugin_interface of what create() returns
  SchemaFunction schema;  ///< may be null: no options
  Factory create;
};

static_assert(offsetof(Record, api_version) == offsetof(RecordHeader, api_version) &&
                  offsetof(Record, kind) == offsetof(RecordHeader, kind) &&
                  offsetof(Record, name) == offsetof(RecordHeader, name) &&
                  offsetof(Record, version) == offsetof(RecordHeader, version),
              "Record must start with RecordHeader's members");

/// What `belay_plugin_records` returns: the Records of every BELAY_PLUGIN of the library, in
/// registration order. Frozen from API version 2 on.
struct RecordList {
  int api_version;
  std::size_t count;
  const Record* const* records;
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
Record make_record(const Spec& spec) {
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
                BELAY_PLUGIN_RECORDED_BELAY_VERSION,
                BELAY_PLUGIN_RECORDED_ABI_TAG,
                spec.doc ? spec.doc : "",
                I::plugin_interface,
                spec.schema,
                &detail::create<I, Impl>};
}

/// The Records of this library. Hidden, so that each plugin library has its own list even when
/// its other symbols are visible (an inline function's static would otherwise be one object
/// shared by every library loaded, a GNU "unique" symbol).
struct LibraryRecords {
  std::vector<const Record*> records;
  RecordList list{BELAY_PLUGIN_API_VERSION, 0, nullptr};
  const RecordList* (*exported)() = nullptr;
};
[[gnu::visibility("hidden")]] inline LibraryRecords& library_records() {
  static LibraryRecords r;
  return r;
}

}  // namespace detail

}  // namespace belay::plugin

/// The exported list (API >= 2). Inline, so it is emitted only into the translation units that
/// use BELAY_PLUGIN (which refer to it), and once per library however many do; never into a host
/// that merely includes this header.
extern "C" [[gnu::visibility("default")]] inline const ::belay::plugin::RecordList*
BELAY_PLUGIN_RECORDS_SYMBOL() {
  auto& r = ::belay::plugin::detail::library_records();
  r.list.count = r.records.size();
  r.list.records = r.records.data();
  return &r.list;
}

namespace belay::plugin::detail {

/// Adds a Record to the library's list (at load time, from the static initializers).
[[gnu::visibility("hidden")]] inline bool add_record(const Record* record) {
  auto& r = library_records();
  r.records.push_back(record);
  r.exported = &::BELAY_PLUGIN_RECORDS_SYMBOL;  // makes the exported function part of the library
  return true;
}

}  // namespace belay::plugin::detail

#define BELAY_PLUGIN_CONCAT_(a, b) a##b
#define BELAY_PLUGIN_CONCAT(a, b) BELAY_PLUGIN_CONCAT_(a, b)

#define BELAY_PLUGIN_IMPL_(ID, INTERFACE, IMPL, ...)                                               \
  namespace {                                                                                      \
  const ::belay::plugin::Record* BELAY_PLUGIN_CONCAT(belay_plugin_record_, ID)() {                 \
    static const ::belay::plugin::Record record =                                                  \
        ::belay::plugin::detail::make_record<INTERFACE, IMPL>(::belay::plugin::Spec{__VA_ARGS__}); \
    return &record;                                                                                \
  }                                                                                                \
  [[maybe_unused]] const bool BELAY_PLUGIN_CONCAT(belay_plugin_registered_, ID) =                  \
      ::belay::plugin::detail::add_record(BELAY_PLUGIN_CONCAT(belay_plugin_record_, ID)());        \
  }

/// Declares one plugin of this library, at global scope, in any source file of the library (a
/// library may declare several, in one or more files):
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
///
/// The Record also gets the belay version and the ABI tag of this translation unit.
#define BELAY_PLUGIN(INTERFACE, IMPL, ...) \
  BELAY_PLUGIN_IMPL_(__COUNTER__, INTERFACE, IMPL, __VA_ARGS__)
