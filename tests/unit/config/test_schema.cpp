// ObjectSchema on a small schema that uses every kind of declaration.
#include "common/config/schema.hpp"

#include "tests/unit/config/config_error.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace blast::config {
namespace {

using nlohmann::json;
using test::error_of;
using test::resolve_error;

ObjectSchema probe_schema() {
  ObjectSchema probe("a point where the pressure is recorded");
  probe.vector("position", Required{}, 2, "m", Range::any(), "where")
      .string("label", "", {}, "name in the output");
  return probe;
}

std::map<std::string, ObjectSchema> eos_models() {
  ObjectSchema ideal("ideal gas");
  ideal.number("gamma", 1.4, "1", Range{1.0, 3.0, true, false}, "ratio of specific heats");
  ObjectSchema cook("Cook's equation of state");
  cook.number("gas_constant", Required{}, "J/(kg K)", Range::positive(), "specific gas constant");
  return {{"ideal", ideal}, {"cook", cook}};
}

ObjectSchema gas_schema() {
  ObjectSchema gas("the gas");
  gas.number("permeability_max", 3e-8, "m^2/(Pa s)", Range::positive(), "largest permeability")
      .integer("steps", 10, Range::closed(1, 100), "sub-steps")
      .string("boundary", "open", {"open", "closed"}, "outer boundary")
      .string("note", Required{}, {}, "free text")
      .boolean("verbose", false, "print more")
      .vector("centre", json::array({0.0, 0.0}), 2, "m", Range::any(), "centre of the charge")
      .vector("weights", json::array(), 0, "1", Range::closed(0, 1), "any number of weights")
      .variant("eos", "type", eos_models(), Presence::Defaulted, "ideal", "equation of state")
      .array("probes", probe_schema(), 0, "pressure probes")
      .free_object("options", "passed through");
  return gas;
}

ObjectSchema root_schema() {
  ObjectSchema output("output");
  output.number("every", 0.0, "s", Range::non_negative(), "interval");
  ObjectSchema root("root");
  root.object("gas", gas_schema(), Presence::Required)
      .object("output", output, Presence::Defaulted)
      .variant("solid", "model", {{"rigid", ObjectSchema("rigid body")}}, Presence::Optional, "",
               "the solid")
      .array("sensors", probe_schema(), 1, "at least one sensor");
  return root;
}

/// The smallest valid input: every required key and nothing else.
json minimal() {
  return {{"gas", {{"note", "hi"}}}, {"sensors", {{{"position", {1, 2}}}}}};
}

/// minimal() with `value` set at the JSON pointer `pointer`.
json with(const std::string& pointer, const json& value) {
  json input = minimal();
  input[json::json_pointer(pointer)] = value;
  return input;
}

// --- defaults ---------------------------------------------------------------------------------

TEST(ObjectSchema, FillsEveryDefault) {
  const json out = root_schema().resolve(minimal());
  const json& gas = out.at("gas");
  EXPECT_DOUBLE_EQ(gas.at("permeability_max").get<double>(), 3e-8);
  EXPECT_EQ(gas.at("steps"), 10);
  EXPECT_EQ(gas.at("boundary"), "open");
  EXPECT_EQ(gas.at("verbose"), false);
  EXPECT_EQ(gas.at("centre"), json::array({0.0, 0.0}));
  EXPECT_EQ(gas.at("weights"), json::array());
  EXPECT_EQ(gas.at("eos"), json({{"type", "ideal"}, {"gamma", 1.4}}));
  EXPECT_EQ(gas.at("probes"), json::array());
  EXPECT_EQ(gas.at("options"), json::object());
  EXPECT_EQ(out.at("output"), json({{"every", 0.0}}));
  EXPECT_EQ(out.at("sensors")[0].at("label"), "");
}

TEST(ObjectSchema, LeavesAnAbsentOptionalObjectAbsent) {
  const json out = root_schema().resolve(minimal());
  EXPECT_FALSE(out.contains("solid"));
  EXPECT_EQ(root_schema().resolve(with("/solid", {{"model", "rigid"}})).at("solid"),
            json({{"model", "rigid"}}));
}

TEST(ObjectSchema, ResolvesAnAbsentDefaultedObjectFromItsOwnDefaults) {
  ObjectSchema inner("inner");
  inner.number("x", Required{}, "m", Range::any(), "needed");
  ObjectSchema root;
  root.object("inner", inner, Presence::Defaulted);
  EXPECT_EQ(resolve_error(root, json::object()),
            "missing required key 'inner.x' (a number, m): needed");
}

TEST(ObjectSchema, KeepsGivenValuesAndPassesAFreeObjectThrough) {
  const json options = {{"anything", {1, "two", nullptr}}};
  json input = with("/gas/options", options);
  input["gas"]["steps"] = 4.0;  // a whole number written as a float is an integer
  input["gas"]["eos"] = {{"type", "cook"}, {"gas_constant", 360}};
  const json out = root_schema().resolve(input);
  EXPECT_EQ(out.at("gas").at("options"), options);
  EXPECT_TRUE(out.at("gas").at("steps").is_number_integer());
  EXPECT_EQ(out.at("gas").at("eos"), json({{"type", "cook"}, {"gas_constant", 360.0}}));
}

TEST(ObjectSchema, ResolvingTwiceChangesNothing) {
  const json once = root_schema().resolve(with("/gas/probes", {{{"position", {0, 1}}}}));
  EXPECT_EQ(root_schema().resolve(once), once);
}

// --- unknown keys -----------------------------------------------------------------------------

TEST(ObjectSchema, RejectsAnUnknownKeyWithASuggestion) {
  EXPECT_EQ(resolve_error(root_schema(), with("/outptu", json::object())),
            "unknown key 'outptu'; did you mean 'output'?");
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/permeabilty_max", 1)),
            "unknown key 'gas.permeabilty_max'; did you mean 'gas.permeability_max'?");
  EXPECT_EQ(resolve_error(root_schema(), with("/sensors/0/lable", "a")),
            "unknown key 'sensors[0].lable'; did you mean 'sensors[0].label'?");
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/eos/gama", 1.3)),
            "unknown key 'gas.eos.gama'; did you mean 'gas.eos.gamma'?");
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/eos/tpye", "ideal")),
            "unknown key 'gas.eos.tpye'; did you mean 'gas.eos.type'?");
}

