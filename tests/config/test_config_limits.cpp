// belay::config limits: deep nesting, alias bombs and oversized files are ConfigErrors naming the
// file and the limit, found before yaml-cpp recurses.
#include <belay/config.hpp>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace cfg = belay::config;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string block_nested(int depth) {  // a:\n  a:\n    a: ... : 1
  std::string s;
  for (int i = 0; i < depth; ++i)
    s += std::string(static_cast<std::size_t>(2 * i), ' ') + "a:" + (i + 1 == depth ? " 1" : "") +
         "\n";
  return s;
}

}  // namespace

TEST_CASE("config limits: nesting depth estimates", "[config][limits]") {
  CHECK(cfg::yaml_nesting_depth("a: 1\nb: 2\n") == 1);
  CHECK(cfg::yaml_nesting_depth("a:\n  b:\n    c: 1\n") == 3);
  CHECK(cfg::yaml_nesting_depth("a: [1, [2, {b: 3}]]\n") == 4);
  CHECK(cfg::yaml_nesting_depth("- - - x\n") == 4);
  // Brackets in quotes, comments and block scalars do not count.
  CHECK(cfg::yaml_nesting_depth("a: '[[[['\nb: \"{{{{\" # [[[[\n") == 1);
  CHECK(cfg::yaml_nesting_depth("a: |\n  [[[[\n      {{{{\nb: 1\n") == 1);
  CHECK(cfg::yaml_nesting_depth(block_nested(10)) == 10);
  // Counting stops past the limit.
  CHECK(cfg::yaml_nesting_depth(std::string(100000, '['), 64) == 65);
}

TEST_CASE("config limits: the project's own configs are well within the limit",
          "[config][limits]") {
  const fs::path root = fs::path(BELAY_SOURCE_DIR);
  int deepest = 0;
  for (const char* dir : {"examples", "benchmarks/problems"})
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      if (e.path().extension() != ".yaml") continue;
      std::ifstream is(e.path());
      const std::string text((std::istreambuf_iterator<char>(is)), {});
      deepest = std::max(deepest, cfg::yaml_nesting_depth(text));
      CHECK_NOTHROW(cfg::parse(text, e.path().string()));
    }
  CHECK(deepest > 2);
  CHECK(deepest <= cfg::max_config_depth / 4);
}

TEST_CASE("config limits: deep documents are refused before parsing", "[config][limits]") {
  for (const std::string& text :
       {std::string(1000000, '[') + std::string(1000000, ']'), std::string(200000, '{'),
        block_nested(cfg::max_config_depth + 1), [] {
          std::string s;
          for (int i = 0; i < 100000; ++i) s += "- ";
          return s + "x\n";
        }()}) {
    try {
      (void)cfg::parse(text, "deep.yaml");
      FAIL("no ConfigError");
    } catch (const cfg::ConfigError& e) {
      CHECK(e.file() == "deep.yaml");
      CHECK_THAT(e.message(), Contains("nested deeper than 64 levels"));
    }
  }
  CHECK_NOTHROW(cfg::parse(block_nested(cfg::max_config_depth), "ok.yaml"));
}

TEST_CASE("config limits: an alias bomb is refused by the node budget", "[config][limits]") {
  // 10^9 values once expanded, in a few hundred bytes.
  std::string s = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    s += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p;
    for (int k = 1; k < 10; ++k) s += ", " + p;
    s += "]\n";
  }
  try {
    (void)cfg::parse(s, "bomb.yaml");
    FAIL("no ConfigError");
  } catch (const cfg::ConfigError& e) {
    CHECK(e.file() == "bomb.yaml");
    CHECK_THAT(e.message(), Contains("more than 200000 values"));
  }
}

TEST_CASE("config limits: a file larger than the limit is refused unread", "[config][limits]") {
  std::random_device rd;
  const fs::path p = fs::temp_directory_path() / ("belay_big_" + std::to_string(rd()) + ".yaml");
  {
    std::ofstream os(p);
    const std::string line = "# " + std::string(1000, 'x') + "\n";
    for (std::size_t n = 0; n <= cfg::max_config_bytes / line.size(); ++n) os << line;
  }
  try {
    (void)cfg::load_file(p);
    FAIL("no ConfigError");
  } catch (const cfg::ConfigError& e) {
    CHECK(e.file() == p.string());
    CHECK_THAT(e.message(), Contains("more than the limit for a config (4194304 bytes)"));
  }
  fs::remove(p);
}
