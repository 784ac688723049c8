// A term plugin built outside the belay tree: the cost weight * dt * u^2 on every interval (exact
// for piecewise-constant controls).
#include <belay/ocp/term.hpp>
#include <belay/plugin/plugin.hpp>
#include <string>

namespace {

class ControlEffort final : public belay::ocp::Term {
 public:
  explicit ControlEffort(const belay::config::Options& o)
      : weight_(o.get<double>("weight")), control_(o.get<std::string>("control")) {}

  static belay::config::Schema schema() {
    using belay::config::Option;
    return {Option::real("weight").default_value(1.0).min(0.0).doc("Cost weight"),
            Option::string("control").default_value("u").doc("Name of the control")};
  }

  [[nodiscard]] std::string family() const override { return "control_effort"; }
  [[nodiscard]] const belay::ocp::Placement& placement() const override { return placement_; }
  [[nodiscard]] bool needs_controls() const override { return true; }
  [[nodiscard]] belay::ocp::TermOutput build(const belay::ocp::Stage& stage) const override {
    belay::ocp::TermOutput out;
    const belay::sym::Expr u = stage.variable(control_);
    out.has_cost = true;
    out.cost = weight_ * stage.dt * u * u;
    return out;
  }

 private:
  double weight_;
  std::string control_;
  belay::ocp::Placement placement_ = belay::ocp::Placement::intervals();
};

}  // namespace

BELAY_PLUGIN(belay::ocp::Term, ControlEffort, .name = "control_effort", .version = "0.2.0",
             .doc = "weight * dt * u^2 on every interval (out-of-tree test plugin)",
             .schema = &ControlEffort::schema)
