// blast::coupler — histories.csv: one row per coupling window (or per history interval).
//
// Each row reaches the file whole, in one write(2), as soon as it is complete: a run that is
// killed leaves every row it finished and never half a row. Every write is checked; a failed
// one (disk full, file size limit) throws naming the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace blast::coupler {

class HistoryWriter {
 public:
  HistoryWriter(const std::filesystem::path& file, std::vector<std::string> columns);
  /// A resumed run (coupler/restart.hpp): keeps the header and the first `rows` rows of an
  /// existing file (`bytes` bytes), drops the rest and appends from there. Throws naming the
  /// file when it is shorter, has another header or another count of rows in those bytes.
  HistoryWriter(const std::filesystem::path& file, std::vector<std::string> columns,
                std::size_t rows, std::uint64_t bytes);
  ~HistoryWriter();
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;

  /// One row: `values` in the order of the columns given at construction.
  void row(const std::vector<double>& values);
  std::size_t rows() const { return rows_; }
  /// The bytes written so far (header and rows).
  std::uint64_t bytes() const;

 private:
  void write_line(const std::string& line);
  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace blast::coupler
