// The C interface common/coupling/blast_participant.h and the Python binding on it, as a
// third-party solver uses them (docs/COUPLING.md):
// * the option readers, the declarations and the --describe helper, against a segment this
//   test lays out itself (it plays the coupler) and a resolved scene file;
// * gas participants in C (tests/coupling/participants/linear_gas.c) and in Python
//   (tests/coupling/participants/linear_gas.py, run by python3) reproduce the C++ participant of the same
//   model window by window; their --describe documents are accepted by the coupler and a key
//   they do not declare is refused; the scalars they declare with roles reach the summary.
// Links libblast_participant.so only (not blast_common), like a third-party solver.
#include "common/coupling/blast_participant.h"
#include "common/coupling/segment.hpp"
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <thread>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// --- the C interface against a segment laid out here ------------------------------------------

/// The participant section the option readers read.
const json kGasSection = json::parse(R"({
  "executable": "my_gas", "rate": 1500, "time_step": 7e-7, "half": 2.5, "whole": 3.0,
  "name": "porous", "flag": true, "nothing": null,
  "options": {"rate": 2.5, "probes": [{"name": "hole", "x": 0.1}, {"name": "far"}]}
})");

/// A segment with one participant "gas" writing "pressure", over a resolved scene file; and
/// the participant attached to it through the C interface.
class CApi : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path dir = scratch_dir("c-api");
    scene_ = dir / "scene.resolved.json";
    json gas = kGasSection;
    gas["long"] = std::string(300, 'x');  // longer than the Python binding's first buffer
    std::ofstream(scene_) << json{{"scene", {{"name", "c-api"}}}, {"gas", gas}}.dump(2);
    coupling::SegmentLayout layout;
    layout.grid.nx = 2;
    layout.grid.ny = 1;
    layout.grid.a = 0.5;
    layout.grid.thickness = 1.0;
    layout.participants = {"gas"};
    layout.fields = {{"pressure", 0, layout.grid.node_count()}};
    layout.end_time = 1.0;
    layout.scene_file = scene_.string();
    seg_.emplace(coupling::Segment::create(layout));
    const std::string name = seg_->name();
    const char* argv[] = {"my_gas", "--blast-segment", name.c_str(), "--blast-participant", "gas"};
    p_ = blast_participant_create(5, argv);
    ASSERT_NE(p_, nullptr);
  }
  void TearDown() override { blast_participant_destroy(p_); }

  std::string error() const { return blast_participant_last_error(p_); }

  /// Plays the coupler's handshake: waits until the participant has initialized.
  coupling::ControlBlock& wait_initialized() const {
    coupling::ControlBlock& c = seg_->control(0);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (c.state.load() != static_cast<std::uint32_t>(coupling::ParticipantState::Initialized) &&
           std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_EQ(c.state.load(), static_cast<std::uint32_t>(coupling::ParticipantState::Initialized));
    return c;
  }

  fs::path scene_;
  std::optional<coupling::Segment> seg_;
  blast_participant* p_ = nullptr;
};

TEST_F(CApi, OptionReadersReadEachTypeFromTheParticipantsSection) {
  double x = 0;
  EXPECT_EQ(blast_participant_option_double(p_, "rate", &x), BLAST_OK);
  EXPECT_EQ(x, 1500.0);  // a JSON integer read as a number
  EXPECT_EQ(blast_participant_option_double(p_, "options.rate", &x), BLAST_OK);
  EXPECT_EQ(x, 2.5);
  EXPECT_EQ(blast_participant_option_double(p_, "options.probes.0.x", &x), BLAST_OK);
  EXPECT_EQ(x, 0.1);
  int64_t i = 0;
  EXPECT_EQ(blast_participant_option_int64(p_, "rate", &i), BLAST_OK);
  EXPECT_EQ(i, 1500);
  EXPECT_EQ(blast_participant_option_int64(p_, "whole", &i), BLAST_OK);  // 3.0: integral
  EXPECT_EQ(i, 3);
  int b = 0;
  EXPECT_EQ(blast_participant_option_bool(p_, "flag", &b), BLAST_OK);
  EXPECT_EQ(b, 1);
  char buf[16];
  EXPECT_EQ(blast_participant_option_string(p_, "options.probes.1.name", buf, sizeof buf),
            BLAST_OK);
  EXPECT_STREQ(buf, "far");
  EXPECT_EQ(blast_participant_option_string(p_, "name", buf, 7), BLAST_OK);  // 6 + NUL fit
  EXPECT_STREQ(buf, "porous");
  size_t n = 0;
  EXPECT_EQ(blast_participant_option_count(p_, "options.probes", &n), BLAST_OK);
  EXPECT_EQ(n, 2u);
}

