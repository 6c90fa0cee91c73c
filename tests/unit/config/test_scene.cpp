// The scene schema (common/config/scene_schema.cpp and its sections), the participant sections
// resolved against what their programs describe (in memory here: describers.hpp), and the checks
// resolve_scene adds.
#include "common/config/scene.hpp"
#include "common/config/scene_schema_sections.hpp"

#include "tests/unit/config/config_error.hpp"
#include "tests/unit/config/describers.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace blast::config {
namespace {

using nlohmann::json;
using test::error_of;

/// The smallest scene that runs: a solid-only test participant.
json minimal_scene() {
  return json::parse(R"({
    "scene":    { "name": "t", "end_time": 1e-3 },
    "grid":     { "cell_size": 0.1, "cells": [10, 20] },
    "coupling": { "window": 1e-6 },
    "solid":    { "model": "linear-ode", "executable": "blast_test_linear_solid" }
  })");
}

/// The gas side of the linear-ode test participant.
json linear_gas() {
  return {{"model", "linear-ode"}, {"executable", "blast_test_linear_gas"}};
}

/// A program that is not asked for its keys.
json undescribed_gas() {
  return {{"executable", "my_gas"}, {"describe", false}, {"writes", {"pressure"}}, {"order", 0}};
}

json resolve(const json& scene, const std::string& origin = "") {
  return resolve_scene(scene, origin, test::bundled());
}

/// minimal_scene() with `value` set at the JSON pointer `pointer`.
json with(const std::string& pointer, const json& value) {
  json scene = minimal_scene();
  scene[json::json_pointer(pointer)] = value;
  return scene;
}

/// minimal_scene() without the key at `pointer`.
json without(const std::string& pointer) {
  json scene = minimal_scene();
  const json::json_pointer p(pointer);
  scene[p.parent_pointer()].erase(p.back());
  return scene;
}

std::string scene_error(const json& scene) {
  return error_of([&] { (void)resolve(scene); }).what();
}

// --- defaults ---------------------------------------------------------------------------------

TEST(SceneSchema, FillsTheDefaultsOfSceneGridAndCoupling) {
  const json out = resolve(minimal_scene(), "");
  EXPECT_EQ(out.at("scene"), json::parse(R"({
    "name": "t", "description": "", "start_time": 0.0, "end_time": 1e-3, "progress_interval": 2.0,
    "output": { "folder": "", "every": 0.0, "history_every": 0.0 } })"));
  EXPECT_EQ(out.at("grid"), json::parse(R"({
    "origin": [0.0, 0.0], "cell_size": 0.1, "cells": [10, 20], "thickness": 1.0 })"));
  EXPECT_EQ(out.at("coupling"), json::parse(R"({
    "scheme": "serial-explicit", "window": 1e-6, "timeout": 30.0, "startup_timeout": 30.0,
    "implicit": { "relative_tolerance": 1e-6, "absolute_tolerance": 1e-14, "max_iterations": 50,
                  "on_no_convergence": "stop", "accelerator": "iqn-ils", "omega": 0.5,
                  "reuse_windows": 8, "qr_filter": 1e-10 },
    "restart": { "enabled": true }, "window_control": "fixed",
    "adaptive": { "tolerance": 0.005, "min_window": 1e-8, "max_window": 1e-4, "growth": 2.0,
                  "shrink": 0.2, "safety": 0.8, "participant_limits": false,
                  "repeat_above": 2.0 },
    "targets": { "energy_budget": 0.02, "interface_mismatch": 0.01 } })"));
  EXPECT_FALSE(out.contains("gas"));
}

TEST(SceneSchema, FillsTheDefaultsOfTheLinearOdeSolid) {
  EXPECT_EQ(resolve(minimal_scene(), "").at("solid"), json::parse(R"({
    "model": "linear-ode", "executable": "blast_test_linear_solid", "arguments": [], "threads": 0,
    "describe": true, "writes": ["solid_volume"], "order": 1, "checkpoint": true, "rate": 2000.0,
    "gain": 1000.0, "initial": 1.0, "node_spread": 0.5, "time_step": 3e-7, "interface_work": false,
    "source": 0.0, "source_start": 0.0,
    "fault": { "hang_at": -1.0, "exit_at": -1.0, "getters_at": -1.0, "overrun_at": -1.0,
               "protocol_version": 0, "read_field": "", "ignore_checkpoints": false,
               "ignore_restarts": false, "no_restart": false, "report_errors": true } })"));
}

