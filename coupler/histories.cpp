#include "coupler/histories.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace blast::coupler {

HistoryWriter::HistoryWriter(const std::filesystem::path& file, std::vector<std::string> columns)
    : path_(file), columns_(columns.size()) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(
        fmt::format("cannot write '{}': {}", file.string(), std::strerror(errno)));
  write_line(fmt::format("{}\n", fmt::join(columns, ",")));
}

HistoryWriter::HistoryWriter(const std::filesystem::path& file, std::vector<std::string> columns,
                             std::size_t rows, std::uint64_t bytes)
    : path_(file), columns_(columns.size()), rows_(rows) {
  fd_ = ::open(file.c_str(), O_RDWR | O_CLOEXEC);
  auto refuse = [&](const std::string& what) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(fmt::format("cannot resume '{}': {}", file.string(), what));
  };
  if (fd_ < 0) refuse(std::strerror(errno));
  std::string text(bytes, '\0');
  std::size_t got = 0;
  while (got < bytes) {
    const ssize_t n = ::read(fd_, text.data() + got, bytes - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) refuse(fmt::format("it has {} bytes, the restart set counts {}", got, bytes));
    got += static_cast<std::size_t>(n);
  }
  const std::string header = fmt::format("{}\n", fmt::join(columns, ","));
  if (text.rfind(header, 0) != 0) refuse("its header is not this run's columns");
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  if (lines != rows + 1 || (bytes > 0 && text.back() != '\n'))
    refuse(fmt::format("its first {} bytes hold {} lines, the restart set counts {} rows", bytes,
                       lines, rows));
  if (::ftruncate(fd_, static_cast<off_t>(bytes)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(bytes), SEEK_SET) < 0)
    refuse(std::strerror(errno));
}

std::uint64_t HistoryWriter::bytes() const {
  const off_t at = ::lseek(fd_, 0, SEEK_CUR);
  return at < 0 ? 0 : static_cast<std::uint64_t>(at);
}

HistoryWriter::~HistoryWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void HistoryWriter::write_line(const std::string& line) {
  const off_t start = ::lseek(fd_, 0, SEEK_CUR);
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      // A full disk cut the line: the file keeps its whole rows only.
      if (start >= 0 && ::ftruncate(fd_, start) == 0) ::lseek(fd_, start, SEEK_SET);
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path_.string(),
                                           n < 0 ? std::strerror(err) : "nothing written"));
    }
    done += static_cast<std::size_t>(n);
  }
}

void HistoryWriter::row(const std::vector<double>& values) {
  assert(values.size() == columns_);
  std::string line;
  line.reserve(24 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    fmt::format_to(std::back_inserter(line), "{}{:.17g}", i == 0 ? "" : ",", values[i]);
  line.push_back('\n');
  write_line(line);
  ++rows_;
}

}  // namespace blast::coupler
