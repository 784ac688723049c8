#include "belay/config/error.hpp"

#include <utility>

namespace belay::config {

std::string Location::str() const {
  std::string s = file;
  if (line > 0) {
    if (!s.empty()) s += ':';
    s += std::to_string(line);
    if (column > 0) s += ':' + std::to_string(column);
  }
  return s;
}

std::string Issue::str() const {
  std::string s = location.str();
  if (!s.empty()) s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + message;
}

namespace {
std::string join_issues(const std::vector<Issue>& issues) {
  if (issues.size() == 1) return issues.front().str();
  std::string s = std::to_string(issues.size()) + " problems in config:";
  for (const auto& i : issues) s += "\n  " + i.str();
  return s;
}

std::vector<Issue> non_empty(std::vector<Issue> issues) {
  if (issues.empty()) issues.push_back({{}, {}, "invalid config"});
  return issues;
}
}  // namespace

ConfigError::ConfigError(Location location, std::string key, std::string message)
    : ConfigError(
          std::vector<Issue>{Issue{std::move(location), std::move(key), std::move(message)}}) {}

ConfigError::ConfigError(std::vector<Issue> issues)
    : std::runtime_error(join_issues(non_empty(issues))), issues_(non_empty(std::move(issues))) {}

ConfigError::~ConfigError() = default;

std::string join_key(std::string_view path, std::string_view name) {
  if (path.empty()) return std::string(name);
  if (name.empty()) return std::string(path);
  std::string s(path);
  s += '.';
  s += name;
  return s;
}

std::string index_key(std::string_view path, std::size_t index) {
  return std::string(path) + '[' + std::to_string(index) + ']';
}

}  // namespace belay::config
