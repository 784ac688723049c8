#include "belay/run/environment.hpp"

#include <link.h>
#include <sys/utsname.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <string_view>

#ifndef BELAY_VERSION_STRING
#error "core/run's CMakeLists.txt defines BELAY_VERSION_STRING"
#endif
#ifndef BELAY_BUILD_TYPE
#define BELAY_BUILD_TYPE ""
#endif

namespace belay::run {

namespace {

bool names_blas(std::string_view file) {
  static constexpr std::array<std::string_view, 6> stems = {"libblas", "libopenblas", "liblapack",
                                                            "libmkl",  "libblis",     "libatlas"};
  return std::any_of(stems.begin(), stems.end(),
                     [&](std::string_view s) { return file.substr(0, s.size()) == s; });
}

int collect(struct dl_phdr_info* info, std::size_t, void* data) {
  auto& out = *static_cast<std::vector<std::string>*>(data);
  if (info->dlpi_name == nullptr || info->dlpi_name[0] == '\0') return 0;
  const std::filesystem::path p(info->dlpi_name);
  if (!names_blas(p.filename().string())) return 0;
  std::error_code ec;
  const auto real = std::filesystem::canonical(p, ec);
  out.push_back(ec ? p.string() : real.string());
  return 0;
}

}  // namespace

std::vector<std::string> loaded_blas() {
  std::vector<std::string> out;
  dl_iterate_phdr(collect, &out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

nlohmann::json environment_json() {
  nlohmann::json j;
  j["belay_version"] = BELAY_VERSION_STRING;
#if defined(__clang__)
  j["compiler"] = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  j["compiler"] = std::string("gcc ") + __VERSION__;
#else
  j["compiler"] = "unknown";
#endif
  j["build_type"] = BELAY_BUILD_TYPE;
  struct utsname u {};
  if (uname(&u) == 0) j["system"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
  j["blas"] = loaded_blas();
  return j;
}

}  // namespace belay::run
