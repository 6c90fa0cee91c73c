#include "common/io/h5_file.hpp"

#include "common/version.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cassert>
#include <functional>
#include <numeric>

namespace blast::io {
namespace fs = std::filesystem;

namespace {

static_assert(sizeof(hid_t) == sizeof(std::int64_t));

// HDF5's own exit handler closes every file still open; on a file whose write failed (full
// disk, RLIMIT_FSIZE) it crashes the process (SIGSEGV in H5F__close_cb after the run).
// Every H5File closes its file itself and each output time is flushed (flush()), so the
// handler adds nothing: it is switched off before the library's first use.
[[maybe_unused]] const herr_t kNoExitHandler = H5dont_atexit();

/// Closes an HDF5 handle when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw H5Error(what);
}

/// Creates the groups on the way to `path` ("/a/b/c" creates /a and /a/b).
void create_parents(hid_t file, const std::string& path) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  const auto slash = path.find_last_of('/');
  if (slash == 0 || slash == std::string::npos) return;
  const std::string parent = path.substr(0, slash);
  if (H5Lexists(file, parent.c_str(), H5P_DEFAULT) > 0) return;
  Handle g(H5Gcreate2(file, parent.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.ok()) throw H5Error("cannot create group " + parent);
}

template <class T>
void write_dataset(hid_t file, const fs::path& fname, const std::string& path,
                   std::span<const T> data, const std::vector<std::uint64_t>& shape,
                   hid_t mem_type, std::string_view unit) {
  const std::uint64_t n = std::accumulate(shape.begin(), shape.end(), std::uint64_t{1},
                                          std::multiplies<>());
  assert(n == data.size() && "dataset shape does not match its data");
  (void)n;
  create_parents(file, path);
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle set(H5Dcreate2(file, path.c_str(), mem_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose);
  if (!set.ok())
    throw H5Error(fmt::format("{}: cannot create dataset {}", fname.string(), path));
  if (!data.empty())
    check(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          fmt::format("{}: cannot write dataset {}", fname.string(), path));
  if (!unit.empty()) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), unit.size());
    Handle s(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(set.get(), "unit", type.get(), s.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
    check(H5Awrite(a.get(), type.get(), unit.data()),
          fmt::format("{}: cannot write unit of {}", fname.string(), path));
  }
}

Handle open_object(hid_t file, const std::string& object) {
  return Handle(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
}

}  // namespace

H5File::H5File(fs::path path, std::int64_t id) : path_(std::move(path)), id_(id) {}

H5File::H5File(H5File&& o) noexcept : path_(std::move(o.path_)), id_(o.id_) { o.id_ = -1; }

H5File& H5File::operator=(H5File&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0) H5Fclose(id_);
    path_ = std::move(o.path_);
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);
}

H5File H5File::create(const fs::path& file, std::string_view kind) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions with our messages
  const hid_t id = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw H5Error(fmt::format("cannot create HDF5 file '{}'", file.string()));
  H5File f(file, id);
  f.attribute("/", "blastsim", fmt::format("{} ({})", kVersion, kGitDescribe));
  f.attribute("/", "kind", kind);
  return f;
}

H5File H5File::open_read(const fs::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw H5Error(fmt::format("cannot open HDF5 file '{}'", file.string()));
  return H5File(file, id);
}

H5File H5File::open_append(const fs::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0) throw H5Error(fmt::format("cannot open HDF5 file '{}' for writing", file.string()));
  return H5File(file, id);
}

std::size_t H5File::drop_steps_from(std::uint64_t cycle) {
  std::size_t dropped = 0;
  if (!exists("/steps")) return dropped;
  for (const StepInfo& s : steps()) {
    if (s.cycle < cycle) continue;
    check(H5Ldelete(id_, s.group.c_str(), H5P_DEFAULT),
          fmt::format("{}: cannot delete {}", path_.string(), s.group));
    ++dropped;
  }
  return dropped;
}