TEST(ObjectSchema, ListsTheAllowedKeysWhenNoneIsClose) {
  EXPECT_EQ(resolve_error(root_schema(), with("/output/colour", 1)),
            "unknown key 'output.colour'; allowed keys: every");
  EXPECT_EQ(resolve_error(root_schema(), with("/solid", {{"model", "rigid"}, {"mass", 1}})),
            "unknown key 'solid.mass'; allowed keys: model");
}

TEST(ObjectSchema, NamesThePathOfTheErrorAndTheUnknownKey) {
  const ConfigError e = error_of([] { (void)root_schema().resolve(with("/gas/eos/gama", 1)); });
  EXPECT_EQ(e.path(), "gas.eos.gama");
}

// --- types ------------------------------------------------------------------------------------

TEST(ObjectSchema, RejectsAWrongTypeForEveryKind) {
  const ObjectSchema schema = root_schema();
  EXPECT_EQ(resolve_error(schema, with("/gas/permeability_max", "abc")),
            R"(gas.permeability_max: expected a number (m^2/(Pa s)), got "abc" (a string))");
  EXPECT_EQ(resolve_error(schema, with("/gas/steps", true)),
            "gas.steps: expected an integer, got true (a boolean)");
  EXPECT_EQ(resolve_error(schema, with("/gas/note", 3)),
            "gas.note: expected a string, got 3 (a number)");
  EXPECT_EQ(resolve_error(schema, with("/gas/boundary", nullptr)),
            "gas.boundary: expected a string (one of: open, closed), got null (null)");
  EXPECT_EQ(resolve_error(schema, with("/gas/verbose", 1)),
            "gas.verbose: expected a boolean, got 1 (a number)");
  EXPECT_EQ(resolve_error(schema, with("/gas/centre", 0.5)),
            "gas.centre: expected an array of 2 numbers (m), got 0.5 (a number)");
  EXPECT_EQ(resolve_error(schema, with("/gas/weights", "none")),
            R"(gas.weights: expected an array of numbers, got "none" (a string))");
  EXPECT_EQ(resolve_error(schema, with("/gas", json::array({1, 2}))),
            "gas: expected an object, got [1,2] (an array)");
  EXPECT_EQ(resolve_error(schema, with("/gas/eos", "ideal")),
            R"(gas.eos: expected an object, got "ideal" (a string))");
  EXPECT_EQ(resolve_error(schema, with("/gas/probes", json::object())),
            "gas.probes: expected an array of objects, got {} (an object)");
  EXPECT_EQ(resolve_error(schema, with("/sensors/0", 7)),
            "sensors[0]: expected an object, got 7 (a number)");
  EXPECT_EQ(resolve_error(schema, with("/gas/options", json::array())),
            "gas.options: expected an object, got [] (an array)");
  EXPECT_EQ(resolve_error(schema, json::array()),
            "top level: expected an object, got [] (an array)");
}