TEST_F(CApi, OptionReadersNameThePathAndWhatWasFound) {
  double x = -1;
  EXPECT_EQ(blast_participant_option_double(p_, "options.rat", &x), BLAST_OPTION_MISSING);
  EXPECT_EQ(error(), "gas.options.rat: missing; gas.options has the keys: probes, rate");
  EXPECT_EQ(x, -1);  // left alone
  EXPECT_EQ(blast_participant_option_double(p_, "name", &x), BLAST_OPTION_WRONG_TYPE);
  EXPECT_EQ(error(), "gas.name is a string (\"porous\"), not a number");
  EXPECT_EQ(blast_participant_option_double(p_, "nothing", &x), BLAST_OPTION_WRONG_TYPE);
  EXPECT_EQ(blast_participant_option_double(p_, "rate.max", &x), BLAST_OPTION_WRONG_TYPE);
  EXPECT_EQ(error(), "gas.rate.max: gas.rate is an integer (1500), which has no member 'max'");
  int64_t i = -1;
  EXPECT_EQ(blast_participant_option_int64(p_, "half", &i), BLAST_OPTION_WRONG_TYPE);
  EXPECT_EQ(error(), "gas.half is a number (2.5), not an integer that fits int64_t");
  EXPECT_EQ(i, -1);
  int b = -1;
  EXPECT_EQ(blast_participant_option_bool(p_, "rate", &b), BLAST_OPTION_WRONG_TYPE);
  EXPECT_EQ(error(), "gas.rate is an integer (1500), not true or false");
  char buf[6] = "xxxxx";
  EXPECT_EQ(blast_participant_option_string(p_, "name", buf, sizeof buf), BLAST_BUFFER_TOO_SMALL);
  EXPECT_EQ(error(), "gas.name = \"porous\" needs a buffer of 7 bytes (with the final NUL), got 6");
  EXPECT_STREQ(buf, "");
  EXPECT_EQ(blast_participant_option_string(p_, "options.probes.2.name", buf, sizeof buf),
            BLAST_OPTION_MISSING);
  EXPECT_EQ(error(), "gas.options.probes.2: missing; gas.options.probes has 2 elements");
  EXPECT_EQ(blast_participant_option_string(p_, "options.probes.first", buf, sizeof buf),
            BLAST_OPTION_MISSING);
  EXPECT_EQ(error(), "gas.options.probes.first: gas.options.probes is an array: give an element "
                     "index (0, 1, ...), not 'first'");
  EXPECT_EQ(blast_participant_option_double(p_, "options..rate", &x), BLAST_OPTION_MISSING);
  EXPECT_EQ(error(), "gas.options..rate: malformed option path (an empty part)");
}

