// libFuzzer harness: a formula through core/sym's parser (length and nesting limits) with a few
// known names, scalar and indexed. Only ParseError (std::invalid_argument) may come out.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "belay/sym/parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const belay::sym::VectorX v = belay::sym::symbols("v", 5);
  static const std::map<std::string, int, std::less<>> names{
      {"x", 0}, {"q[0]", 1}, {"q[1]", 2}, {"x.q1", 3}, {"dt", 4}};
  const belay::sym::NameLookup lookup =
      [](std::string_view name) -> std::optional<belay::sym::Expr> {
    if (auto it = names.find(name); it != names.end()) return v[it->second];
    return std::nullopt;
  };
  try {
    (void)belay::sym::parse(text, lookup);
  } catch (const belay::sym::ParseError&) {
    // bad input, reported with its column
  } catch (const std::invalid_argument&) {
    // an operator refusing its operands (e.g. a constant expression out of its domain)
  }
  return 0;
}
