#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

#include "belay/ipopt/solver.hpp"
#include "test_problems.hpp"

using namespace belay;
using belay::ipopt::IpoptSolver;
using belay::ipopt::OptionError;

TEST_CASE("Options are converted to Ipopt's types", "[ipopt][options]") {
  IpoptSolver s;
  s.set_option("tol", 1L);                      // integer for a real option
  s.set_option("max_iter", 50.0);               // integral real for an integer option
  s.set_option("warm_start_init_point", true);  // bool for yes/no
  s.set_option("acceptable_tol", std::string("1e-4"));
  s.set_option("mu_strategy", std::string("adaptive"));
  const auto& o = s.options();
  CHECK(std::get<double>(o.at("tol")) == 1.0);
  CHECK(std::get<long>(o.at("max_iter")) == 50);
  CHECK(std::get<std::string>(o.at("warm_start_init_point")) == "yes");
  CHECK(std::get<double>(o.at("acceptable_tol")) == 1e-4);
}

TEST_CASE("An unknown option is refused with its name", "[ipopt][options]") {
  IpoptSolver s;
  try {
    s.set_option("max_iterations", 10L);
    FAIL("no exception");
  } catch (const OptionError& e) {
    CHECK(e.option() == "max_iterations");
    const std::string msg = e.what();
    CHECK_THAT(msg, Catch::Contains("unknown Ipopt option 'max_iterations'"));
    CHECK_THAT(msg, Catch::Contains("did you mean 'max_iter'"));
    CHECK_THAT(msg, Catch::Contains("It is not a valid option"));  // Ipopt's own message
  }
  CHECK_THROWS_AS(IpoptSolver({{"no_such_option", 1.0}}), OptionError);
  CHECK(s.options().empty());
}

TEST_CASE("Bad values are refused with Ipopt's message", "[ipopt][options]") {
  IpoptSolver s;
  CHECK_THROWS_WITH(s.set_option("tol", -1.0),
                    Catch::Contains("'tol'") && Catch::Contains("not a valid setting"));
  CHECK_THROWS_WITH(s.set_option("max_iter", -5L), Catch::Contains("'max_iter'"));
  CHECK_THROWS_WITH(s.set_option("mu_strategy", std::string("fastest")),
                    Catch::Contains("'mu_strategy'") && Catch::Contains("fastest"));
  CHECK_THROWS_WITH(s.set_option("max_iter", 2.5),
                    Catch::Contains("'max_iter' expects an integer, got a real number (2.5)"));
  CHECK_THROWS_WITH(s.set_option("tol", true), Catch::Contains("'tol' expects a real number"));
  CHECK_THROWS_WITH(s.set_option("mu_strategy", 3L),
                    Catch::Contains("expects a string ('monotone', 'adaptive')"));
  CHECK_THROWS_WITH(s.set_option("tol", std::string("small")), Catch::Contains("'tol'"));
  CHECK(s.options().empty());
}

TEST_CASE("An options file is read only when named", "[ipopt][options]") {
  nlp::test::Hs071 p;
  const std::string file = "belay_test_ipopt.opt";
  {
    std::ofstream out(file);
    out << "max_iter 2\n";
  }
  IpoptSolver s({{"print_level", 0L}, {"sb", "yes"}});
  CHECK(s.solve(p).stats.status == "Solve_Succeeded");  // not read from the working directory
  s.set_option("option_file_name", file);
  CHECK(s.solve(p).stats.status == "Maximum_Iterations_Exceeded");
  {
    std::ofstream out(file);
    out << "max_iterations 2\n";
  }
  CHECK_THROWS_WITH(s.solve(p), Catch::Contains("max_iterations"));
  std::remove(file.c_str());
  s.set_option("option_file_name", std::string("/nonexistent/ipopt.opt"));
  CHECK_THROWS_WITH(s.solve(p), Catch::Contains("cannot open Ipopt options file"));
}

TEST_CASE("Registered options describe Ipopt's options", "[ipopt][options]") {
  const auto all = ipopt::registered_options();
  CHECK(all.size() > 100);
  CHECK(ipopt::version() == "3.11.9");
  auto find = [&](const std::string& name) {
    for (const auto& o : all)
      if (o.name == name) return o;
    FAIL("no option " << name);
    return ipopt::OptionInfo{};
  };
  const auto tol = find("tol");
  CHECK(tol.type == ipopt::OptionInfo::Type::real);
  CHECK(tol.lower == 0);
  CHECK(tol.lower_strict);
  CHECK(std::get<double>(tol.default_value) == 1e-8);
  const auto mu = find("mu_strategy");
  CHECK(mu.type == ipopt::OptionInfo::Type::string);
  CHECK(mu.valid == std::vector<std::string>{"monotone", "adaptive"});
  const auto it = find("max_iter");
  CHECK(it.type == ipopt::OptionInfo::Type::integer);
  CHECK(std::get<long>(it.default_value) == 3000);
}