TEST_F(CApi, DeclaredScalarsAndFieldFilesReachTheControlBlock) {
  EXPECT_EQ(blast_participant_declare_scalar(p_, "energy", 6), BLAST_ERROR);  // no such role
  ASSERT_EQ(blast_participant_declare_scalar(p_, "energy", BLAST_SCALAR_ENERGY_IN), BLAST_OK);
  ASSERT_EQ(blast_participant_declare_scalar(p_, "first", BLAST_SCALAR_BALANCE_ERROR), BLAST_OK);
  EXPECT_EQ(blast_participant_declare_scalar(p_, "first", BLAST_SCALAR_ENERGY_OUT), BLAST_ERROR);
  EXPECT_EQ(error(), "declare_scalar: scalar 'first' is declared twice");
  // A target is for a declared BalanceError scalar, finite and > 0.
  EXPECT_EQ(blast_participant_declare_target(p_, "energy", 1e-3), BLAST_ERROR);
  EXPECT_EQ(blast_participant_declare_target(p_, "undeclared", 1e-3), BLAST_ERROR);
  EXPECT_EQ(blast_participant_declare_target(p_, "first", -1.0), BLAST_ERROR);
  ASSERT_EQ(blast_participant_declare_target(p_, "first", 1e-6), BLAST_OK);
  ASSERT_EQ(blast_participant_declare_field_file(p_, "my_gas.h5"), BLAST_OK);
  const char* writes[] = {"pressure"};
  const char* scalars[] = {"mean", "first"};
  int status = -1;
  std::thread participant(
      [&] { status = blast_participant_initialize(p_, writes, 1, nullptr, 0, scalars, 2); });
  coupling::ControlBlock& c = wait_initialized();
  c.command = static_cast<std::uint32_t>(coupling::Command::Finish);  // the run is over
  c.go.post();
  participant.join();
  ASSERT_EQ(status, BLAST_OK) << error();
  // initialize's names first (roles from declare_scalar, else Diagnostic), then the others.
  ASSERT_EQ(c.n_scalars, 3u);
  EXPECT_STREQ(c.scalar_names[0], "mean");
  EXPECT_STREQ(c.scalar_names[1], "first");
  EXPECT_STREQ(c.scalar_names[2], "energy");
  EXPECT_EQ(c.scalar_roles[0], BLAST_SCALAR_DIAGNOSTIC);
  EXPECT_EQ(c.scalar_roles[1], BLAST_SCALAR_BALANCE_ERROR);
  EXPECT_EQ(c.scalar_roles[2], BLAST_SCALAR_ENERGY_IN);
  EXPECT_EQ(c.scalar_targets[0], 0.0);  // none
  EXPECT_EQ(c.scalar_targets[1], 1e-6);
  EXPECT_EQ(c.scalar_targets[2], 0.0);
  ASSERT_EQ(c.n_field_files, 1u);
  EXPECT_STREQ(c.field_files[0], "my_gas.h5");
  EXPECT_EQ(blast_participant_is_coupling_ongoing(p_), 0);
  EXPECT_EQ(blast_participant_declare_scalar(p_, "late", BLAST_SCALAR_DIAGNOSTIC),
            BLAST_PROTOCOL_ERROR);
  EXPECT_EQ(blast_participant_write_scalar(p_, "undeclared", 1.0), BLAST_PROTOCOL_ERROR);
  EXPECT_EQ(blast_participant_finalize(p_), BLAST_OK);
}

TEST_F(CApi, ABadFieldFileIsRefusedByInitialize) {
  ASSERT_EQ(blast_participant_declare_field_file(p_, "../gas.h5"), BLAST_OK);
  const char* writes[] = {"pressure"};
  EXPECT_EQ(blast_participant_initialize(p_, writes, 1, nullptr, 0, nullptr, 0),
            BLAST_PROTOCOL_ERROR);
  EXPECT_EQ(error(), "field file '../gas.h5' must be a bare file name of 4 to 63 characters "
                     "ending in .h5");
}

/// The Python binding's option readers, in a process that attaches to this test's segment.
const char* const kPythonOptions = R"(
import sys
import blastsim_participant as bp
p = bp.Participant()
assert p.name == "gas" and p.node_count == 6, (p.name, p.node_count)
assert p.option_double("options.probes.0.x") == 0.1
assert p.option_int("rate") == 1500
assert p.option_bool("flag") is True and p.option_bool("absent", False) is False
assert p.option_string("options.probes.1.name") == "far"
assert p.option_string("long") == "x" * 300
assert p.option_count("options") == 2
assert p.option_double("options.rat", 7.0) == 7.0
for path, kind, text in [("options.rat", bp.OptionMissing, "gas.options.rat: missing"),
                         ("name", bp.OptionWrongType, "gas.name is a string")]:
    try:
        p.option_double(path)
        sys.exit("no error for " + path)
    except kind as e:
        assert e.message.startswith(text), e.message
