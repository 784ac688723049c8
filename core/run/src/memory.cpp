#include "belay/run/memory.hpp"

#include <unistd.h>

#include <climits>
#include <cstdio>
#include <fstream>
#include <string>

namespace belay::run {

NlpEstimate estimate_nlp(const ocp::Horizon& h, int nx, int nu) {
  const double N = h.intervals;
  const double controls = nu + (h.mode == ocp::TimeMode::per_interval ? 1 : 0);
  NlpEstimate e;
  e.variables = (N + 1) * nx + N * controls + (h.mode == ocp::TimeMode::free ? 1 : 0);
  e.constraints = N * nx;
  e.jacobian_nonzeros = 2 * N * nx;
  e.bytes = bytes_per_variable * e.variables + bytes_per_constraint * e.constraints +
            bytes_per_nonzero * e.jacobian_nonzeros;
  return e;
}

std::uint64_t machine_memory_bytes() {
  std::uint64_t phys = 0;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0)
    phys = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  // cgroup v2: "max" or a number of bytes.
  std::ifstream in("/sys/fs/cgroup/memory.max");
  std::string word;
  if (in >> word && !word.empty() && word != "max") {
    try {
      const std::uint64_t limit = std::stoull(word);
      if (limit > 0 && (phys == 0 || limit < phys)) phys = limit;
    } catch (const std::exception&) {
      // not a number: keep the physical memory
    }
  }
  return phys;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

std::string nlp_too_large(const NlpEstimate& e, std::uint64_t memory) {
  char sizes[96];
  std::snprintf(sizes, sizeof sizes, "about %.3g variables and %.3g constraints", e.variables,
                e.constraints);
  if (memory > 0 && e.bytes > static_cast<double>(memory))
    return std::string("the NLP would have ") + sizes + " and need at least " +
           format_bytes(e.bytes) + ", more than this machine's memory (" +
           format_bytes(static_cast<double>(memory)) + ")";
  if (e.variables > INT_MAX || e.constraints > INT_MAX || e.jacobian_nonzeros > INT_MAX)
    return std::string("the NLP would have ") + sizes +
           ", more than the NLP interface can index (" + std::to_string(INT_MAX) + ")";
  return "";
}

}  // namespace belay::run
