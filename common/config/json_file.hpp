// Internal to blast::config: reading a JSON file with messages that name it.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string_view>

namespace blast::config::detail {

/// Reads and parses `file`. `what` names the file in messages ("scene file"). Throws
/// ConfigError for a missing, unreadable or empty file, a directory, malformed JSON
/// (with line:column) and a key given twice in one object.
nlohmann::json read_json_file(const std::filesystem::path& file, std::string_view what);

}  // namespace blast::config::detail