print("python options ok")
)";

TEST_F(CApi, PythonOptionReadersReadTheSameAndRaiseWithTheMessage) {
  ::setenv("PYTHONPATH", (std::string(BLAST_SOURCE_DIR) + "/common/coupling/python").c_str(), 1);
  ::setenv("BLAST_PARTICIPANT_LIBRARY", BLAST_PARTICIPANT_LIBRARY, 1);
  const auto r = run_process({"/usr/bin/env", "python3", "-c", kPythonOptions, "--blast-segment",
                              seg_->name(), "--blast-participant", "gas"},
                             std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("python options ok"), std::string::npos) << r.output;
}

TEST(CApiDescribe, PrintsTheDocumentOnlyWhenAsked) {
  const char* doc = R"({"blastsim_describe": 1, "models": {}})";
  const char* plain[] = {"my_gas", "--blast-segment", "s"};
  const char* asked[] = {"python3", "my_gas.py", "--describe"};
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(blast_describe_if_asked(3, plain, doc), 0);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(blast_describe_if_asked(3, asked, doc), 1);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), std::string(doc) + "\n");
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(blast_describe_if_asked(3, asked, "{\"models\": {}}"), -1);
  EXPECT_EQ(blast_describe_if_asked(3, asked, "not json"), -1);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
}

// --- the example solvers in coupled runs ------------------------------------------------------

struct Run {
  Histories histories;
  json report;  ///< run.json
};

Run run(const json& scene, const std::string& name) {
  const auto dir = scratch_dir(name);
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(120));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream report(dir / "results" / "run.json");
  return {read_histories(dir / "results" / "histories.csv"), json::parse(report)};
}

/// The C++ linear-ode gas's keys of CInterface.json, for a gas program of the same model.
json model_keys() {
  json keys = load_test_scene("CInterface").at("gas");
  keys.erase("executable");
  keys.erase("model");
  return keys;
}

/// Runs the C++ gas and `external` (a gas section) in its place; their histories must agree
/// to round-off. Returns the external run.
Run expect_same_as_cpp(const std::string& name, const json& external) {
  const json cpp = load_test_scene("CInterface");
  json other = cpp;
  other["gas"] = external;
  const Run a = run(cpp, "cpp-gas-" + name);
  Run b = run(other, name + "-gas");
  const Histories &ha = a.histories, &hb = b.histories;
  EXPECT_EQ(ha.rows.size(), hb.rows.size());
  EXPECT_GT(ha.rows.size(), 50u);
  for (const char* col : {"gas.first", "gas.last", "gas.mean", "solid.first", "solid.last"}) {
    const std::size_t ia = column_of(ha, col), ib = column_of(hb, col);
    for (std::size_t k = 0; k < std::min(ha.rows.size(), hb.rows.size()); ++k)
      EXPECT_NEAR(ha.rows[k][ia], hb.rows[k][ib], 1e-13 * (1.0 + std::abs(ha.rows[k][ia])))
          << name << ": " << col << " in window " << k;
  }
  EXPECT_GT(std::abs(ha.last("gas.mean")), 1e-3);  // the gas really was driven
  return b;
}