TEST(SceneSchema, FillsTheDefaultsOfTheLinearOdeGas) {
  const json out = resolve(with("/gas", linear_gas()), "");
  EXPECT_EQ(out.at("gas"), json::parse(R"({
    "model": "linear-ode", "executable": "blast_test_linear_gas", "arguments": [], "threads": 0,
    "describe": true, "writes": ["pressure"], "order": 0, "checkpoint": true, "rate": 1500.0,
    "gain": 800.0, "initial": 0.0, "node_spread": 0.5, "time_step": 7e-6, "interface_work": false,
    "source": 0.0, "source_start": 0.0,
    "fault": { "hang_at": -1.0, "exit_at": -1.0, "getters_at": -1.0, "overrun_at": -1.0,
               "protocol_version": 0, "read_field": "", "ignore_checkpoints": false,
               "ignore_restarts": false, "no_restart": false, "report_errors": true } })"));
}

TEST(SceneSchema, PassesTheOptionsOfAnUndescribedProgramUnchecked) {
  json gas = undescribed_gas();
  gas["options"] = json::parse(R"({"cfl": 0.5, "anything": {"goes": true}})");
  const json out = resolve(with("/gas", gas), "");
  EXPECT_EQ(out.at("gas"), json::parse(R"({
    "executable": "my_gas", "arguments": [], "threads": 0, "describe": false,
    "writes": ["pressure"], "order": 0, "checkpoint": false, "options": { "cfl": 0.5, "anything": { "goes": true } } })"));
  EXPECT_EQ(scene_error(with("/gas", {{"describe", false}})),
            "missing required key 'gas.executable' (a string): program to run: a bare name is "
            "looked up beside the coupler, then on PATH; a name with a '/' is taken from the "
            "current directory");
  gas.erase("writes");
  EXPECT_EQ(scene_error(with("/gas", gas)),
            "missing required key 'gas.writes' (an array of strings): interface fields this "
            "participant writes (describe true: by default what its program describes)");
  gas["writes"] = {"pressure"};
  gas["rate"] = 1.0;
  EXPECT_EQ(scene_error(with("/gas", gas)),
            "unknown key 'gas.rate'; allowed keys: executable, arguments, threads, describe, "
            "writes, order, checkpoint, options");
}

TEST(SceneSchema, TheModelKeyMayBeLeftOutWhenTheProgramHasOne) {
  json scene = minimal_scene();
  scene["solid"].erase("model");
  EXPECT_EQ(resolve(scene).at("solid"), resolve(minimal_scene()).at("solid"));
  scene["gas"] = {{"executable", "multi_gas"}};
  EXPECT_EQ(scene_error(scene),
            "missing required key 'gas.model' (a string, one of: linear-ode, porous-flow): "
            "selects the kind of 'gas'; each kind has its own keys");
}

TEST(SceneSchema, TheSceneMayOverrideWritesAndOrder) {
  json scene = with("/gas", linear_gas());
  scene["gas"]["order"] = 5;
  scene["solid"]["writes"] = {"solid_volume", "extra"};
  const json out = resolve(scene);
  EXPECT_EQ(out.at("gas").at("order"), 5);
  EXPECT_EQ(out.at("solid").at("writes"), json::parse(R"(["solid_volume", "extra"])"));
  scene["gas"]["writes"] = {"extra"};
  EXPECT_EQ(scene_error(scene),
            "solid.writes: field 'extra' is written by 'gas' already; each field has one writer");
  EXPECT_EQ(scene_error(with("/solid/writes", {std::string(32, 'f')})),
            R"(solid.writes[0] = "ffffffffffffffffffffffffffffffff": a field name has 1 to 31 )"
            "characters");
}

