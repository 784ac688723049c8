// The NLP memory estimate, the result reader's limits and result.json's environment block.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include "belay/run/environment.hpp"
#include "belay/run/memory.hpp"
#include "belay/run/result_file.hpp"

namespace run = belay::run;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

TEST_CASE("NLP estimate: sizes from the horizon and the model", "[run][memory]") {
  belay::ocp::Horizon h;
  h.intervals = 100;
  const run::NlpEstimate e = run::estimate_nlp(h, 4, 1);  // the cart-pole
  CHECK(e.variables == 101 * 4 + 100);                    // 504, as multiple shooting has
  CHECK(e.constraints == 400);
  CHECK(e.jacobian_nonzeros == 800);
  CHECK(e.bytes == 200 * 504 + 100 * 400 + 32 * 800);
  h.mode = belay::ocp::TimeMode::per_interval;
  CHECK(run::estimate_nlp(h, 4, 1).variables == 604);
  h.mode = belay::ocp::TimeMode::free;
  CHECK(run::estimate_nlp(h, 4, 1).variables == 505);
}

TEST_CASE("NLP estimate: what fits and what does not", "[run][memory]") {
  belay::ocp::Horizon h;
  h.intervals = 1000000000;  // the issue's --set horizon.intervals=1000000000 on the cart-pole
  const run::NlpEstimate huge = run::estimate_nlp(h, 4, 1);
  const std::uint64_t eight_gb = std::uint64_t{8} << 30;
  const std::string why = run::nlp_too_large(huge, eight_gb);
  CHECK_THAT(why, Contains("about 5e+09 variables") && Contains("1.5 TB") &&
                      Contains("more than this machine's memory (8.0 GB)"));
  h.intervals = 1000;
  CHECK(run::nlp_too_large(run::estimate_nlp(h, 4, 1), eight_gb).empty());
  CHECK(run::nlp_too_large(run::estimate_nlp(h, 4, 1), 1000).find("1000 B") != std::string::npos);
  // Unknown memory: only the index limit applies.
  CHECK_THAT(run::nlp_too_large(huge, 0), Contains("more than the NLP interface can index"));
  h.intervals = 1000000;
  CHECK(run::nlp_too_large(run::estimate_nlp(h, 4, 1), 0).empty());
}

TEST_CASE("machine memory: what sysconf reports, at most", "[run][memory]") {
  const std::uint64_t m = run::machine_memory_bytes();
  CHECK(m > (std::uint64_t{64} << 20));  // any machine that builds belay
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  CHECK(m <= static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page));
  CHECK(run::format_bytes(1536) == "1.5 KB");
  CHECK(run::format_bytes(512) == "512 B");
}

TEST_CASE("result reader: JSON nesting depth", "[run][result]") {
  CHECK(run::json_nesting_depth("{}") == 1);
  CHECK(run::json_nesting_depth("{\"a\": [1, {\"b\": []}]}") == 4);
  CHECK(run::json_nesting_depth("[\"[[[[\", \"\\\"[[[\"]") == 1);  // brackets in strings
  CHECK(run::json_nesting_depth(std::string(1000000, '['), 64) == 65);
}

TEST_CASE("result reader: refuses deep, non-JSON and non-result texts", "[run][result]") {
  CHECK_THROWS_WITH(
      run::parse_result(std::string(100000, '[') + std::string(100000, ']'), "r.json"),
      Contains("r.json: nested deeper than 64"));
  CHECK_THROWS_WITH(run::parse_result("{", "r.json"), Contains("r.json: not JSON"));
  // Found by fuzz/result_fuzzer (fuzz/corpus/result/crash-number-overflow.json): nlohmann's
  // out_of_range for a number beyond a double escaped as another exception type.
  CHECK_THROWS_AS(
      run::parse_result("{\"format\": \"belay-result/1\", \"time\": [0, 0.5e9999999]}", "r.json"),
      std::invalid_argument);
  CHECK_THROWS_WITH(run::parse_result("[1e99999999999999999999]", "r.json"),
                    Contains("r.json: not JSON") && Contains("number overflow"));
  CHECK_THROWS_WITH(run::parse_result("[1]", "r.json"), Contains("r.json: not a belay result"));
  CHECK_THROWS_WITH(run::parse_result("{\"format\": 3}", "r.json"), Contains("not a belay result"));
  const auto j = run::parse_result("{\"format\": \"belay-result/1\", \"x\": [1, 2]}", "r.json");
  CHECK(j.at("x").size() == 2);
}

TEST_CASE("result reader: files", "[run][result]") {
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("belay_result_" + std::to_string(rd()));
  fs::create_directories(dir);
  CHECK_THROWS_WITH(run::read_result(dir / "none.json"), Contains("none.json: cannot open"));
  CHECK_THROWS_WITH(run::read_result(dir), Contains("is a directory"));
  std::ofstream(dir / "ok.json") << "{\"format\": \"belay-result/1\"}";
  CHECK(run::read_result(dir / "ok.json").at("format") == "belay-result/1");
  fs::remove_all(dir);
}

TEST_CASE("environment: version, compiler and the BLAS loaded", "[run][environment]") {
  const auto j = run::environment_json();
  CHECK(j.at("belay_version").get<std::string>().find('.') != std::string::npos);
  CHECK_FALSE(j.at("compiler").get<std::string>().empty());
  CHECK(j.at("blas").is_array());
  // This test links no BLAS; after loading one, it is listed by its resolved path.
  CHECK(run::loaded_blas().empty());
}
