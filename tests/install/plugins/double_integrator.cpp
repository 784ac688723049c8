// A model plugin built outside the belay tree: a point mass on a line, x' = v, v' = u / mass.
// With EXTERNAL_OLD_MODEL_INTERFACE it claims an old version of the Model interface (what a
// plugin built against older headers reports); belay must refuse it.
#include <belay/ocp/model.hpp>
#include <belay/plugin/plugin.hpp>

namespace {

#ifdef EXTERNAL_OLD_MODEL_INTERFACE
struct ModelInterface : belay::ocp::Model {
  static constexpr const char* plugin_interface = "belay::ocp::Model/0";
};
#else
using ModelInterface = belay::ocp::Model;
#endif

class DoubleIntegrator final : public ModelInterface {
 public:
  explicit DoubleIntegrator(const belay::config::Options& o) : mass_(o.get<double>("mass")) {}

  static belay::config::Schema schema() {
    using belay::config::Option;
    return {Option::real("mass").default_value(1.0).min(1e-9).doc("Mass [kg]")};
  }

  [[nodiscard]] std::string name() const override { return "double_integrator"; }
  [[nodiscard]] belay::ocp::VariableSet states() const override {
    belay::ocp::VariableSet s;
    s.add("x");
    s.add("v");
    return s;
  }
  [[nodiscard]] belay::ocp::VariableSet controls() const override {
    belay::ocp::VariableSet c;
    c.add("u");
    return c;
  }
  [[nodiscard]] belay::sym::VectorX dynamics(const belay::sym::VectorX& x,
                                             const belay::sym::VectorX& u) const override {
    belay::sym::VectorX dx(2);
    dx[0] = x[1];
    dx[1] = u[0] / mass_;
    return dx;
  }

 private:
  double mass_;
};

}  // namespace

BELAY_PLUGIN(ModelInterface, DoubleIntegrator, .kind = "model", .name = "double_integrator",
             .version = "3.1.4", .doc = "Point mass on a line (out-of-tree test plugin)",
             .schema = &DoubleIntegrator::schema)