TEST(SceneSchema, AnyOtherTopLevelKeyIsAParticipant) {
  json scene = minimal_scene();
  scene["heat-2"] = {{"executable", "blast_test_linear_gas"}};
  EXPECT_EQ(resolve(scene).at("heat-2").at("writes"), json::parse(R"(["pressure"])"));
  EXPECT_EQ(scene_error(with("/Gas", linear_gas())),
            "top-level key 'Gas' is neither a core section (scene, grid, coupling) nor a "
            "participant's name (1 to 31 characters of a-z, 0-9, '_', '-')");
  EXPECT_EQ(scene_error(with("/" + std::string(32, 'p'), linear_gas())).substr(0, 48),
            "top-level key 'pppppppppppppppppppppppppppppppp'");
  for (const char* name : {"p1", "p2", "p3", "p4"}) scene[name] = undescribed_gas();
  EXPECT_EQ(scene_error(scene),
            "the scene has 6 participant sections (heat-2, p1, p2, p3, p4, solid); at most 4 can "
            "take part in a run");
}

TEST(SceneSchema, NamesTheExecutableOfAProgramItDoesNotKnow) {
  const ConfigError e = error_of([] { (void)resolve(with("/solid/executable", "blast_test_linear_sold")); });
  EXPECT_EQ(e.path(), "solid.executable");
  EXPECT_NE(std::string(e.what()).find("did you mean 'blast_test_linear_solid'?"), std::string::npos)
      << e.what();
}

TEST(SceneSchema, RefusesAModelThatDeclaresAGenericKey) {
  Description d;
  ObjectSchema keys("a model that claims the coupler's key");
  keys.integer("order", 3, Range::any(), "its own order");
  d.emplace("greedy", ModelDescription{"greedy", {"f"}, 0, keys});
  const InProcessDescriber describer({{"greedy_exe", d}});
  const ConfigError e = error_of([&] {
    (void)resolve_scene(with("/gas", {{"executable", "greedy_exe"}}), "", describer);
  });
  EXPECT_EQ(e.path(), "gas.executable");
  EXPECT_EQ(std::string(e.what()),
            "gas.executable: model 'greedy' of 'greedy_exe' declares the key 'order', which every "
            "participant section reserves (model, executable, arguments, describe, writes, order, "
            "checkpoint, threads); "
            "rename it in that program's description");
}

TEST(SceneSchema, RunsAGasOnlyScene) {
  json scene = with("/gas", linear_gas());
  scene.erase("solid");
  EXPECT_FALSE(resolve(scene, "").contains("solid"));
}

TEST(SceneSchema, ResolvingAResolvedSceneChangesNothing) {
  json scene = with("/gas", undescribed_gas());
  scene["porous"] = {{"executable", "gas_solver"}, {"writes", {"pressure_2"}}};
  scene["solid"]["fault"] = {{"exit_at", 1e-4}};
  const json once = resolve(scene, "");
  EXPECT_EQ(resolve(once, ""), once);
}

// --- the errors the users will meet most ------------------------------------------------------

TEST(SceneSchema, SuggestsTheKeyMeantByATypo) {
  EXPECT_EQ(scene_error(with("/scnee", json::object())),
            "unknown key 'scnee'; did you mean 'scene'?");
  EXPECT_EQ(scene_error(with("/coupling/windw", 1e-6)),
            "unknown key 'coupling.windw'; did you mean 'coupling.window'?");
  EXPECT_EQ(scene_error(with("/scene/output/evry", 1e-6)),
            "unknown key 'scene.output.evry'; did you mean 'scene.output.every'?");
  EXPECT_EQ(scene_error(with("/solid/time_stpe", 1e-7)),
            "unknown key 'solid.time_stpe'; did you mean 'solid.time_step'?");
  EXPECT_EQ(scene_error(with("/solid/fault/hang", 1.0)),
            "unknown key 'solid.fault.hang'; did you mean 'solid.fault.hang_at'?");
  EXPECT_EQ(scene_error(with("/gas", {{"executable", "gas_solver"}, {"permeabilty_max", 1e-8}})),
            "unknown key 'gas.permeabilty_max'; did you mean 'gas.permeability_max'?");
  EXPECT_EQ(scene_error(with("/solid/executabel", "x")),
            "unknown key 'solid.executabel'; did you mean 'solid.executable'?");
}

