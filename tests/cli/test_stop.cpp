// SolveStop: the first SIGINT / SIGTERM stops the iteration callback, a second one ends the
// process; a time limit stops it the same way.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "belay/run/stop.hpp"

using belay::run::SolveStop;

TEST_CASE("SolveStop: no signal, no limit: every iteration goes on", "[run][stop]") {
  SolveStop stop;
  int seen = 0;
  auto cb = stop.callback([&](int, double, double, double) {
    ++seen;
    return true;
  });
  for (int i = 0; i < 3; ++i) CHECK(cb(i, 0, 0, 0));
  CHECK(seen == 3);
  CHECK(stop.reason() == SolveStop::Reason::none);
  CHECK(stop.status().empty());
  CHECK(stop.exit_code() == 0);
}

TEST_CASE("SolveStop: the caller's callback can still stop the solve", "[run][stop]") {
  SolveStop stop;
  auto cb = stop.callback([](int it, double, double, double) { return it < 2; });
  CHECK(cb(1, 0, 0, 0));
  CHECK_FALSE(cb(2, 0, 0, 0));
  CHECK(stop.reason() == SolveStop::Reason::none);  // not our stop
}

TEST_CASE("SolveStop: a first SIGINT or SIGTERM stops at the next iteration", "[run][stop]") {
  for (int sig : {SIGINT, SIGTERM}) {
    SolveStop stop;
    auto cb = stop.callback();
    CHECK(cb(0, 1, 1, 1));
    REQUIRE(raise(sig) == 0);  // the process survives: only a flag is raised
    CHECK_FALSE(cb(1, 1, 1, 1));
    CHECK(stop.reason() == SolveStop::Reason::interrupted);
    CHECK(stop.signal() == sig);
    CHECK(stop.status() == "interrupted");
    CHECK(stop.exit_code() == 128 + sig);
  }
}

TEST_CASE("SolveStop: the handlers before it are restored", "[run][stop]") {
  struct sigaction before {};
  sigaction(SIGINT, nullptr, &before);
  {
    SolveStop stop;
    struct sigaction during {};
    sigaction(SIGINT, nullptr, &during);
    CHECK(during.sa_handler != before.sa_handler);
    CHECK_THROWS_AS(SolveStop(), std::logic_error);  // one at a time
  }
  struct sigaction after {};
  sigaction(SIGINT, nullptr, &after);
  CHECK(after.sa_handler == before.sa_handler);
}

TEST_CASE("SolveStop: a second signal ends the process with that signal", "[run][stop]") {
  for (int sig : {SIGINT, SIGTERM}) {
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      SolveStop stop;
      raise(sig);
      raise(sig);  // ends here
      _exit(0);
    }
    int status = 0;
    REQUIRE(waitpid(child, &status, 0) == child);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
  }
}

TEST_CASE("SolveStop: the time limit stops at the first iteration past it", "[run][stop]") {
  SolveStop stop(0.05);
  auto cb = stop.callback();
  CHECK(cb(0, 0, 0, 0));
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  CHECK_FALSE(cb(1, 0, 0, 0));
  CHECK(stop.reason() == SolveStop::Reason::time_limit);
  CHECK(stop.status() == "time_limit");
  CHECK(stop.exit_code() == SolveStop::time_limit_exit_code);
}