std::string H5File::begin_step(std::uint64_t cycle, double time) {
  const std::string group = fmt::format("/steps/{:06d}", cycle);
  create_parents(id_, group + "/x");
  const std::int64_t c = static_cast<std::int64_t>(cycle);
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  Handle g(H5Oopen(id_, group.c_str(), H5P_DEFAULT), H5Oclose);
  Handle a(H5Acreate2(g.get(), "cycle", H5T_NATIVE_INT64, s.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  check(H5Awrite(a.get(), H5T_NATIVE_INT64, &c),
        fmt::format("{}: cannot write cycle of {}", path_.string(), group));
  attribute(group, "time", time);
  return group;
}

void H5File::write(const std::string& path, std::span<const double> data,
                   const std::vector<std::uint64_t>& shape, std::string_view unit) {
  write_dataset(id_, path_, path, data, shape, H5T_NATIVE_DOUBLE, unit);
}

void H5File::write(const std::string& path, std::span<const std::int64_t> data,
                   const std::vector<std::uint64_t>& shape, std::string_view unit) {
  write_dataset(id_, path_, path, data, shape, H5T_NATIVE_INT64, unit);
}

void H5File::attribute(const std::string& object, const std::string& name, double value) {
  attribute(object, name, std::span<const double>(&value, 1));
}

void H5File::attribute(const std::string& object, const std::string& name,
                       std::span<const double> values) {
  Handle o = open_object(id_, object);
  if (!o.ok()) throw H5Error(fmt::format("{}: no object {}", path_.string(), object));
  const hsize_t n = values.size();
  Handle s(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle a(H5Acreate2(o.get(), name.c_str(), H5T_NATIVE_DOUBLE, s.get(), H5P_DEFAULT,
                      H5P_DEFAULT),
           H5Aclose);
  check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, values.data()),
        fmt::format("cannot write attribute {} of {}", name, object));
}

void H5File::attribute(const std::string& object, const std::string& name,
                       std::string_view value) {
  Handle o = open_object(id_, object);
  if (!o.ok()) throw H5Error(fmt::format("{}: no object {}", path_.string(), object));
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<std::size_t>(value.size(), 1));
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(o.get(), name.c_str(), type.get(), s.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  std::string padded(value);
  padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
  check(H5Awrite(a.get(), type.get(), padded.data()),
        fmt::format("cannot write attribute {} of {}", name, object));
}

void H5File::flush() {
  // HDF5 keeps most of a step in its caches: this is where a full disk (EFBIG, ENOSPC) shows.
  errno = 0;
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) >= 0) return;
  const int err = errno;
  throw H5Error(fmt::format("cannot write HDF5 file '{}'{}: its last output time is incomplete",
                            path_.string(), err != 0 ? fmt::format(" ({})", std::strerror(err)) : ""));
}

std::vector<std::string> H5File::datasets(const std::string& group) const {
  std::vector<std::string> names;
  Handle g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) return names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->push_back(name);
    return 0;
  };
  H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names);
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<StepInfo> H5File::steps() const {
  std::vector<StepInfo> out;
  for (const auto& name : datasets("/steps")) {
    const std::string group = "/steps/" + name;
    StepInfo s{group, 0, attribute_double(group, "time")};
    Handle g(H5Oopen(id_, group.c_str(), H5P_DEFAULT), H5Oclose);
    Handle a(H5Aopen(g.get(), "cycle", H5P_DEFAULT), H5Aclose);
    std::int64_t c = 0;
    check(H5Aread(a.get(), H5T_NATIVE_INT64, &c), "cannot read cycle of " + group);
    s.cycle = static_cast<std::uint64_t>(c);
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.cycle < b.cycle; });
  return out;
}

bool H5File::exists(const std::string& path) const {
  if (path == "/") return true;
  // Every link on the way must exist for H5Lexists to answer.
  std::size_t from = 1;
  while (true) {
    const auto slash = path.find('/', from);
    const std::string prefix = path.substr(0, slash);
    if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    from = slash + 1;
  }
}

std::vector<std::uint64_t> H5File::shape(const std::string& path) const {
  Handle set(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) throw H5Error(fmt::format("{}: no dataset {}", path_.string(), path));
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

namespace {
template <class T>
std::vector<T> read_all(hid_t file, const fs::path& fname, const std::string& path,
                        hid_t mem_type, std::size_t n) {
  std::vector<T> out(n);
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) throw H5Error(fmt::format("{}: no dataset {}", fname.string(), path));
  if (n > 0)
    check(H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
          fmt::format("{}: cannot read {}", fname.string(), path));
  return out;
}
std::size_t count(const std::vector<std::uint64_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}
}  // namespace

std::vector<double> H5File::read_doubles(const std::string& path) const {
  return read_all<double>(id_, path_, path, H5T_NATIVE_DOUBLE, count(shape(path)));
}

std::vector<std::int64_t> H5File::read_ints(const std::string& path) const {
  return read_all<std::int64_t>(id_, path_, path, H5T_NATIVE_INT64, count(shape(path)));
}

std::vector<double> H5File::attribute_doubles(const std::string& object,
                                              const std::string& name) const {
  Handle o = open_object(id_, object);
  Handle a(o.ok() ? H5Aopen(o.get(), name.c_str(), H5P_DEFAULT) : -1, H5Aclose);
  if (!a.ok())
    throw H5Error(fmt::format("{}: no attribute {} on {}", path_.string(), name, object));
  Handle s(H5Aget_space(a.get()), H5Sclose);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(s.get()));
  std::vector<double> v(n);
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()), "cannot read attribute " + name);
  return v;
}

double H5File::attribute_double(const std::string& object, const std::string& name) const {
  const auto v = attribute_doubles(object, name);
  if (v.size() != 1)
    throw H5Error(fmt::format("attribute {} of {} has {} values, not 1", name, object, v.size()));
  return v[0];
}

std::string H5File::attribute_string(const std::string& object, const std::string& name) const {
  Handle o = open_object(id_, object);
  Handle a(o.ok() ? H5Aopen(o.get(), name.c_str(), H5P_DEFAULT) : -1, H5Aclose);
  if (!a.ok())
    throw H5Error(fmt::format("{}: no attribute {} on {}", path_.string(), name, object));
  Handle type(H5Aget_type(a.get()), H5Tclose);
  std::string v(H5Tget_size(type.get()), '\0');
  check(H5Aread(a.get(), type.get(), v.data()), "cannot read attribute " + name);
  v.resize(v.find('\0') == std::string::npos ? v.size() : v.find('\0'));
  return v;
}

}  // namespace blast::io
