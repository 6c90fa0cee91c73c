// fragments.csv and passing.csv (see csv.hpp).
#include "solid_solver/fragments/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <string>

namespace blast::solid::fragments {
namespace {

std::ofstream open_for_writing(const std::filesystem::path& path, bool append) {
  std::ofstream out(path, append ? std::ios::app : std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return out;
}

void check_written(const std::ofstream& out, const std::filesystem::path& path) {
  if (!out) throw std::runtime_error("writing " + path.string() + " failed");
}

/// The comma-separated fields of `line` parsed as numbers; throws naming path and line.
std::vector<double> parse_row(const std::string& line, const std::filesystem::path& path,
                              std::size_t number) {
  std::vector<double> v;
  const char* p = line.data();
  const char* end = p + line.size();
  while (p <= end) {
    const char* comma = std::find(p, end, ',');
    double value = 0;
    const auto [ptr, ec] = std::from_chars(p, comma, value);
    if (ec != std::errc() || ptr != comma)
      throw std::runtime_error(
          fmt::format("{} line {}: not a number in '{}'", path.string(), number, line));
    v.push_back(value);
    p = comma + 1;
  }
  return v;
}

}  // namespace

void write_csv(const std::filesystem::path& path, double time, std::span<const Fragment> fragments,
               bool append) {
  const bool header =
      !append || !std::filesystem::exists(path) || std::filesystem::file_size(path) == 0;
  std::ofstream out = open_for_writing(path, append);
  if (header) out << kFragmentsHeader << '\n';
  std::vector<std::size_t> order(fragments.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Fragment &fa = fragments[a], &fb = fragments[b];
    return fa.size > fb.size || (fa.size == fb.size && fa.id < fb.id);  // largest first
  });
  for (const std::size_t k : order) {
    const Fragment& f = fragments[k];
    out << fmt::format("{},{},{},{},{},{},{},{},{},{}\n", time, f.id, f.triangles, f.size, f.area,
                       f.mass, f.x, f.y, f.vx, f.vy);
  }
  check_written(out, path);
}

FragmentsTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  FragmentsTable t;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    if (line == kFragmentsHeader) continue;  // also the headers of appended files
    if (number == 1)
      throw std::runtime_error(fmt::format("{}: the first line is '{}', expected '{}'",
                                           path.string(), line, kFragmentsHeader));
    const std::vector<double> v = parse_row(line, path, number);
    if (v.size() != 10)
      throw std::runtime_error(
          fmt::format("{} line {}: {} fields, expected 10", path.string(), number, v.size()));
    t.time.push_back(v[0]);
    t.fragments.push_back({static_cast<std::int32_t>(v[1]), static_cast<std::int32_t>(v[2]), v[4],
                           v[5], v[3], v[6], v[7], v[8], v[9]});
  }
  return t;
}

void write_passing_csv(const std::filesystem::path& path, double time, const Distribution& d) {
  std::ofstream out = open_for_writing(path, false);
  out << "t_s,size_m,passing,plotting_position,rosin_rammler,swebrec\n";
  const PassingCurve& c = d.curve;
  for (std::size_t i = 0; i < c.classes(); ++i)
    out << fmt::format("{},{},{},{},{},{}\n", time, c.size[i], c.passing[i], c.plotting_position(i),
                       d.rosin_rammler(c.size[i]), d.swebrec(c.size[i]));
  check_written(out, path);
}

}  // namespace blast::solid::fragments
