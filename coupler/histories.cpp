#include "coupler/histories.hpp"

#include <fmt/format.h>

#include <cassert>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace blast::coupler {

HistoryWriter::HistoryWriter(const std::filesystem::path& file, std::vector<std::string> columns)
    : columns_(columns.size()) {
  file_ = std::fopen(file.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error(
        fmt::format("cannot write '{}': {}", file.string(), std::strerror(errno)));
  fmt::print(file_, "{}\n", fmt::join(columns, ","));
}

HistoryWriter::~HistoryWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void HistoryWriter::row(const std::vector<double>& values) {
  assert(values.size() == columns_);
  for (std::size_t i = 0; i < values.size(); ++i)
    fmt::print(file_, "{}{:.17g}", i == 0 ? "" : ",", values[i]);
  std::fputc('\n', file_);
  ++rows_;
}

void HistoryWriter::flush() { std::fflush(file_); }

}  // namespace blast::coupler