TEST(SceneSchema, RejectsAWrongType) {
  EXPECT_EQ(scene_error(with("/grid/cell_size", "0.1")),
            R"(grid.cell_size: expected a number (m), got "0.1" (a string))");
  EXPECT_EQ(scene_error(with("/grid/cells/1", "x")),
            R"(grid.cells[1]: expected an integer, got "x" (a string))");
  EXPECT_EQ(scene_error(with("/scene/name", 7)), "scene.name: expected a string, got 7 (a number)");
  EXPECT_EQ(scene_error(with("/solid/fault/protocol_version", "2")),
            R"(solid.fault.protocol_version: expected an integer, got "2" (a string))");
}

TEST(SceneSchema, RejectsAValueOutOfRange) {
  EXPECT_EQ(scene_error(with("/coupling/window", -1e-6)),
            "coupling.window must be in (0, inf) s, got -1e-06");
  EXPECT_EQ(scene_error(with("/scene/end_time", 0)), "scene.end_time must be in (0, inf) s, got 0");
  EXPECT_EQ(scene_error(with("/scene/start_time", -1)),
            "scene.start_time must be in [0, inf) s, got -1");
  EXPECT_EQ(scene_error(with("/grid/cells/0", 0)), "grid.cells[0] must be in [1, 100000], got 0");
  EXPECT_EQ(scene_error(with("/solid/node_spread", 11)),
            "solid.node_spread must be in [0, 10], got 11");
  EXPECT_EQ(scene_error(with("/solid/fault/protocol_version", 1000001)),
            "solid.fault.protocol_version must be in [0, 1000000], got 1000001");
}

TEST(SceneSchema, RejectsAFractionalCellCount) {
  EXPECT_EQ(scene_error(with("/grid/cells/1", 1.5)),
            "grid.cells[1] must be a whole number, got 1.5");
}

TEST(SceneSchema, RejectsAGridVectorOfTheWrongLength) {
  EXPECT_EQ(scene_error(with("/grid/cells", {10, 10, 10})),
            "grid.cells must have 2 elements, got 3: [10,10,10]");
  EXPECT_EQ(scene_error(with("/grid/origin", {0.0})),
            "grid.origin must have 2 elements, got 1: [0.0]");
}

TEST(SceneSchema, RejectsAMissingRequiredKey) {
  EXPECT_EQ(
      scene_error(without("/coupling/window")),
      "missing required key 'coupling.window' (a number, s): length of a coupling time window");
  EXPECT_EQ(scene_error(without("/grid/cells")),
            "missing required key 'grid.cells' (an array of 2 integers): cells in x and y: "
            "(nx+1)(ny+1) nodes");
  EXPECT_EQ(scene_error(without("/grid")),
            "missing required key 'grid' (an object): the interface grid (G-mesh) of square cells "
            "on which solid and gas exchange fields");
}

TEST(SceneSchema, RejectsAnUnknownScheme) {
  EXPECT_EQ(scene_error(with("/coupling/scheme", "serial")),
            "coupling.scheme: 'serial' is not one of: serial-explicit, parallel-explicit, "
            "implicit; did you mean 'serial-explicit'?");
  EXPECT_EQ(scene_error(with("/coupling/implicit/accelerator", "aitkin")),
            "coupling.implicit.accelerator: 'aitkin' is not one of: constant, aitken, iqn-ils; did "
            "you mean 'aitken'?");
}

TEST(SceneSchema, RejectsAnUnknownModel) {
  EXPECT_EQ(scene_error(with("/solid/model", "linear-od")),
            "solid.model: 'linear-od' is not one of: linear-ode; did you mean 'linear-ode'?");
  EXPECT_EQ(scene_error(with("/gas", {{"executable", "multi_gas"}, {"model", "porous-flo"}})),
            "gas.model: 'porous-flo' is not one of: linear-ode, porous-flow; did you mean "
            "'porous-flow'?");
  EXPECT_EQ(
      scene_error(with("/gas", {{"executable", "multi_gas"}})),
      "missing required key 'gas.model' (a string, one of: linear-ode, porous-flow): "
      "selects the kind of 'gas'; each kind has its own keys");
}

// --- checks across keys -------------------------------------------------------------------------

TEST(SceneChecks, RequireTheEndAfterTheStart) {
  const ConfigError e = error_of([] { (void)resolve(with("/scene/start_time", 2e-3), ""); });
  EXPECT_EQ(e.path(), "scene.end_time");
  EXPECT_STREQ(e.what(),
               "scene.end_time (0.001 s) must be greater than scene.start_time (0.002 s)");
  EXPECT_EQ(scene_error(with("/scene/start_time", 1e-3)),
            "scene.end_time (0.001 s) must be greater than scene.start_time (0.001 s)");
}

