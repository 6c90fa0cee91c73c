// The C interface of blast_participant.h over blast::coupling::Participant, and the option
// readers over the participant's section of the resolved scene.
#include "common/coupling/blast_participant.h"

#include "common/coupling/participant.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

using blast::coupling::ScalarRole;

static_assert(BLAST_SCALAR_DIAGNOSTIC == static_cast<int>(ScalarRole::Diagnostic));
static_assert(BLAST_SCALAR_BALANCE_ERROR == static_cast<int>(ScalarRole::BalanceError));
static_assert(BLAST_SCALAR_ENERGY_IN == static_cast<int>(ScalarRole::EnergyIn));
static_assert(BLAST_SCALAR_ENERGY_OUT == static_cast<int>(ScalarRole::EnergyOut));
static_assert(BLAST_SCALAR_INTERFACE_WORK_DONE ==
              static_cast<int>(ScalarRole::InterfaceWorkDone));
static_assert(BLAST_SCALAR_INTERFACE_WORK_RECEIVED ==
              static_cast<int>(ScalarRole::InterfaceWorkReceived));
static_assert(BLAST_SCALAR_INTERFACE_WORK_RECEIVED + 1 == blast::coupling::kScalarRoleCount);

struct blast_participant {
  std::unique_ptr<blast::coupling::Participant> impl;
  std::string error;
  std::string name;
  std::string scene;
  std::vector<blast::coupling::Scalar> declared_scalars;  ///< by declare_scalar, in order
  std::vector<std::string> field_files;
  bool restart = false;      ///< declare_restart: Interface::restart
  std::string restart_path;  ///< the last restart_path() answer, kept for the caller
  bool initialized = false;
  std::optional<nlohmann::json> section;  ///< this participant's scene section, once read
};

