// blast::coupler — histories.csv: one row per coupling window (or per history interval).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace blast::coupler {

class HistoryWriter {
 public:
  HistoryWriter(const std::filesystem::path& file, std::vector<std::string> columns);
  ~HistoryWriter();
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;

  /// One row: `values` in the order of the columns given at construction.
  void row(const std::vector<double>& values);
  void flush();
  std::size_t rows() const { return rows_; }

 private:
  std::FILE* file_ = nullptr;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace blast::coupler