TEST(SceneChecks, RequireTheWindowToFitInTheSimulatedTime) {
  json scene = with("/coupling/window", 1e-3);
  EXPECT_NO_THROW((void)resolve(scene, ""));
  scene["scene"]["start_time"] = 0.5e-3;
  const ConfigError e = error_of([&] { (void)resolve(scene, ""); });
  EXPECT_EQ(e.path(), "coupling.window");
  EXPECT_STREQ(e.what(),
               "coupling.window (0.001 s) must not exceed the simulated time scene.end_time - "
               "scene.start_time (0.001 s - 0.0005 s = 0.0005 s)");
}

TEST(SceneChecks, RequireASolidOrAGas) {
  const ConfigError e = error_of([] { (void)resolve(without("/solid"), ""); });
  EXPECT_EQ(e.path(), "");
  EXPECT_STREQ(e.what(), "the scene has neither a 'solid' nor a 'gas' section, nor any other "
                         "participant section: nothing to run");
}

TEST(SceneChecks, LimitTheNumberOfGridNodes) {
  // 1e8 nodes pass the node limit; whether they fit is the memory check's (test_scene_limits).
  const json largest = with("/grid/cells", {9999, 9999});
  if (grid_memory_estimate(largest) <= available_memory())
    EXPECT_NO_THROW((void)resolve(largest, ""));
  else
    EXPECT_EQ(error_of([&] { (void)resolve(largest, ""); }).path(), "grid.cells");
  EXPECT_EQ(scene_error(with("/grid/cells", {10000, 9999})),
            "grid.cells [10000, 9999] gives 100010000 grid nodes, (nx+1)(ny+1); at most "
            "100000000 are allowed: use fewer, larger cells");
}

TEST(SceneChecks, NameTheOriginOfTheScene) {
  const ConfigError e = error_of([] { (void)resolve(without("/solid"), "configs/x.json"); });
  EXPECT_EQ(e.path(), "");
  EXPECT_STREQ(
      e.what(),
      "configs/x.json: the scene has neither a 'solid' nor a 'gas' section, nor any other "
      "participant section: nothing to run");
}

// --- documentation -------------------------------------------------------------------------------

/// Every key path of a resolved scene, spelt as document() spells it: the keys of a `solid`
/// or `gas` alternative as `solid(model=linear-ode).rate`.
void collect_paths(const json& object, const std::string& prefix, std::vector<std::string>& paths) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    paths.push_back(path);
    if (!it->is_object() || it.key() == "options") continue;  // options: free-form
    if (prefix.empty() && (it.key() == "solid" || it.key() == "gas")) {
      json keys = *it;
      const std::string model = keys.at("model");
      keys.erase("model");
      paths.push_back(path + ".model");
      collect_paths(keys, path + "(model=" + model + ")", paths);
    } else {
      collect_paths(*it, path, paths);
    }
  }
}

TEST(SceneSchema, DocumentsEveryKeyPath) {
  std::ostringstream out;
  std::vector<DescribedSection> sections;
  for (const auto& [section, exe] : {std::pair{"solid", "blast_test_linear_solid"},
                                     std::pair{"gas", "blast_test_linear_gas"}})
    sections.push_back({section, exe, test::bundled().describe(section, exe, {})});
  document_scene(out, sections);
  const std::string doc = out.str();
  std::vector<std::string> paths;
  collect_paths(resolve(with("/gas", linear_gas()), ""), "", paths);
  EXPECT_GT(paths.size(), 40u);
  for (const std::string& path : paths) {
    EXPECT_NE(doc.find("| " + path + " |"), std::string::npos) << path << " is not documented";
  }
  for (const char* key : {"executable", "arguments", "describe", "writes", "order", "options"})
    EXPECT_NE(doc.find(std::string("| <participant>(describe=false).") + key + " |"),
              std::string::npos)
        << key;
  EXPECT_NE(doc.find("| coupling.window | number | required | s | (0, inf) | length of a coupling "
                     "time window |\n"),
            std::string::npos)
      << doc;
}

}  // namespace
}  // namespace blast::config
