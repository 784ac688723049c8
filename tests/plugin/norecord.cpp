// A shared library that is not a belay plugin (no record symbol).
extern "C" __attribute__((visibility("default"))) int belay_test_not_a_plugin(int x) {
  return x + 1;
}
