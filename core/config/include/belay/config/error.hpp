// belay::config — error reporting with source locations.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace belay::config {

/// Where a value came from: a file (or an origin such as `--set a.b=1`), with a 1-based line and
/// column. A line of 0 means "no line" (command-line overrides, values built in code).
struct Location {
  std::string file;
  int line = 0;
  int column = 0;

  [[nodiscard]] bool known() const { return !file.empty() || line > 0; }
  /// "file:line:column", "file:line", "file" or "" when nothing is known.
  [[nodiscard]] std::string str() const;
  friend bool operator==(const Location&, const Location&) = default;
};

/// One thing wrong with a config: where, which key (full path such as `terms[3].options.weight`,
/// empty for the document itself) and what was expected.
struct Issue {
  Location location;
  std::string key;
  std::string message;

  /// "file:line:column: key: message".
  [[nodiscard]] std::string str() const;
};

/// A config that is wrong. Carries at least one Issue; file(), line(), column(), key() and
/// message() describe the first one, issues() all of them, what() prints all of them.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(Location location, std::string key, std::string message);
  explicit ConfigError(std::vector<Issue> issues);
  ConfigError(const ConfigError&) = default;
  ConfigError& operator=(const ConfigError&) = default;
  ~ConfigError() override;

  [[nodiscard]] const Location& location() const { return issues_.front().location; }
  [[nodiscard]] const std::string& file() const { return issues_.front().location.file; }
  [[nodiscard]] int line() const { return issues_.front().location.line; }
  [[nodiscard]] int column() const { return issues_.front().location.column; }
  [[nodiscard]] const std::string& key() const { return issues_.front().key; }
  /// The first issue's message, without location or key.
  [[nodiscard]] const std::string& message() const { return issues_.front().message; }
  [[nodiscard]] const std::vector<Issue>& issues() const { return issues_; }

 private:
  std::vector<Issue> issues_;
};

/// Key path helpers: join("a", "b") == "a.b", join("", "b") == "b", index("a", 3) == "a[3]".
[[nodiscard]] std::string join_key(std::string_view path, std::string_view name);
[[nodiscard]] std::string index_key(std::string_view path, std::size_t index);

}  // namespace belay::config
