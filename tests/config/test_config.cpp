// Tests of belay::config: loading, locations, validation errors, overrides, base overlays, JSON.
#include <belay/config.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

namespace cfg = belay::config;
namespace fs = std::filesystem;
using cfg::Option;
using cfg::Schema;

namespace {

/// A fresh directory for the files of one test, removed afterwards.
struct TempDir {
  fs::path dir;
  TempDir() {
    std::random_device rd;
    dir = fs::temp_directory_path() / ("belay_config_test_" + std::to_string(rd()));
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    fs::path p = dir / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
};

Schema term_schema() {
  return Schema{
      Option::real("weight").default_value(1.0).min(0.0).doc("Weight of the term"),
      Option::real_vector("target", 3).doc("Target position [m]"),
  };
}

Schema problem_schema() {
  return Schema{
      Option::string("name").required().doc("Name of the problem"),
      Option::integer("intervals").default_value(20).bounds(1, 10000),
      Option::boolean("free_time").default_value(false),
      Option::enumeration("method", {"rk4", "euler", "cvodes"}).default_value("rk4"),
      Option::interval("dt").default_value(cfg::Value(cfg::Interval{0.01, 0.1})).min(0.0),
      Option::string_vector("frames"),
      Option::map("solver", Schema{Option::integer("max_iter").default_value(100).min(0),
                                   Option::real("tol").default_value(1e-8).min(0.0)}),
      Option::list("terms", Schema{Option::string("name").required(), Option::any("options")}),
  };
}

/// Runs f, which must throw a ConfigError, and returns it.
template <class F>
cfg::ConfigError config_error(F&& f) {
  try {
    f();
  } catch (const cfg::ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError was thrown");
  throw std::logic_error("unreachable");
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("parse keeps file, line and column of every node", "[config]") {
  const cfg::Node doc = cfg::parse("a: 1\nb:\n  c: [1, 2]\n  d: \"3\"\ne:\n", "x.yaml");
  REQUIRE(doc.is_map());
  const cfg::Node* c = cfg::find_path(doc, "b.c");
  REQUIRE(c);
  CHECK(c->is_sequence());
  CHECK(c->location() == cfg::Location{"x.yaml", 3, 6});
  CHECK(c->items()[1].location() == cfg::Location{"x.yaml", 3, 10});
  CHECK(doc.find_entry("b")->key_location == cfg::Location{"x.yaml", 2, 1});
  CHECK(cfg::find_path(doc, "b.d")->quoted());
  CHECK_FALSE(cfg::find_path(doc, "a")->quoted());
  // An empty value is located at its key, not at the next line.
  CHECK(cfg::find_path(doc, "e")->is_null());
  CHECK(cfg::find_path(doc, "e")->location().line == 5);
}

TEST_CASE("YAML syntax errors name the file and line", "[config]") {
  TempDir tmp;
  const auto file = tmp.write("bad.yaml", "a: 1\nb: [1, 2\nc: 3\n");
  const auto e = config_error([&] { (void)cfg::load_file(file); });
  CHECK(e.file() == file.string());
  CHECK(e.line() >= 2);
  CHECK(contains(e.what(), "YAML syntax error"));
  CHECK(contains(e.what(), file.string() + ":"));

  const auto e2 = config_error([&] { (void)cfg::parse("a: 1\n  b: 2\n", "indent.yaml"); });
  CHECK(e2.file() == "indent.yaml");
  CHECK(e2.line() == 2);
}

TEST_CASE("missing files and duplicate keys are reported", "[config]") {
  TempDir tmp;
  const auto missing = config_error([&] { (void)cfg::load_file(tmp.dir / "nope.yaml"); });
  CHECK(missing.file() == (tmp.dir / "nope.yaml").string());
  CHECK(contains(missing.what(), "cannot open"));

  const auto dup = config_error([] { (void)cfg::parse("a: 1\nb: 2\na: 3\n", "dup.yaml"); });
  CHECK(dup.line() == 3);
  CHECK(dup.key() == "a");
  CHECK(contains(dup.what(), "duplicate key 'a'"));
  CHECK(contains(dup.what(), "dup.yaml:1:1"));
}

TEST_CASE("validation fills defaults and gives typed values", "[config]") {
  const auto doc = cfg::parse(
      "name: walk\n"
      "intervals: 50\n"
      "frames: [left_foot, right_foot]\n"
      "solver: {tol: 1e-6}\n"
      "terms:\n"
      "  - name: effort\n"
      "    options: {weight: 2}\n",
      "p.yaml");
  const cfg::Options o = cfg::validate(doc, problem_schema());
  CHECK(o.get<std::string>("name") == "walk");
  CHECK(o.get<int>("intervals") == 50);
  CHECK(o.get<double>("intervals") == 50.0);
  CHECK_FALSE(o.is_default("intervals"));
  CHECK(o.get<bool>("free_time") == false);
  CHECK(o.is_default("free_time"));
  CHECK(o.get<std::string>("method") == "rk4");
  CHECK(o.get<cfg::Interval>("dt") == cfg::Interval{0.01, 0.1});
  CHECK(o.get<std::vector<std::string>>("frames") ==
        std::vector<std::string>{"left_foot", "right_foot"});
  const auto solver = o.get<cfg::Options>("solver");
  CHECK(solver.get<int>("max_iter") == 100);
  CHECK(solver.get<double>("tol") == 1e-6);
  CHECK(solver.path() == "solver");
  const auto terms = o.get<std::vector<cfg::Options>>("terms");
  REQUIRE(terms.size() == 1);
  CHECK(terms[0].path() == "terms[0]");
  CHECK(o.location("intervals") == cfg::Location{"p.yaml", 2, 12});

  // The `any` options of a term are validated later against the term's own schema.
  const auto term =
      cfg::validate(terms[0].get<cfg::Node>("options"), term_schema(), terms[0].path("options"));
  CHECK(term.get<double>("weight") == 2.0);
  CHECK_FALSE(term.has("target"));
  CHECK(term.get_or<std::vector<double>>("target", {0, 0, 0}) == std::vector<double>{0, 0, 0});

  // Asking for an option that is not there, or with the wrong type, is an error too.
  CHECK_THROWS_AS(o.get<double>("nope"), cfg::ConfigError);
  const auto wrong = config_error([&] { (void)o.get<std::string>("intervals"); });
  CHECK(wrong.key() == "intervals");
}

TEST_CASE("unknown key: location, full path, suggestion and known keys", "[config]") {
  const auto doc = cfg::parse(
      "name: walk\n"
      "terms:\n"
      "  - name: a\n"
      "  - name: b\n"
      "    options:\n"
      "      wieght: 3\n",
      "p.yaml");
  const auto terms = cfg::validate(doc, problem_schema()).get<std::vector<cfg::Options>>("terms");
  const auto e = config_error([&] {
    (void)cfg::validate(terms[1].get<cfg::Node>("options"), term_schema(),
                        terms[1].path("options"));
  });
  CHECK(e.file() == "p.yaml");
  CHECK(e.line() == 6);
  CHECK(e.column() == 7);
  CHECK(e.key() == "terms[1].options.wieght");
  CHECK(contains(e.what(), "unknown key 'wieght'; did you mean 'weight'?"));
  CHECK(contains(e.what(), "weight, target"));
  CHECK(contains(e.what(), "p.yaml:6:7: terms[1].options.wieght:"));
}

TEST_CASE("wrong type, size, bounds, interval, enum and missing key", "[config]") {
  const Schema s = problem_schema();
  SECTION("wrong type") {
    const auto e = config_error(
        [&] { (void)cfg::validate(cfg::parse("name: a\nintervals: many\n", "f.yaml"), s); });
    CHECK(e.line() == 2);
    CHECK(e.column() == 12);
    CHECK(e.key() == "intervals");
    CHECK(contains(e.message(), "expected an integer, got 'many'"));
  }
  SECTION("quoted numbers are strings") {
    const auto e =
        config_error([&] { (void)cfg::validate(cfg::parse("name: a\nintervals: \"3\"\n"), s); });
    CHECK(contains(e.message(), "expected an integer"));
  }
  SECTION("wrong vector size") {
    const auto e = config_error([&] {
      (void)cfg::validate(cfg::parse("weight: 1\ntarget: [1, 2]\n", "t.yaml"), term_schema(),
                          "terms[3].options");
    });
    CHECK(e.key() == "terms[3].options.target");
    CHECK(e.line() == 2);
    CHECK(contains(e.message(), "expected a list of 3 numbers, got 2 items"));
  }
  SECTION("element of a vector") {
    const auto e = config_error(
        [&] { (void)cfg::validate(cfg::parse("target: [1, x, 3]\n", "t.yaml"), term_schema()); });
    CHECK(e.key() == "target[1]");
    CHECK(e.column() == 13);
  }
  SECTION("out of bounds") {
    const auto e = config_error([&] {
      (void)cfg::validate(cfg::parse("weight: -0.5\n", "t.yaml"), term_schema(),
                          "terms[3].options");
    });
    CHECK(e.key() == "terms[3].options.weight");
    CHECK(e.line() == 1);
    CHECK(e.column() == 9);
    CHECK(contains(e.message(), "value -0.5 is out of bounds: expected a number >= 0"));
    const auto e2 =
        config_error([&] { (void)cfg::validate(cfg::parse("name: a\nintervals: 0\n"), s); });
    CHECK(contains(e2.message(), "in [1, 10000]"));
  }
  SECTION("interval with min > max") {
    const auto e = config_error(
        [&] { (void)cfg::validate(cfg::parse("name: a\ndt: [0.2, 0.1]\n", "f.yaml"), s); });
    CHECK(e.key() == "dt");
    CHECK(e.line() == 2);
    CHECK(contains(e.message(), "lower bound 0.2 > upper bound 0.1"));
    const auto m = config_error(
        [&] { (void)cfg::validate(cfg::parse("name: a\ndt: {min: 1, max: 0.5}\n"), s); });
    CHECK(contains(m.message(), "lower bound 1 > upper bound 0.5"));
    const auto neg =
        config_error([&] { (void)cfg::validate(cfg::parse("name: a\ndt: [-1, 0.5]\n"), s); });
    CHECK(neg.key() == "dt[0]");
    const auto ok = cfg::validate(cfg::parse("name: a\ndt: {min: 0, max: .inf}\n"), s);
    CHECK(std::isinf(ok.get<cfg::Interval>("dt").upper));
  }
  SECTION("enum") {
    const auto e =
        config_error([&] { (void)cfg::validate(cfg::parse("name: a\nmethod: rk5\n"), s); });
    CHECK(e.key() == "method");
    CHECK(contains(e.message(),
                   "expected one of 'rk4', 'euler', 'cvodes', got 'rk5'; did you mean 'rk4'?"));
  }
  SECTION("missing required key") {
    const auto e =
        config_error([&] { (void)cfg::validate(cfg::parse("intervals: 3\n", "f.yaml"), s); });
    CHECK(e.key() == "name");
    CHECK(e.file() == "f.yaml");
    CHECK(e.line() == 1);
    CHECK(contains(e.message(),
                   "missing required key 'name' (expected a string: Name of the problem)"));
    const auto nested = config_error([&] {
      (void)cfg::validate(cfg::parse("name: a\nterms:\n  - options: {}\n", "f.yaml"), s);
    });
    CHECK(nested.key() == "terms[0].name");
    CHECK(nested.line() == 3);
  }
  SECTION("a map where a scalar is expected, and the reverse") {
    const auto e = config_error([&] { (void)cfg::validate(cfg::parse("name: {a: 1}\n"), s); });
    CHECK(contains(e.message(), "expected a string, got a map"));
    const auto e2 =
        config_error([&] { (void)cfg::validate(cfg::parse("name: a\nsolver: 3\n"), s); });
    CHECK(e2.key() == "solver");
    CHECK(contains(e2.message(), "expected a map with keys max_iter, tol"));
  }
  SECTION("all problems are reported at once") {
    const auto e = config_error([&] {
      (void)cfg::validate(cfg::parse("intervals: -1\nfree_time: maybe\nextra: 1\n", "f.yaml"), s);
    });
    CHECK(e.issues().size() == 4);
    CHECK(contains(e.what(), "4 problems in config"));
    CHECK(contains(e.what(),
                   "f.yaml:2:12: free_time: expected a boolean (true or false), got 'maybe'"));
  }
}

TEST_CASE("inconsistent schemas are programming errors", "[config]") {
  CHECK_THROWS_AS(Schema{Option::real("x").min(2).max(1)}, std::invalid_argument);
  CHECK_THROWS_AS(Schema{Option::real("x").default_value(-1.0).min(0)}, std::invalid_argument);
  CHECK_THROWS_AS(Schema{Option::real_vector("x", 2).default_value({1.0, 2.0, 3.0})},
                  std::invalid_argument);
  CHECK_THROWS_AS(Schema({Option::real("x"), Option::integer("x")}), std::invalid_argument);
  CHECK_THROWS_AS(Schema{Option::string("x").min(0)}, std::invalid_argument);
  CHECK_NOTHROW(Schema{Option::real_vector("x", 2).default_value({1.0, 2.0})});
}

TEST_CASE("options built in code and semantic errors at a location", "[config]") {
  cfg::Options o;
  o.set("weight", 3).set("target", std::vector<double>{1, 2, 3});
  const auto v = cfg::validate(o, term_schema());
  CHECK(v.get<double>("weight") == 3.0);
  CHECK(v.get<std::vector<double>>("target").size() == 3);

  const auto parsed =
      cfg::validate(cfg::parse("target: [1, 2, 3]\n", "t.yaml"), term_schema(), "model");
  const auto e = parsed.error("target", "the model has 7 states");
  CHECK(e.key() == "model.target");
  CHECK(e.line() == 1);
  CHECK(e.column() == 9);
  CHECK_THROWS_AS(parsed.fail("weight", "bad"), cfg::ConfigError);
}

TEST_CASE("command-line overrides (--set key.path=value)", "[config]") {
  cfg::Node doc =
      cfg::parse("name: walk\nterms:\n  - name: a\n    options: {weight: 1}\n", "p.yaml");
  cfg::apply_overrides(doc, {"terms[0].options.weight=2.5", "solver.max_iter=7", "frames=[l, r]",
                             "terms[1]={name: b}", "intervals=30"});
  const auto o = cfg::validate(doc, problem_schema());
  CHECK(o.get<cfg::Options>("solver").get<int>("max_iter") == 7);
  CHECK(o.get<int>("intervals") == 30);
  CHECK(o.get<std::vector<std::string>>("frames").size() == 2);
  const auto terms = o.get<std::vector<cfg::Options>>("terms");
  REQUIRE(terms.size() == 2);
  CHECK(terms[1].get<std::string>("name") == "b");
  CHECK(cfg::find_path(doc, "terms[0].options.weight")->text() == "2.5");

  SECTION("errors in an overridden value name the override") {
    cfg::apply_override(doc, "intervals=-3");
    const auto e = config_error([&] { (void)cfg::validate(doc, problem_schema()); });
    CHECK(e.file() == "--set intervals=-3");
    CHECK(e.line() == 0);
    CHECK(e.key() == "intervals");
    CHECK(contains(e.what(), "--set intervals=-3: intervals: value -3 is out of bounds"));
  }
  SECTION("an empty value resets to the default") {
    cfg::apply_override(doc, "intervals=");
    CHECK(cfg::validate(doc, problem_schema()).get<int>("intervals") == 20);
  }
  SECTION("bad overrides") {
    auto e = config_error([&] { cfg::apply_override(doc, "terms[5].name=x"); });
    CHECK(contains(e.message(), "index 5 is out of range: 'terms' has 2 items"));
    e = config_error([&] { cfg::apply_override(doc, "name.first=x"); });
    CHECK(contains(e.message(), "cannot set key 'first' in 'name'"));
    e = config_error([&] { cfg::apply_override(doc, "no_equals"); });
    CHECK(contains(e.message(), "key.path=value"));
    e = config_error([&] { cfg::apply_override(doc, "a..b=1"); });
    CHECK(contains(e.message(), "malformed key path"));
    e = config_error([&] { cfg::apply_override(doc, "a=[1, 2"); });
    CHECK(e.key() == "a");
    CHECK(contains(e.message(), "cannot parse the value"));
  }
}

TEST_CASE("base overlays deep-merge and keep each file's locations", "[config]") {
  TempDir tmp;
  tmp.write("common.yaml",
            "name: base\n"
            "intervals: 40\n"
            "solver:\n"
            "  max_iter: -5\n"
            "  tol: 1e-9\n"
            "frames: [a, b, c]\n");
  tmp.write("sub/mid.yaml", "base: ../common.yaml\nmethod: euler\n");
  const auto top = tmp.write("top.yaml",
                             "base: sub/mid.yaml\n"
                             "name: top\n"
                             "solver:\n"
                             "  tol: 1e-4\n"
                             "frames: [x]\n");
  const cfg::Node doc = cfg::load_file(top);
  CHECK(doc.find("base") == nullptr);
  CHECK(cfg::find_path(doc, "name")->text() == "top");
  CHECK(cfg::find_path(doc, "method")->text() == "euler");
  CHECK(cfg::find_path(doc, "solver.tol")->text() == "1e-4");
  CHECK(cfg::find_path(doc, "frames")->items().size() == 1);  // lists replace
  CHECK(cfg::find_path(doc, "intervals")->location().file ==
        (tmp.dir / "sub/../common.yaml").lexically_normal().string());

  // The error is in the base file, and is reported there.
  const auto e = config_error([&] { (void)cfg::validate(doc, problem_schema()); });
  CHECK(e.key() == "solver.max_iter");
  CHECK(fs::path(e.file()).filename() == "common.yaml");
  CHECK(e.line() == 4);
  CHECK(e.column() == 13);

  SECTION("a fix in the overlay wins") {
    const auto fixed = tmp.write("fixed.yaml", "base: top.yaml\nsolver: {max_iter: 10}\n");
    const auto o = cfg::validate(cfg::load_file(fixed), problem_schema());
    CHECK(o.get<cfg::Options>("solver").get<int>("max_iter") == 10);
    CHECK(o.get<cfg::Options>("solver").get<double>("tol") == 1e-4);
    CHECK(o.get<std::string>("method") == "euler");
  }
  SECTION("several bases apply in order") {
    tmp.write("b1.yaml", "name: one\nintervals: 5\n");
    tmp.write("b2.yaml", "name: two\n");
    const auto f = tmp.write("multi.yaml", "base: [b1.yaml, b2.yaml]\nmethod: cvodes\n");
    const auto o = cfg::validate(cfg::load_file(f), problem_schema());
    CHECK(o.get<std::string>("name") == "two");
    CHECK(o.get<int>("intervals") == 5);
  }
  SECTION("a base reached twice is merged once") {
    // Two overlays of one scenario: the second must not reset what the first one changed.
    tmp.write("scenario.yaml", "name: scenario\nintervals: 5\nmethod: rk4\n");
    tmp.write("fewer.yaml", "base: scenario.yaml\nintervals: 3\n");
    tmp.write("euler.yaml", "base: scenario.yaml\nmethod: euler\n");
    const auto f = tmp.write("both.yaml", "base: [fewer.yaml, euler.yaml]\n");
    const auto o = cfg::validate(cfg::load_file(f), problem_schema());
    CHECK(o.get<int>("intervals") == 3);
    CHECK(o.get<std::string>("method") == "euler");
    CHECK(o.get<std::string>("name") == "scenario");
    // Listing the same base twice is not a cycle either.
    const auto g = tmp.write("twice.yaml", "base: [fewer.yaml, fewer.yaml]\nname: g\n");
    CHECK(cfg::validate(cfg::load_file(g), problem_schema()).get<int>("intervals") == 3);
  }
  SECTION("missing and circular bases") {
    const auto m = tmp.write("m.yaml", "name: x\nbase: nowhere.yaml\n");
    auto err = config_error([&] { (void)cfg::load_file(m); });
    CHECK(err.file() == m.string());
    CHECK(err.line() == 2);
    CHECK(contains(err.message(), "base config 'nowhere.yaml' not found"));
    tmp.write("c1.yaml", "base: c2.yaml\n");
    const auto c2 = tmp.write("c2.yaml", "base: c1.yaml\n");
    err = config_error([&] { (void)cfg::load_file(c2); });
    CHECK(contains(err.message(), "circular base"));
  }
}

TEST_CASE("JSON conversion of documents, options and schemas", "[config]") {
  const auto doc = cfg::parse(
      "name: walk\nintervals: 12\nfree_time: true\ndt: [0, .inf]\nframes: [\"1\", b]\n"
      "terms: [{name: t, options: {weight: 0.5, x: null}}]\n");
  const nlohmann::json dj = cfg::to_json(doc);
  CHECK(dj["intervals"] == 12);
  CHECK(dj["free_time"] == true);
  CHECK(dj["dt"][1] == "inf");
  CHECK(dj["frames"][0] == "1");
  CHECK(dj["terms"][0]["options"]["weight"] == 0.5);
  CHECK(dj["terms"][0]["options"]["x"].is_null());

  const auto o = cfg::validate(doc, problem_schema());
  const nlohmann::json oj = cfg::to_json(o);
  CHECK(oj["name"] == "walk");
  CHECK(oj["intervals"] == 12);
  CHECK(oj["method"] == "rk4");  // defaults are included
  CHECK(oj["solver"]["max_iter"] == 100);
  CHECK(oj["dt"] == nlohmann::json::array({0.0, "inf"}));
  CHECK(oj["terms"][0]["options"]["weight"] == 0.5);

  // Replay: the JSON of resolved options validates to the same options.
  const auto again = cfg::validate(cfg::from_json(oj), problem_schema());
  CHECK(cfg::to_json(again) == oj);

  const nlohmann::json sj = cfg::to_json(problem_schema());
  CHECK(sj[0]["name"] == "name");
  CHECK(sj[0]["required"] == true);
  CHECK(sj[1]["default"] == 20);
  CHECK(sj[1]["max"] == 10000.0);
  CHECK(sj[3]["allowed"].size() == 3);
  CHECK(sj[6]["options"][0]["name"] == "max_iter");
}

TEST_CASE("YAML text of a document parses back to the same document", "[config]") {
  const auto doc = cfg::parse("a: 1\nb: [1, 2]\nc: {d: \"x y\", e: ~}\nf:\n  - {g: 1}\n");
  const auto text = cfg::to_yaml(doc);
  CHECK(cfg::parse(text).same_value(doc));
  CHECK(contains(problem_schema().describe(), "intervals (int, default 20)"));
}

TEST_CASE("suggest: edit distance and did-you-mean", "[config][suggest]") {
  CHECK(cfg::edit_distance("", "") == 0);
  CHECK(cfg::edit_distance("abc", "") == 3);
  CHECK(cfg::edit_distance("kitten", "sitting") == 3);
  CHECK(cfg::edit_distance("wieght", "weight") == 2);
  CHECK(cfg::edit_distance("rk5", "rk4") == 1);

  const std::vector<std::string> keys{"weight", "target", "reference", "at"};
  CHECK(cfg::suggestions("wieght", keys) == std::vector<std::string>{"weight"});
  CHECK(cfg::suggestions("colour", keys).empty());
  CHECK(cfg::did_you_mean("wieght", keys) == "; did you mean 'weight'?");
  CHECK(cfg::did_you_mean("colour", keys).empty());
  // Short names allow one edit only.
  CHECK(cfg::suggestions("xy", {"at"}).empty());
  CHECK(cfg::suggestions("an", {"at"}) == std::vector<std::string>{"at"});

  // A long name inside another counts as close; closest first, ties in the candidates' order.
  const std::vector<std::string> ipopt{"max_iter", "max_cpu_time", "acceptable_iter", "max_soc"};
  CHECK(cfg::suggestions("max_iterations", ipopt, 3) == std::vector<std::string>{"max_iter"});
  const std::vector<std::string> many{"tol_b", "tol_a", "tol_cc", "dual_tol"};
  CHECK(cfg::suggestions("tol_c", many, 3) == std::vector<std::string>{"tol_b", "tol_a", "tol_cc"});
  CHECK(cfg::did_you_mean("tol_c", many, 3) == "; did you mean 'tol_b', 'tol_a' or 'tol_cc'?");
  CHECK(cfg::did_you_mean("tol_c", many, 2) == "; did you mean 'tol_b' or 'tol_a'?");
}
