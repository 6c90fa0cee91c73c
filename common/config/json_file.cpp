// blast::config — reading JSON files: clear messages for every way reading can fail, and
// limits checked before anything big is allocated or parsed (a scene file is hostile input:
// docs/DESIGN.md §8).
//
// Order: the file must be a regular file of at most kMaxFileBytes; a SAX pass
// (JsonLimitsCheck, no recursion, no DOM) then checks nesting depth, string and container
// lengths, numbers a double cannot hold and keys given twice (linear time); only then is the
// DOM built.
#include "common/config/json_file.hpp"

#include "common/config/messages.hpp"
#include "common/config/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstdint>
#include <fstream>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

namespace blast::config {

using nlohmann::json;

namespace {

constexpr std::uintmax_t kMaxFileBytes = 16u << 20;  ///< 16 MiB: a scene is a few KiB
constexpr std::size_t kMaxDepth = 64;                ///< nested arrays and objects
constexpr std::size_t kMaxStringLength = 4096;       ///< characters of one string or key
constexpr std::size_t kMaxElements = 1'000'000;      ///< elements of one array or object

/// What a non-regular file is, for the message.
std::string file_kind(std::filesystem::file_type type) {
  using std::filesystem::file_type;
  switch (type) {
    case file_type::fifo: return "a FIFO (named pipe)";
    case file_type::character: return "a character device";
    case file_type::block: return "a block device";
    case file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

[[noreturn]] void fail_too_big(const std::filesystem::path& file, std::string_view what,
                               std::uintmax_t bytes) {
  throw ConfigError("", fmt::format("cannot read {} '{}': it has {} bytes; at most {} (16 MiB) "
                                    "are read: give the scene file itself, not data",
                                    what, file.string(), bytes, kMaxFileBytes));
}

/// Refuses, before opening it, what is not a regular file of at most kMaxFileBytes (a FIFO
/// would block the open, /dev/zero never ends). A missing file is left to the open.
void check_file_type(const std::filesystem::path& file, std::string_view what) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (error || status.type() == std::filesystem::file_type::not_found) return;
  if (status.type() == std::filesystem::file_type::directory) {
    throw ConfigError(
        "", fmt::format("cannot read {} '{}': it is a directory, not a file", what, file.string()));
  }
  if (status.type() != std::filesystem::file_type::regular) {
    throw ConfigError("", fmt::format("cannot read {} '{}': it is {}; give a regular JSON file",
                                      what, file.string(), file_kind(status.type())));
  }
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  if (!error && bytes > kMaxFileBytes) fail_too_big(file, what, bytes);
}

std::string read_text(const std::filesystem::path& file, std::string_view what) {
  check_file_type(file, what);
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  const int open_error = errno;
  if (!in) {
    const std::string reason =
        open_error != 0 ? std::generic_category().message(open_error) : "cannot be opened";
    throw ConfigError("", fmt::format("cannot open {} '{}': {}", what, file.string(), reason));
  }
  // At most one byte more than allowed: a file that grew since it was measured is refused too.
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ConfigError("", fmt::format("cannot read {} '{}'", what, file.string()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) fail_too_big(file, what, text.size());
  return text;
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
std::string explanation(const std::string& message) {
  const std::size_t at = message.find("parse error");
  const std::size_t colon = at == std::string::npos ? at : message.find(": ", at);
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

/// "file:line:column" of the character at 0-based `index`.
std::string place(const std::string& text, const std::string& file, std::size_t index) {
  const auto [line, column] = line_column(text, index);
  return fmt::format("{}:{}:{}", file, line, column);
}

/// The SAX pass: refuses what the DOM should never see. Keys given twice: the JSON library
/// would silently keep the last one, and a silent override is as bad as a silent default.
/// Every frame keeps its own path, so memory is linear in the depth (at most kMaxDepth).
class JsonLimitsCheck {
 public:
  JsonLimitsCheck(const std::string& text, std::string file) : text_(text), file_(std::move(file)) {}

  bool null() { return value(); }
  bool boolean(bool /*v*/) { return value(); }
  bool number_integer(json::number_integer_t /*v*/) { return value(); }
  bool number_unsigned(json::number_unsigned_t /*v*/) { return value(); }
  bool number_float(json::number_float_t /*v*/, const json::string_t& /*s*/) { return value(); }
  bool string(json::string_t& s) {
    check_length(s, "string");
    return value();
  }
  bool binary(json::binary_t& /*v*/) { return value(); }
  bool start_object(std::size_t /*elements*/) { return open(/*array=*/false); }
  bool start_array(std::size_t /*elements*/) { return open(/*array=*/true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& key);
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& e);

 private:
  struct Frame {
    std::string path;
    bool array = false;
    std::size_t elements = 0;
    std::set<std::string> keys;
    std::string last_key;
  };

  /// The path of the value that starts now (not yet counted).
  std::string current_path() const;
  /// Counts a value in its array (an object's members are counted by their keys).
  bool value();
  bool open(bool array);
  bool close() {
    frames_.pop_back();
    return true;
  }
  void count_element(Frame& frame);
  void check_length(const std::string& s, std::string_view kind) const;

  const std::string& text_;
  std::string file_;
  std::vector<Frame> frames_;
};

std::string JsonLimitsCheck::current_path() const {
  if (frames_.empty()) return "";
  const Frame& top = frames_.back();
  if (top.array) return detail::element_path(top.path, top.elements);
  return detail::child_path(top.path, top.last_key);
}

bool JsonLimitsCheck::value() {
  if (!frames_.empty() && frames_.back().array) count_element(frames_.back());
  return true;
}

bool JsonLimitsCheck::open(bool array) {
  Frame frame;
  frame.path = current_path();
  frame.array = array;
  value();
  if (frames_.size() + 1 > kMaxDepth) {
    const std::string subject = frame.path.empty() ? "the top level" : "'" + frame.path + "'";
    throw ConfigError(frame.path,
                      fmt::format("{}: arrays and objects are nested more than {} deep at {}; a "
                                  "scene needs a few levels: remove the extra nesting",
                                  file_, kMaxDepth, subject));
  }
  frames_.push_back(std::move(frame));
  return true;
}

void JsonLimitsCheck::count_element(Frame& frame) {
  if (++frame.elements <= kMaxElements) return;
  const std::string subject = frame.path.empty() ? "the top level" : "'" + frame.path + "'";
  throw ConfigError(frame.path, fmt::format("{}: {} has more than {} elements; a scene lists "
                                            "far fewer: shorten it",
                                            file_, subject, kMaxElements));
}

void JsonLimitsCheck::check_length(const std::string& s, std::string_view kind) const {
  if (s.size() <= kMaxStringLength) return;
  const std::string path = current_path();
  const std::string subject = path.empty() ? "the top level" : "'" + path + "'";
  throw ConfigError(path, fmt::format("{}: the {} at {} has {} characters; at most {} are "
                                      "allowed: shorten it",
                                      file_, kind, subject, s.size(), kMaxStringLength));
}

bool JsonLimitsCheck::key(json::string_t& key) {
  Frame& top = frames_.back();
  top.last_key = key;
  check_length(key, "key");
  count_element(top);
  const std::string path = detail::child_path(top.path, key);
  if (!top.keys.insert(key).second) {
    throw ConfigError(path, fmt::format("{}: key '{}' is given twice; keep only one", file_, path));
  }
  return true;
}

bool JsonLimitsCheck::parse_error(std::size_t position, const std::string& last_token,
                                  const nlohmann::detail::exception& e) {
  // `position` counts the characters read, the offending one included.
  const std::string where = place(text_, file_, position == 0 ? 0 : position - 1);
  if (e.id == 406) {  // out_of_range.406: a number a double cannot hold (1e400)
    const std::string path = current_path();
    const std::string subject = path.empty() ? "the top level" : "'" + path + "'";
    throw ConfigError(path, fmt::format("{}: the number {} at {} is beyond the range of a double "
                                        "(magnitude at most 1.8e308): write a smaller number",
                                        where, last_token, subject));
  }
  throw ConfigError("", fmt::format("{}: malformed JSON: {}", where, explanation(e.what())));
}

bool is_blank(const std::string& text) {
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; });
}

json parse_text(const std::string& text, const std::string& file) {
  // The JSON library takes a NUL for the end of input and would ignore the rest.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    throw ConfigError("", fmt::format("{}: the file contains a NUL character; a scene file is text",
                                      place(text, file, nul)));
  }
  JsonLimitsCheck check(text, file);
  const bool accepted = json::sax_parse(text, &check);
  assert(accepted);  // every refusal above throws
  (void)accepted;
  return json::parse(text);  // within the limits now: depth, sizes and numbers checked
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
