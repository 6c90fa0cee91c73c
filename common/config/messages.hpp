// Internal to blast::config: the wording shared by every configuration message.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace blast::config::detail {

/// Shortest text that reads back to `v`, %g-like: "-1e-06", "0.25", "100000", "inf".
std::string format_number(double v);

/// A JSON value as a message shows it: numbers as format_number, strings quoted, long
/// values shortened with "...".
std::string format_value(const nlohmann::json& v);

/// "a string", "a number", "an object", ...
std::string kind_of(const nlohmann::json& v);

/// `unit` as messages show it after a value: "s", "m^2/(Pa s)"; "" for none or "1".
std::string message_unit(const std::string& unit);

std::string join(const std::vector<std::string>& items, std::string_view separator);

/// "gas" + "eos" -> "gas.eos"; "" + "gas" -> "gas".
std::string child_path(const std::string& parent, const std::string& key);

/// "x.probes" + 2 -> "x.probes[2]".
std::string element_path(const std::string& parent, std::size_t index);

/// The path as the subject of a message: the path itself, or "top level" for "".
std::string subject(const std::string& path);

}  // namespace blast::config::detail
