// A good test plugin: greeter "hello", with options.
#include <belay/plugin/plugin.hpp>

#include "greeter.hpp"

namespace {

class Hello final : public belay::test::Greeter {
 public:
  explicit Hello(const belay::config::Options& o)
      : greeting_(o.get<std::string>("greeting")),
        repeat_(o.get<int>("repeat")),
        punctuation_(o.get<std::string>("punctuation")) {}

  [[nodiscard]] std::string greet(const std::string& who) const override {
    std::string s;
    for (int i = 0; i < repeat_; ++i) s += (i ? " " : "") + greeting_;
    return s + ", " + who + punctuation_;
  }

 private:
  std::string greeting_;
  int repeat_;
  std::string punctuation_;
};

belay::config::Schema hello_schema() {
  using belay::config::Option;
  return {
      Option::string("greeting").default_value("Hello").doc("The word said first"),
      Option::integer("repeat").default_value(1).bounds(1, 5).doc("How many times"),
      Option::enumeration("punctuation", {".", "!"}).default_value("!"),
  };
}

}  // namespace

BELAY_PLUGIN(belay::test::Greeter, Hello, .name = "hello", .version = "1.2.0", .doc = "Says hello",
             .schema = &hello_schema)
