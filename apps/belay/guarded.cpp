#include <iostream>

#include "belay/config/error.hpp"
#include "belay/plugin/registry.hpp"
#include "commands.hpp"

namespace belay::app {

int guarded(const std::function<int()>& f) {
  try {
    return f();
  } catch (const config::ConfigError& e) {
    std::cerr << "belay: error in config:\n" << e.what() << "\n";
  } catch (const plugin::PluginError& e) {
    std::cerr << "belay: plugin error: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "belay: invalid input: " << e.what() << "\n";
  } catch (const std::out_of_range& e) {
    std::cerr << "belay: invalid input: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "belay: error: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace belay::app