TEST(ObjectSchema, ShortensALongValueInAMessage) {
  const std::string message =
      resolve_error(root_schema(), with("/gas/note", std::vector<int>(100, 1)));
  EXPECT_EQ(message.rfind("gas.note: expected a string, got [1,1,1,", 0), 0u) << message;
  EXPECT_TRUE(message.ends_with("... (an array)")) << message;
  EXPECT_LT(message.size(), 120u) << message;
}

TEST(ObjectSchema, RejectsAWrongTypeForAVectorElement) {
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/centre", {1, "x"})),
            R"(gas.centre[1]: expected a number (m), got "x" (a string))");
}

TEST(ObjectSchema, RejectsANonStringDiscriminator) {
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/eos", {{"type", 1}})),
            "gas.eos.type: expected a string (one of: cook, ideal), got 1 (a number)");
}

// --- ranges, whole numbers, lengths --------------------------------------------------------------

TEST(ObjectSchema, RejectsANumberOutOfRange) {
  const ObjectSchema schema = root_schema();
  EXPECT_EQ(resolve_error(schema, with("/gas/permeability_max", 0)),
            "gas.permeability_max must be in (0, inf) m^2/(Pa s), got 0");
  EXPECT_EQ(resolve_error(schema, with("/output/every", -1e-6)),
            "output.every must be in [0, inf) s, got -1e-06");
  EXPECT_EQ(resolve_error(schema, with("/gas/steps", 101)),
            "gas.steps must be in [1, 100], got 101");
  EXPECT_EQ(resolve_error(schema, with("/gas/eos/gamma", 1.0)),
            "gas.eos.gamma must be in (1, 3], got 1");
  EXPECT_EQ(resolve_error(schema, with("/gas/weights", {0.5, 1.5})),
            "gas.weights[1] must be in [0, 1], got 1.5");
}

TEST(ObjectSchema, AcceptsTheClosedBoundsOfARange) {
  EXPECT_NO_THROW((void)root_schema().resolve(with("/gas/steps", 100)));
  EXPECT_NO_THROW((void)root_schema().resolve(with("/gas/eos/gamma", 3.0)));
  EXPECT_NO_THROW((void)root_schema().resolve(with("/output/every", 0.0)));
}

TEST(ObjectSchema, RejectsAFractionForAnInteger) {
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/steps", 1.5)),
            "gas.steps must be a whole number, got 1.5");
}

TEST(ObjectSchema, RejectsNonFiniteNumbers) {
  EXPECT_EQ(
      resolve_error(root_schema(), with("/output/every", std::numeric_limits<double>::infinity())),
      "output.every must be a finite number, got inf");
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/centre", {0.0, std::nan("")})),
            "gas.centre[1] must be a finite number, got nan");
}

TEST(ObjectSchema, RejectsAVectorOfTheWrongLength) {
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/centre", {1, 2, 3})),
            "gas.centre must have 2 elements, got 3: [1,2,3]");
}

TEST(ObjectSchema, RejectsTooFewArrayElements) {
  EXPECT_EQ(resolve_error(root_schema(), with("/sensors", json::array())),
            "sensors must have at least 1 element, got 0");
  json input = minimal();
  input.erase("sensors");
  EXPECT_EQ(resolve_error(root_schema(), input), "sensors must have at least 1 element, got 0");
}

// --- missing keys and choices
// ---------------------------------------------------------------------

TEST(ObjectSchema, RejectsAMissingRequiredKey) {
  EXPECT_EQ(resolve_error(root_schema(), json::object()),
            "missing required key 'gas' (an object): the gas");
  EXPECT_EQ(resolve_error(root_schema(), with("/gas", json::object())),
            "missing required key 'gas.note' (a string): free text");
  EXPECT_EQ(resolve_error(root_schema(), with("/sensors/0", json::object())),
            "missing required key 'sensors[0].position' (an array of 2 numbers, m): where");
  EXPECT_EQ(
      resolve_error(root_schema(), with("/gas/eos", {{"type", "cook"}})),
      "missing required key 'gas.eos.gas_constant' (a number, J/(kg K)): specific gas constant");
}

