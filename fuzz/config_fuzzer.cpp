// libFuzzer harness: a YAML config through the loader (parse, nesting and node limits) and the
// problem schema of core/run, then back to YAML and JSON. Only ConfigError may come out.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "belay/config/error.hpp"
#include "belay/config/json.hpp"
#include "belay/config/load.hpp"
#include "belay/config/schema.hpp"
#include "belay/run/setup.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const belay::config::Schema schema = belay::run::problem_schema();
  try {
    belay::config::Node doc = belay::config::parse(text, "fuzz.yaml");
    (void)belay::config::to_yaml(doc);
    (void)belay::config::to_json(doc);
    (void)belay::config::validate(doc, schema);
  } catch (const belay::config::ConfigError&) {
    // bad input, reported with a location: what a config loader must do
  }
  return 0;
}
