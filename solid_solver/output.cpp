#include "solid_solver/output.hpp"

#include "common/io/h5_file.hpp"
#include "solid_solver/fragments/csv.hpp"
#include "solid_solver/fragments/measure.hpp"
#include "solid_solver/restart/stream.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include <vector>

namespace blast::solid {

struct Output::Impl {
  io::H5File file;
  std::vector<double> buf2, stress;
  std::vector<std::int64_t> conn;
};

Output::Output(const std::filesystem::path& file)
    : impl_(std::make_unique<Impl>(Impl{io::H5File::create(file, "solid"), {}, {}, {}})) {}

Output::Output(const std::filesystem::path& file, restart::Reader& r)
    : impl_(std::make_unique<Impl>(Impl{io::H5File::open_append(file), {}, {}, {}})),
      cycle_(r.size("output.cycle")) {
  impl_->file.drop_steps_from(cycle_);
  const std::vector<io::StepInfo> kept = impl_->file.steps();
  for (std::uint64_t c = 0; c < cycle_; ++c)
    if (c >= kept.size() || kept[c].cycle != c)
      throw restart::Error(fmt::format(
          "{}: holds no output step {} of the {} the restart state {} counts: not the file of "
          "the run that wrote the state",
          file.string(), c, cycle_, r.file()));
  impl_->file.flush();
}

void Output::save(restart::Writer& w) const {
  w.size("output.cycle", cycle_);
}

Output::~Output() = default;

void Output::write(const fem::Solid& s, double time) {
  const std::string g = impl_->file.begin_step(cycle_++, time);
  const std::uint64_t nn = s.nodes(), nt = s.triangles();
  auto& b = impl_->buf2;
  b.resize(2 * nn);
  auto interleave = [&](const std::vector<double>& a, const std::vector<double>& c, double sa,
                        const std::vector<double>* ref_a, const std::vector<double>* ref_c) {
    for (std::size_t n = 0; n < nn; ++n) {
      b[2 * n] = a[n] - (ref_a ? sa * (*ref_a)[n] : 0.0);
      b[2 * n + 1] = c[n] - (ref_c ? sa * (*ref_c)[n] : 0.0);
    }
  };
  interleave(s.x, s.y, 0.0, nullptr, nullptr);
  impl_->file.write(g + "/coordinates", b, {nn, 2}, "m");
  interleave(s.x, s.y, 1.0, &s.mesh().x, &s.mesh().y);
  impl_->file.write(g + "/displacement", b, {nn, 2}, "m");
  interleave(s.vx, s.vy, 0.0, nullptr, nullptr);
  impl_->file.write(g + "/velocity", b, {nn, 2}, "m/s");
  impl_->conn.assign(s.mesh().tri.begin(), s.mesh().tri.end());
  impl_->file.write(g + "/connectivity", impl_->conn, {nt, 3});
  impl_->stress.resize(3 * nt);
  s.cauchy_stress(impl_->stress);
  impl_->file.write(g + "/stress", impl_->stress, {nt, 3}, "Pa");
  if (const fracture::Cracks* c = s.cracks()) {  // the crack band's state per triangle
    impl_->stress.resize(nt);
    for (std::size_t e = 0; e < nt; ++e) impl_->stress[e] = c->opening(e);
    impl_->file.write(g + "/crack_opening", std::span<const double>(impl_->stress.data(), nt), {nt},
                      "m");
    for (std::size_t e = 0; e < nt; ++e) impl_->stress[e] = c->damage(e);
    impl_->file.write(g + "/damage", std::span<const double>(impl_->stress.data(), nt), {nt});
  }
  impl_->file.flush();
}

FragmentOutput::FragmentOutput(std::filesystem::path folder) : folder_(std::move(folder)) {}

namespace {

std::uintmax_t size_or_zero(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t n = std::filesystem::file_size(file, ec);
  return ec ? 0 : n;
}

}  // namespace

FragmentOutput::FragmentOutput(std::filesystem::path folder, restart::Reader& r)
    : folder_(std::move(folder)) {
  labels_.id = r.array_any<std::int32_t>("fragments.labels");
  labels_.count = r.scalar<std::int32_t>("fragments.count");
  version_ = r.scalar<std::uint64_t>("fragments.mesh_version");
  first_ = r.flag("fragments.first");
  for (const std::int32_t id : labels_.id)
    if (id < 0 || id >= labels_.count)
      r.fail("fragments.labels", fmt::format("holds {}, outside [0, {})", id, labels_.count));
  const auto bytes = static_cast<std::uintmax_t>(r.size("fragments.csv_bytes"));
  const std::vector<std::uint8_t> passing = r.array_any<std::uint8_t>("fragments.passing_csv");
  const std::filesystem::path csv = folder_ / "fragments.csv";
  if (bytes > 0) {
    if (size_or_zero(csv) < bytes)
      throw restart::Error(fmt::format(
          "{}: holds {} bytes, fewer than the {} the restart state {} counts: not the file of "
          "the run that wrote the state",
          csv.string(), size_or_zero(csv), bytes, r.file()));
    std::filesystem::resize_file(csv, bytes);  // the rows of later times go
  }
  if (!passing.empty()) {
    std::ofstream out(folder_ / "passing.csv", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(passing.data()),
              static_cast<std::streamsize>(passing.size()));
    if (!out) throw std::runtime_error("cannot write " + (folder_ / "passing.csv").string());
  }
}

void FragmentOutput::save(restart::Writer& w) const {
  w.array("fragments.labels", labels_.id);
  w.scalar<std::int32_t>("fragments.count", labels_.count);
  w.scalar<std::uint64_t>("fragments.mesh_version", version_);
  w.flag("fragments.first", first_);
  w.size("fragments.csv_bytes", first_ ? 0 : size_or_zero(folder_ / "fragments.csv"));
  std::vector<std::uint8_t> passing;
  if (!first_) {
    std::ifstream in(folder_ / "passing.csv", std::ios::binary);
    passing.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  w.array("fragments.passing_csv", passing);
}

std::int32_t FragmentOutput::count(const fem::Solid& s) {
  if (version_ != s.mesh_version() || labels_.id.size() != s.triangles()) {
    labels_ = fragments::label(s);
    version_ = s.mesh_version();
  }
  return labels_.count;
}

fragments::Distribution FragmentOutput::write_files(const fem::Solid& s, double time) {
  count(s);
  const std::vector<fragments::Fragment> f = fragments::measure(s, labels_);
  fragments::write_csv(folder_ / "fragments.csv", time, f, !first_);  // a new file first
  first_ = false;
  const fragments::Distribution d = fragments::distribution(f);
  fragments::write_passing_csv(folder_ / "passing.csv", time, d);
  return d;
}

void FragmentOutput::write(const fem::Solid& s, double time) {
  write_files(s, time);
}

std::string FragmentOutput::finish(const fem::Solid& s, double time) {
  const fragments::Distribution d = write_files(s, time);
  nlohmann::json j = fragments::to_json(d);
  j["time_s"] = time;
  const std::filesystem::path file = folder_ / "fragments.json";
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return fragments::summary(d);
}

}  // namespace blast::solid