namespace {

using nlohmann::json;

/// A failure of an option reader: its status and message.
struct OptionError {
  int status;
  std::string message;
};

/// A JSON value for a message: short, on one line.
std::string shown(const json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

const char* type_of(const json& v) {
  if (v.is_number_integer()) return "an integer";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

std::string key_list(const json& object) {
  std::string out;
  for (auto it = object.begin(); it != object.end(); ++it)
    out += (out.empty() ? "" : ", ") + it.key();
  return out.empty() ? "none" : out;
}

/// One step of a dotted path: the member `part` of object `v`, or its element `part`.
const json& step_into(const json& v, const std::string& part, const std::string& where) {
  const std::string here = where + "." + part;
  if (v.is_object()) {
    const auto it = v.find(part);
    if (it == v.end())
      throw OptionError{BLAST_OPTION_MISSING,
                        fmt::format("{}: missing; {} has the keys: {}", here, where, key_list(v))};
    return *it;
  }
  if (v.is_array()) {
    std::size_t i = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), i);
    if (ec != std::errc() || end != part.data() + part.size())
      throw OptionError{BLAST_OPTION_MISSING,
                        fmt::format("{}: {} is an array: give an element index (0, 1, ...), not "
                                    "'{}'",
                                    here, where, part)};
    if (i >= v.size())
      throw OptionError{BLAST_OPTION_MISSING, fmt::format("{}: missing; {} has {} elements", here,
                                                          where, v.size())};
    return v[i];
  }
  throw OptionError{BLAST_OPTION_WRONG_TYPE,
                    fmt::format("{}: {} is {} ({}), which has no member '{}'", here, where,
                                type_of(v), shown(v), part)};
}

/// The value at dotted `path` inside `section` (named `name` in messages).
const json& value_at(const json& section, const std::string& name, const char* path) {
  if (path == nullptr || *path == '\0')
    throw OptionError{BLAST_OPTION_MISSING, fmt::format("{}: empty option path", name)};
  const std::string text = path;
  const json* v = &section;
  std::string where = name;
  std::size_t from = 0;
  for (;;) {
    const std::size_t dot = text.find('.', from);
    const std::string part = text.substr(from, dot == std::string::npos ? dot : dot - from);
    if (part.empty())
      throw OptionError{BLAST_OPTION_MISSING,
                        fmt::format("{}.{}: malformed option path (an empty part)", name, text)};
    v = &step_into(*v, part, where);
    where += "." + part;
    if (dot == std::string::npos) return *v;
    from = dot + 1;
  }
}

OptionError wrong_type(const blast_participant& p, const char* path, const json& v,
                       const char* wanted) {
  return {BLAST_OPTION_WRONG_TYPE, fmt::format("{}.{} is {} ({}), not {}", p.name, path,
                                               type_of(v), shown(v), wanted)};
}

/// This participant's section of the resolved scene, read on first use.
const json& section_of(blast_participant& p) {
  if (p.section) return *p.section;
  std::ifstream in(p.scene);
  const json scene = json::parse(in, nullptr, false);
  if (!in.is_open() || scene.is_discarded() || !scene.is_object())
    throw OptionError{BLAST_ERROR,
                      fmt::format("cannot read the resolved scene '{}' as JSON", p.scene)};
  const auto it = scene.find(p.name);
  if (it == scene.end())
    throw OptionError{BLAST_ERROR, fmt::format("the resolved scene '{}' has no section '{}'",
                                               p.scene, p.name)};
  p.section = *it;
  return *p.section;
}

/// Looks up `path` and hands its value to `take`, which throws OptionError or sets *out.
template <class F>
int read_option(blast_participant* p, const char* path, F&& take) {
  if (p == nullptr) return BLAST_ERROR;
  try {
    take(value_at(section_of(*p), p->name, path));
    return BLAST_OK;
  } catch (const OptionError& e) {
    p->error = e.message;
    return e.status;
  }
}

/// Runs `f`, turning exceptions into a status code and the stored message.
template <class F>
int guarded(blast_participant* p, F&& f) {
  if (p == nullptr) return BLAST_ERROR;
  try {
    f(*p->impl);
    return BLAST_OK;
  } catch (const blast::coupling::Aborted& e) {
    p->error = e.what();
    return BLAST_ABORTED;
  } catch (const blast::coupling::ProtocolError& e) {
    p->error = e.what();
    return BLAST_PROTOCOL_ERROR;
  } catch (const std::exception& e) {
    p->error = e.what();
    return BLAST_ERROR;
  }
}

std::vector<std::string> strings(const char* const* list, size_t n) {
  return list == nullptr ? std::vector<std::string>{} : std::vector<std::string>(list, list + n);
}

/// The scalars given to initialize (roles from declare_scalar, else Diagnostic), then the
/// declared ones not given.
std::vector<blast::coupling::Scalar> scalars_of(const blast_participant& p,
                                                const std::vector<std::string>& names) {
  std::vector<blast::coupling::Scalar> out;
  for (const std::string& n : names) {
    const auto d = std::ranges::find(p.declared_scalars, n, &blast::coupling::Scalar::name);
    if (d == p.declared_scalars.end())
      out.emplace_back(n);
    else
      out.push_back(*d);
  }
  for (const auto& d : p.declared_scalars)
    if (std::ranges::find(names, d.name) == names.end()) out.push_back(d);
  return out;
}

/// Refuses a declaration after initialize.
void check_before_initialize(const blast_participant& p, const char* what) {
  if (p.initialized)
    throw blast::coupling::ProtocolError(
        fmt::format("{}: declarations are made before initialize; the set of scalars and field "
                    "files is fixed once initialize has been called",
                    what));
}

/// Is `json` a --describe document's outline? Empty: yes; else what is wrong.
std::string describe_outline_problem(const char* text) {
  if (text == nullptr) return "the description is NULL";
  const json d = json::parse(text, nullptr, false);
  if (d.is_discarded()) return "the description is not valid JSON";
  if (!d.is_object() || !d.contains("blastsim_describe") || !d.contains("models"))
    return "the description is not a JSON object with \"blastsim_describe\" and \"models\"";
  return "";
}

}  // namespace

