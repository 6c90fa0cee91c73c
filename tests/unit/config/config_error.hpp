// Test helper: the ConfigError a call throws, so that tests can assert on its message.
#pragma once

#include "common/config/schema.hpp"

#include <gtest/gtest.h>

#include <string>

namespace blast::config::test {

/// Runs `f` and returns the ConfigError it throws. Fails the test if it throws nothing (the
/// returned error then has path "<none>", which no expectation matches).
template <class F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError, but none was thrown";
  return ConfigError("<none>", "<no error thrown>");
}

/// The message of the error thrown by resolving `input` against `schema`.
inline std::string resolve_error(const ObjectSchema& schema, const nlohmann::json& input) {
  return error_of([&] { (void)schema.resolve(input); }).what();
}

}  // namespace blast::config::test
