// blast::coupler — the Describer of a real run: runs `EXE [arguments...] --describe` and
// reads the document it prints (common/config/describe.hpp).
#pragma once

#include "common/config/describe.hpp"

#include <chrono>
#include <cstddef>
#include <filesystem>

namespace blast::coupler {

class ProcessDescriber : public config::Describer {
 public:
  /// Programs are looked up as executable.hpp says, from `coupler_dir`.
  explicit ProcessDescriber(std::filesystem::path coupler_dir,
                            std::chrono::milliseconds time_limit = std::chrono::seconds(10),
                            std::size_t output_limit = 4u << 20);

  /// Runs the program with stdin closed, at most `time_limit` and `output_limit` bytes of
  /// output. Every failure (not found, exit non-zero, killed, time limit, not JSON, malformed
  /// document) throws ConfigError naming `<section>.executable` and what happened.
  config::Description describe(const std::string& section, const std::string& executable,
                               const std::vector<std::string>& arguments) const override;

 private:
  std::filesystem::path coupler_dir_;
  std::chrono::milliseconds time_limit_;
  std::size_t output_limit_;
};

}  // namespace blast::coupler
