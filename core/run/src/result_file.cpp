#include "belay/run/result_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace belay::run {

int json_nesting_depth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character, whatever it is
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
      if (deepest > limit) return limit + 1;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

nlohmann::json parse_result(std::string_view text, const std::string& source) {
  if (json_nesting_depth(text) > max_result_depth)
    throw std::invalid_argument(source + ": nested deeper than " +
                                std::to_string(max_result_depth) +
                                " arrays and objects (the limit for a result file)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzzing)
    throw std::invalid_argument(source + ": not JSON (" + e.what() + ")");
  }
  const auto f = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || f == j.end() || !f->is_string() ||
      f->get<std::string>().rfind("belay-result/", 0) != 0)
    throw std::invalid_argument(source +
                                ": not a belay result (no \"format\": \"belay-result/...\")");
  return j;
}

nlohmann::json read_result(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw std::invalid_argument(name + ": is a directory, not a result file");
  std::ifstream is(file, std::ios::binary);
  if (!is) throw std::invalid_argument(name + ": cannot open the result file");
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_result_bytes)
    throw std::invalid_argument(name + ": " + std::to_string(size) +
                                " bytes, larger than the limit for a result file (" +
                                std::to_string(max_result_bytes) + " bytes)");
  std::ostringstream ss;
  ss << is.rdbuf();
  if (is.bad()) throw std::invalid_argument(name + ": cannot read the result file");
  return parse_result(ss.str(), name);
}

}  // namespace belay::run
