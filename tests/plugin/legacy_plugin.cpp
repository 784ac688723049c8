// A library as plugin API version 1 built it: one Record, exported through the Boost.DLL alias
// `belay_plugin_record`, with the version-1 layout (written out here: today's header no longer
// produces it). The registry must refuse it by name, without reading past the frozen header.
#include <boost/dll/alias.hpp>
#include <memory>

namespace {

struct RecordV1 {
  int api_version;
  const char* kind;
  const char* name;
  const char* version;
  const char* doc;
  const char* interface;
  void* schema;
  std::shared_ptr<void> (*create)(const void*);
};

const RecordV1* legacy_record() {
  static const RecordV1 record{
      1,       "greeter", "antique", "0.9.0", "From API version 1", "belay::test::Greeter/1",
      nullptr, nullptr};
  return &record;
}

}  // namespace

BOOST_DLL_ALIAS(legacy_record, belay_plugin_record)
