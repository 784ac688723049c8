// A good test plugin found through BELAY_PLUGIN_PATH: greeter "polite", built by a factory
// function and with an explicit kind and a lambda schema.
#include <belay/plugin/plugin.hpp>
#include <memory>

#include "greeter.hpp"

namespace {

class Polite final : public belay::test::Greeter {
 public:
  static std::shared_ptr<belay::test::Greeter> create(const belay::config::Options& o) {
    auto p = std::make_shared<Polite>();
    p->title_ = o.get<std::string>("title");
    return p;
  }
  [[nodiscard]] std::string greet(const std::string& who) const override {
    return "Good day, " + title_ + " " + who + ".";
  }

 private:
  std::string title_;
};

}  // namespace

BELAY_PLUGIN(
    belay::test::Greeter, Polite, .kind = "greeter", .name = "polite", .version = "0.3.0",
    .doc = "Says good day", .schema = [] {
      return belay::config::Schema{
          belay::config::Option::string("title").required().doc("Mr, Ms, Dr, ...")};
    })
