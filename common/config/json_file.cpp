// blast::config — reading JSON files: clear messages for every way reading can fail.
#include "common/config/json_file.hpp"

#include "common/config/messages.hpp"
#include "common/config/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

namespace blast::config {

using nlohmann::json;

namespace {

std::string read_text(const std::filesystem::path& file, std::string_view what) {
  std::error_code ignored;
  if (std::filesystem::is_directory(file, ignored)) {
    throw ConfigError(
        "", fmt::format("cannot read {} '{}': it is a directory, not a file", what, file.string()));
  }
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  const int open_error = errno;
  if (!in) {
    const std::string reason =
        open_error != 0 ? std::generic_category().message(open_error) : "cannot be opened";
    throw ConfigError("", fmt::format("cannot open {} '{}': {}", what, file.string(), reason));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError("", fmt::format("cannot read {} '{}'", what, file.string()));
  return std::move(text).str();
}

/// 1-based line and column of the character at 0-based `index` of `text`.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t index) {
  index = std::min(index, text.size());
  const auto begin = text.begin();
  const auto line = 1 + std::count(begin, begin + static_cast<std::ptrdiff_t>(index), '\n');
  const std::size_t newline = index == 0 ? std::string::npos : text.rfind('\n', index - 1);
  const std::size_t column = newline == std::string::npos ? index + 1 : index - newline;
  return {static_cast<std::size_t>(line), column};
}

/// nlohmann's message without its "[json.exception...] parse error at line l, column c: ".
std::string explanation(const json::parse_error& e) {
  const std::string message = e.what();
  const std::size_t at = message.find("parse error");
  const std::size_t colon = at == std::string::npos ? at : message.find(": ", at);
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

/// A parser callback that refuses a key given twice in one object: the JSON library would
/// silently keep the last one, and a silent override is as bad as a silent default.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(std::string file) : file_(std::move(file)) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        open(/*array=*/false);
        break;
      case json::parse_event_t::array_start:
        open(/*array=*/true);
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        break;
      case json::parse_event_t::key:
        add_key(parsed.get<std::string>());
        break;
      case json::parse_event_t::value:
        next_path();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    std::string path;
    bool array = false;
    std::size_t elements = 0;
    std::set<std::string> keys;
    std::string last_key;
  };

  void open(bool array) {
    Frame frame;
    frame.path = next_path();
    frame.array = array;
    frames_.push_back(std::move(frame));
  }

  /// The path of the value that starts now (and counts it, inside an array).
  std::string next_path() {
    if (frames_.empty()) return "";
    Frame& top = frames_.back();
    if (top.array) return detail::element_path(top.path, top.elements++);
    return detail::child_path(top.path, top.last_key);
  }

  void add_key(const std::string& key) {
    Frame& top = frames_.back();
    const std::string path = detail::child_path(top.path, key);
    if (!top.keys.insert(key).second) {
      throw ConfigError(path,
                        fmt::format("{}: key '{}' is given twice; keep only one", file_, path));
    }
    top.last_key = key;
  }

  std::string file_;
  std::vector<Frame> frames_;
};

json parse_text(const std::string& text, const std::string& file) {
  try {
    DuplicateKeyCheck check(file);
    return json::parse(text, std::ref(check));
  } catch (const json::parse_error& e) {
    // parse_error::byte counts the characters read, the offending one included.
    const auto [line, column] = line_column(text, e.byte == 0 ? 0 : e.byte - 1);
    throw ConfigError(
        "", fmt::format("{}:{}:{}: malformed JSON: {}", file, line, column, explanation(e)));
  }
}

bool is_blank(const std::string& text) {
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; });
}

}  // namespace

json detail::read_json_file(const std::filesystem::path& file, std::string_view what) {
  const std::string text = read_text(file, what);
  if (is_blank(text)) {
    throw ConfigError(
        "", fmt::format("{}: the file is empty; expected a JSON document", file.string()));
  }
  return parse_text(text, file.string());
}

json load_json_file(const std::filesystem::path& file) {
  return detail::read_json_file(file, "JSON file");
}

}  // namespace blast::config
