// libFuzzer harness: a URDF text through the loader (size and nesting limits, cycle check,
// urdfdom, the model builder). Only rbd::Error may come out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "belay/rbd/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  for (auto root : {belay::rbd::RootJoint::FreeFlyer, belay::rbd::RootJoint::Fixed}) {
    belay::rbd::UrdfOptions options;
    options.root = root;
    try {
      (void)belay::rbd::build_model_from_urdf_string(xml, options, "fuzz.urdf");
    } catch (const belay::rbd::Error&) {
      // bad input, reported with the source
    }
  }
  return 0;
}
