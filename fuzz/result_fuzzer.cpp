// libFuzzer harness: a result.json through core/run's reader (nesting limit, JSON, format) and
// the warm start taken from it for a 3-variable, 1-row problem. Only std::invalid_argument may
// come out.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "belay/nlp/problem.hpp"
#include "belay/run/result.hpp"
#include "belay/run/result_file.hpp"

namespace {
// Only the sizes matter to warm_start_from.
class Sizes final : public belay::nlp::Problem {
 public:
  int n_var() const override { return 3; }
  int n_con() const override { return 1; }
  void bounds(std::span<double>, std::span<double>, std::span<double>,
              std::span<double>) const override {}
  void initial_guess(std::span<double>) const override {}
  const belay::nlp::Pattern& jacobian_pattern() const override { return pattern_; }
  const belay::nlp::Pattern& hessian_pattern() const override { return pattern_; }
  bool eval_f(std::span<const double>, double&) override { return false; }
  bool eval_grad_f(std::span<const double>, std::span<double>) override { return false; }
  bool eval_g(std::span<const double>, std::span<double>) override { return false; }
  bool eval_jac_g(std::span<const double>, std::span<double>) override { return false; }
  bool eval_hessian(std::span<const double>, double, std::span<const double>,
                    std::span<double>) override {
    return false;
  }

 private:
  belay::nlp::Pattern pattern_;
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static Sizes problem;
  try {
    const nlohmann::json j = belay::run::parse_result(text, "fuzz.json");
    for (bool duals : {false, true}) {
      try {
        (void)belay::run::warm_start_from(j, problem, duals);
      } catch (const std::invalid_argument&) {
        // not this problem's sizes, or not numbers
      }
    }
  } catch (const std::invalid_argument&) {
    // not a result, reported with the file's name
  }
  return 0;
}