TEST(ObjectSchema, RejectsAStringThatIsNotAChoice) {
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/boundary", "Closed")),
            "gas.boundary: 'Closed' is not one of: open, closed; did you mean 'closed'?");
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/boundary", "periodic")),
            "gas.boundary: 'periodic' is not one of: open, closed");
}

TEST(ObjectSchema, RejectsAnUnknownVariantChoice) {
  EXPECT_EQ(resolve_error(root_schema(), with("/gas/eos", {{"type", "cok"}})),
            "gas.eos.type: 'cok' is not one of: cook, ideal; did you mean 'cook'?");
}

TEST(ObjectSchema, RequiresTheDiscriminatorOfAVariantWithoutDefault) {
  const ConfigError e =
      error_of([] { (void)root_schema().resolve(with("/solid", json::object())); });
  EXPECT_EQ(e.path(), "solid.model");
  EXPECT_STREQ(e.what(),
               "missing required key 'solid.model' (a string, one of: rigid): selects the kind of "
               "'solid'; each kind has its own keys");
}

// --- declarations that are bugs of ours
// -------------------------------------------------------------

TEST(ObjectSchemaDeathTest, AssertsOnAKeyDeclaredTwice) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEBUG_DEATH(
      {
        ObjectSchema schema;
        schema.number("dt", 1.0, "s", Range::any(), "a").number("dt", 2.0, "s", Range::any(), "b");
      },
      "declared twice");
}

TEST(ObjectSchemaDeathTest, AssertsOnADefaultOutsideItsOwnRange) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEBUG_DEATH(
      {
        ObjectSchema schema;
        schema.number("dt", -1.0, "s", Range::positive(), "a");
      },
      "default");
}

// --- documentation
// ----------------------------------------------------------------------------------

TEST(ObjectSchema, DocumentsEveryKeyAsATableRow) {
  std::ostringstream out;
  root_schema().document(out);
  const std::string doc = out.str();
  EXPECT_NE(doc.find("| gas.permeability_max | number | 3e-08 | m^2/(Pa s) | (0, inf) | largest "
                     "permeability |\n"),
            std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| gas.steps | integer | 10 |  | [1, 100] | sub-steps |\n"), std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| gas.boundary | string | \"open\" |  | open, closed | outer boundary |\n"),
            std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| gas.centre | number[2] | [0, 0] | m | any | centre of the charge |\n"),
            std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| gas.eos.type | string | \"ideal\" |  | cook, ideal |"), std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| gas.eos(type=cook).gas_constant | number | required | J/(kg K) |"),
            std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| sensors[].position | number[2] | required | m |"), std::string::npos)
      << doc;
  EXPECT_NE(doc.find("| solid.model | string | required |  | rigid |"), std::string::npos) << doc;
  EXPECT_EQ(doc.find("(type=cook).type"), std::string::npos)
      << "the discriminator is documented once";
}

TEST(ObjectSchema, EscapesPipesInDocumentation) {
  ObjectSchema schema;
  schema.number("p", 0.0, "", Range::any(), "|p| is a norm");
  std::ostringstream out;
  schema.document(out);
  EXPECT_EQ(out.str(), "| p | number | 0 |  | any | \\|p\\| is a norm |\n");
}

// --- Range
// --------------------------------------------------------------------------------------------

TEST(Range, DescribesItsBounds) {
  EXPECT_EQ(Range::positive().describe(), "(0, inf)");
  EXPECT_EQ(Range::non_negative().describe(), "[0, inf)");
  EXPECT_EQ(Range::closed(-1, 0.5).describe(), "[-1, 0.5]");
  EXPECT_EQ(Range::any().describe(), "(-inf, inf)");
  EXPECT_EQ((Range{0, 1, false, true}).describe(), "[0, 1)");
}

TEST(Range, ContainsItsClosedBoundsOnly) {
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_TRUE(Range::positive().contains(1e-300));
  EXPECT_TRUE(Range::non_negative().contains(0.0));
  EXPECT_TRUE(Range::closed(0, 1).contains(1.0));
  EXPECT_FALSE((Range{0, 1, false, true}).contains(1.0));
  EXPECT_FALSE(Range::any().contains(std::nan("")));
}

}  // namespace
}  // namespace blast::config