extern "C" {

int blast_describe_if_asked(int argc, const char* const* argv, const char* description_json) {
  bool asked = false;
  for (int i = 1; i < argc; ++i) asked = asked || std::strcmp(argv[i], "--describe") == 0;
  if (!asked) return 0;
  const std::string problem = describe_outline_problem(description_json);
  if (!problem.empty()) {
    std::fprintf(stderr, "blast_describe_if_asked: %s (docs/COUPLING.md has the format)\n",
                 problem.c_str());
    return -1;
  }
  std::printf("%s\n", description_json);
  std::fflush(stdout);
  return 1;
}

blast_participant* blast_participant_create(int argc, const char* const* argv) {
  try {
    auto p = std::make_unique<blast_participant>();
    p->impl = std::make_unique<blast::coupling::Participant>(argc, argv);
    p->name = p->impl->name();
    p->scene = p->impl->sceneFile();
    return p.release();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blast_participant_create: %s\n", e.what());
    return nullptr;
  }
}

void blast_participant_destroy(blast_participant* p) { delete p; }

const char* blast_participant_last_error(const blast_participant* p) {
  return p == nullptr ? "null participant" : p->error.c_str();
}

const char* blast_participant_name(const blast_participant* p) { return p->name.c_str(); }

void blast_participant_grid(const blast_participant* p, blast_grid* grid) {
  const auto& g = p->impl->grid();
  *grid = blast_grid{g.nx, g.ny, {g.x0, g.y0}, g.a, g.thickness};
}

size_t blast_participant_node_count(const blast_participant* p) { return p->impl->nodeCount(); }
const char* blast_participant_scene_file(const blast_participant* p) { return p->scene.c_str(); }
int blast_participant_has_data(const blast_participant* p, const char* field) {
  return p->impl->hasData(field) ? 1 : 0;
}

int blast_participant_initialize(blast_participant* p, const char* const* writes, size_t n_writes,
                                 const char* const* reads, size_t n_reads,
                                 const char* const* scalars, size_t n_scalars) {
  return guarded(p, [&](auto& q) {
    q.initialize({strings(writes, n_writes), strings(reads, n_reads),
                  scalars_of(*p, strings(scalars, n_scalars)), p->field_files, p->restart});
    p->initialized = true;
  });
}

int blast_participant_declare_scalar(blast_participant* p, const char* name, int role) {
  const int status = guarded(p, [&](auto&) { check_before_initialize(*p, "declare_scalar"); });
  if (status != BLAST_OK) return status;
  if (name == nullptr || role < 0 || role >= blast::coupling::kScalarRoleCount) {
    p->error = fmt::format("declare_scalar('{}', {}): the role is one of enum blast_scalar_role "
                           "(0 to {})",
                           name ? name : "(null)", role, blast::coupling::kScalarRoleCount - 1);
    return BLAST_ERROR;
  }
  if (std::ranges::find(p->declared_scalars, name, &blast::coupling::Scalar::name) !=
      p->declared_scalars.end()) {
    p->error = fmt::format("declare_scalar: scalar '{}' is declared twice", name);
    return BLAST_ERROR;
  }
  p->declared_scalars.emplace_back(name, static_cast<ScalarRole>(role));
  return BLAST_OK;
}

int blast_participant_declare_target(blast_participant* p, const char* name, double target) {
  const int status = guarded(p, [&](auto&) { check_before_initialize(*p, "declare_target"); });
  if (status != BLAST_OK) return status;
  const auto d = name == nullptr ? p->declared_scalars.end()
                                 : std::ranges::find(p->declared_scalars, name,
                                                     &blast::coupling::Scalar::name);
  if (d == p->declared_scalars.end() || d->role != ScalarRole::BalanceError ||
      !(std::isfinite(target) && target > 0.0)) {
    p->error = fmt::format("declare_target('{}', {}): the name must be declared before with "
                           "BLAST_SCALAR_BALANCE_ERROR and the target be finite and > 0",
                           name ? name : "(null)", target);
    return BLAST_ERROR;
  }
  d->target = target;
  return BLAST_OK;
}

int blast_participant_declare_field_file(blast_participant* p, const char* file_name) {
  return guarded(p, [&](auto&) {
    check_before_initialize(*p, "declare_field_file");
    p->field_files.emplace_back(file_name ? file_name : "");
  });
}

int blast_participant_declare_restart(blast_participant* p) {
  return guarded(p, [&](auto&) {
    check_before_initialize(*p, "declare_restart");
    p->restart = true;
  });
}

int blast_participant_requires_writing_restart(const blast_participant* p) {
  return p->impl->requiresWritingRestart() ? 1 : 0;
}
int blast_participant_is_restart(const blast_participant* p) { return p->impl->isRestart() ? 1 : 0; }
uint64_t blast_participant_scene_hash(const blast_participant* p) { return p->impl->sceneHash(); }

const char* blast_participant_restart_path(blast_participant* p) {
  const int status = guarded(p, [&](auto& q) { p->restart_path = q.restartPath().string(); });
  return status == BLAST_OK ? p->restart_path.c_str() : nullptr;
}

int blast_participant_restart_written(blast_participant* p) {
  return guarded(p, [&](auto& q) { q.restartWritten(); });
}

int blast_participant_option_double(blast_participant* p, const char* path, double* out) {
  return read_option(p, path, [&](const json& v) {
    if (!v.is_number()) throw wrong_type(*p, path, v, "a number");
    *out = v.get<double>();
  });
}

int blast_participant_option_int64(blast_participant* p, const char* path, int64_t* out) {
  return read_option(p, path, [&](const json& v) {
    if (v.is_number_unsigned() && v.get<std::uint64_t>() <= INT64_MAX) {
      *out = v.get<std::int64_t>();
    } else if (v.is_number_integer() && !v.is_number_unsigned()) {
      *out = v.get<std::int64_t>();
    } else if (v.is_number_float() && std::trunc(v.get<double>()) == v.get<double>() &&
               std::abs(v.get<double>()) < 9.0e15) {
      *out = static_cast<std::int64_t>(v.get<double>());
    } else {
      throw wrong_type(*p, path, v, "an integer that fits int64_t");
    }
  });
}

int blast_participant_option_bool(blast_participant* p, const char* path, int* out) {
  return read_option(p, path, [&](const json& v) {
    if (!v.is_boolean()) throw wrong_type(*p, path, v, "true or false");
    *out = v.get<bool>() ? 1 : 0;
  });
}

int blast_participant_option_string(blast_participant* p, const char* path, char* buf,
                                    size_t size) {
  return read_option(p, path, [&](const json& v) {
    if (!v.is_string()) throw wrong_type(*p, path, v, "a string");
    const auto& s = v.get_ref<const std::string&>();
    if (s.size() + 1 > size) {
      if (size > 0) buf[0] = '\0';
      throw OptionError{BLAST_BUFFER_TOO_SMALL,
                        fmt::format("{}.{} = {} needs a buffer of {} bytes (with the final NUL), "
                                    "got {}",
                                    p->name, path, shown(v), s.size() + 1, size)};
    }
    std::memcpy(buf, s.c_str(), s.size() + 1);
  });
}

int blast_participant_option_count(blast_participant* p, const char* path, size_t* out) {
  return read_option(p, path, [&](const json& v) {
    if (!v.is_array() && !v.is_object()) throw wrong_type(*p, path, v, "an array or an object");
    *out = v.size();
  });
}

int blast_participant_is_coupling_ongoing(const blast_participant* p) {
  return p->impl->isCouplingOngoing() ? 1 : 0;
}

double blast_participant_max_time_step_size(const blast_participant* p) {
  return p->impl->isCouplingOngoing() ? p->impl->maxTimeStepSize() : 0.0;
}

int blast_participant_advance(blast_participant* p, double dt) {
  return guarded(p, [&](auto& q) { q.advance(dt); });
}
int blast_participant_finalize(blast_participant* p) {
  return guarded(p, [&](auto& q) { q.finalize(); });
}
int blast_participant_abort(blast_participant* p, const char* message) {
  return guarded(p, [&](auto& q) { q.abort(message); });
}
int blast_participant_startup_progress(blast_participant* p, const char* what) {
  return guarded(p, [&](auto& q) { q.startupProgress(what); });
}

double blast_participant_time(const blast_participant* p) { return p->impl->time(); }
double blast_participant_window_start(const blast_participant* p) {
  return p->impl->windowStart();
}
double blast_participant_window_end(const blast_participant* p) { return p->impl->windowEnd(); }
uint64_t blast_participant_window_index(const blast_participant* p) {
  return p->impl->windowIndex();
}
int blast_participant_requires_output(const blast_participant* p) {
  return p->impl->requiresOutput() ? 1 : 0;
}
int blast_participant_requires_writing_checkpoint(const blast_participant* p) {
  return p->impl->requiresWritingCheckpoint() ? 1 : 0;
}
int blast_participant_requires_reading_checkpoint(const blast_participant* p) {
  return p->impl->requiresReadingCheckpoint() ? 1 : 0;
}
int blast_participant_set_max_next_window(blast_participant* p, double seconds) {
  return guarded(p, [&](auto& q) { q.setMaxNextWindow(seconds); });
}

const double* blast_participant_read_data(blast_participant* p, const char* field) {
  const double* data = nullptr;
  return guarded(p, [&](auto& q) { data = q.readData(field).data(); }) == BLAST_OK ? data
                                                                                  : nullptr;
}

int blast_participant_is_end_data_available(const blast_participant* p) {
  return p->impl->isEndDataAvailable() ? 1 : 0;
}

int blast_participant_read_data_at(blast_participant* p, const char* field, double tau,
                                   double* out, size_t count) {
  return guarded(p, [&](auto& q) { q.readDataAt(field, tau, {out, count}); });
}

double* blast_participant_write_data(blast_participant* p, const char* field) {
  double* data = nullptr;
  return guarded(p, [&](auto& q) { data = q.writeData(field).data(); }) == BLAST_OK ? data
                                                                                   : nullptr;
}

int blast_participant_write_scalar(blast_participant* p, const char* name, double value) {
  return guarded(p, [&](auto& q) { q.writeScalar(name, value); });
}

}  // extern "C"