/// The budget of the ODE the examples publish, summed by the coupler by declared role.
void expect_budget_in_summary(const json& report) {
  const json& s = report.at("summary");
  const json& budget = s.at("energy_budget");
  EXPECT_TRUE(budget.at("in").contains("gas.source")) << budget.dump();
  EXPECT_TRUE(budget.at("out").contains("gas.held")) << budget.dump();
  EXPECT_TRUE(budget.at("out").contains("gas.decayed")) << budget.dump();
  EXPECT_GT(budget.at("in").at("gas.source").get<double>(), 1e-3);
  // The trapezoidal rule on the decay: second order in the sub-step.
  EXPECT_LT(std::abs(budget.at("relative_error").get<double>()), 1e-6) << budget.dump();
  EXPECT_LT(s.at("balance_errors").at("gas.balance_error").at("max_abs").get<double>(), 1e-6);
  // The target the example declares reached the coupler's verdict (declare_target).
  const json& figures = s.at("targets").at("figures");
  const auto target = std::find_if(figures.begin(), figures.end(), [](const json& f) {
    return f.at("figure") == "gas.balance_error";
  });
  ASSERT_NE(target, figures.end()) << figures.dump();
  EXPECT_EQ(target->at("target").get<double>(), 1e-6) << target->dump();
  EXPECT_EQ(target->at("status").get<std::string>(), "holds") << target->dump();
}

std::string c_gas() { return (bin_dir() / "blast_test_linear_gas_c").string(); }
std::string python_gas() {
  return std::string(BLAST_SOURCE_DIR) + "/tests/coupling/participants/linear_gas.py";
}
fs::path library_dir() { return fs::path(BLAST_PARTICIPANT_LIBRARY).parent_path(); }

TEST(CInterface, CGasParticipantMatchesTheCppOne) {
  json gas = model_keys();
  gas["executable"] = c_gas();
  expect_budget_in_summary(expect_same_as_cpp("c", gas).report);
}

TEST(CInterface, PythonGasParticipantMatchesTheCppOne) {
  // The binding as a build leaves it: copied beside the library, which it finds there.
  ::unsetenv("BLAST_PARTICIPANT_LIBRARY");
  ::setenv("PYTHONPATH", library_dir().c_str(), 1);
  json gas = model_keys();
  gas["executable"] = "python3";
  gas["arguments"] = {python_gas()};
  expect_budget_in_summary(expect_same_as_cpp("python", gas).report);
}

TEST(CInterface, PythonGasParticipantWithoutDescribeReadsItsOptions) {
  // The binding from the source tree, the library named by BLAST_PARTICIPANT_LIBRARY.
  ::setenv("BLAST_PARTICIPANT_LIBRARY", BLAST_PARTICIPANT_LIBRARY, 1);
  ::setenv("PYTHONPATH", (std::string(BLAST_SOURCE_DIR) + "/common/coupling/python").c_str(), 1);
  const json gas = {{"executable", "python3"}, {"arguments", {python_gas()}},
                    {"describe", false},       {"writes", {"pressure"}},
                    {"order", 0},              {"options", model_keys()}};
  expect_same_as_cpp("python-options", gas);
}

TEST(CInterface, APythonGasThatFailsStopsTheRunWithItsMessage) {
  ::setenv("BLAST_PARTICIPANT_LIBRARY", BLAST_PARTICIPANT_LIBRARY, 1);
  ::setenv("PYTHONPATH", (std::string(BLAST_SOURCE_DIR) + "/common/coupling/python").c_str(), 1);
  json scene = load_test_scene("CInterface");
  json options = model_keys();
  options["time_step"] = "short";  // unchecked (describe false): the solver finds out
  scene["gas"] = {{"executable", "python3"}, {"arguments", {python_gas()}},
                  {"describe", false},       {"writes", {"pressure"}},
                  {"order", 0},              {"options", options}};
  const auto dir = scratch_dir("python-gas-fails");
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("gas.options.time_step is a string (\"short\"), not a number"),
            std::string::npos)
      << r.output;
}

TEST(CInterface, AKeyTheCGasDoesNotDescribeIsRefused) {
  json scene = load_test_scene("CInterface");
  scene["gas"] = model_keys();
  scene["gas"]["executable"] = c_gas();
  scene["gas"]["rat"] = 1500;
  const auto dir = scratch_dir("c-gas-bad-key");
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(60));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("gas.rat"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rate"), std::string::npos) << r.output;  // the key it may mean
}

}  // namespace
}  // namespace blast::testing
