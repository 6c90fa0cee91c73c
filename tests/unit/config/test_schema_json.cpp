// Schema documents (ObjectSchema::to_json / from_json) and `--describe` documents: the real
// schemas survive a round trip; hostile documents give ConfigError naming the origin and the
// path inside the document.
#include "common/config/describe.hpp"
#include "common/config/scene.hpp"

#include "tests/unit/config/config_error.hpp"
#include "tests/unit/config/describers.hpp"

#include <gtest/gtest.h>

#include <string>

namespace blast::config {
namespace {

using nlohmann::json;
using test::error_of;

std::string document_error(const json& doc) {
  return error_of([&] { (void)ObjectSchema::from_json(doc, "origin.json"); }).what();
}

/// A document with one key `k`.
json one_key(const json& key) { return {{"doc", "d"}, {"keys", json::array({key})}}; }

TEST(SchemaDocument, RoundTripOfTheRealSchemasIsTheIdentity) {
  for (const ObjectSchema& schema :
       {gas::porous_flow_schema(), solid::fdem_schema(), core_schema(),
        blast::testing::linear_ode_description("gas").at("linear-ode").keys}) {
    const json once = schema.to_json();
    const json twice = ObjectSchema::from_json(once, "round trip").to_json();
    EXPECT_EQ(twice, once);
    EXPECT_EQ(json::parse(once.dump()), once);  // and through text
  }
  const json gas = gas::porous_flow_schema().to_json();
  EXPECT_GT(gas.dump().size(), 5000u) << "the whole schema, not a stub";
}

TEST(SchemaDocument, TheSchemaReadBackResolvesLikeTheOriginal) {
  const ObjectSchema original = solid::fdem_schema();
  const ObjectSchema copy = ObjectSchema::from_json(original.to_json(), "copy");
  const json section = {{"geometry", {{"type", "quarter_ring"}}},
                        {"fracture", {{"model", "rankine"}}},
                        {"contact", {{"walls", {{{"point", {0, 0}}, {"normal", {0, 1}}}}}}}};
  EXPECT_EQ(copy.resolve(section, "solid"), original.resolve(section, "solid"));
  EXPECT_EQ(test::resolve_error(copy, {{"damping", -1}}),
            test::resolve_error(original, {{"damping", -1}}));
}

TEST(SchemaDocument, WritesTheFormatOthersWriteByHand) {
  ObjectSchema s("top");
  s.number("p", 1.5, "Pa", Range::positive(), "a pressure")
      .vector("v", Required{}, 2, "m", Range::closed(0, 1), "a point", true);
  EXPECT_EQ(s.to_json(), json::parse(R"({"doc": "top", "keys": [
    {"key": "p", "kind": "number", "doc": "a pressure", "default": 1.5, "unit": "Pa",
     "range": {"min": 0.0, "max": null, "min_exclusive": true, "max_exclusive": false}},
    {"key": "v", "kind": "vector", "doc": "a point", "length": 2, "unit": "m",
     "range": {"min": 0.0, "max": 1.0, "min_exclusive": false, "max_exclusive": false},
     "integers": true}]})"));
}

TEST(SchemaDocument, RefusesWrongKinds) {
  EXPECT_EQ(document_error(json::array()),
            "origin.json: the document: expected an object {\"doc\": ..., \"keys\": [...]}, got [] "
            "(an array)");
  EXPECT_EQ(document_error({{"doc", "d"}, {"keys", 3}}),
            "origin.json: keys: expected an array of keys, got 3 (a number)");
  EXPECT_EQ(document_error(one_key({{"key", "a"}, {"kind", "float"}, {"doc", ""}})),
            "origin.json: keys[0].kind: 'float' is not a kind (number, integer, string, boolean, "
            "vector, object, variant, array, free_object)");
  EXPECT_EQ(document_error(one_key({{"key", "a"}, {"kind", "number"}, {"doc", ""}, {"defualt", 1}})),
            "origin.json: keys[0].defualt: unknown member 'defualt'; did you mean 'default'?");
  EXPECT_EQ(document_error(one_key({{"key", "a"}, {"kind", "number"}, {"doc", ""}, {"default", "1"}})),
            R"(origin.json: keys[0].default: fails its own checks: a: expected a number, got "1" (a string))");
  EXPECT_EQ(document_error(one_key({{"key", "a"}, {"kind", "number"}, {"doc", ""},
                                    {"range", {{"min", "0"}}}})),
            R"(origin.json: keys[0].range.min: expected a number or null, got "0" (a string))");
  EXPECT_EQ(document_error(one_key({{"key", "a"}, {"kind", "integer"}, {"doc", ""},
                                    {"range", {{"min", 2}, {"max", 1}}}})),
            "origin.json: keys[0].range: min 2 above max 1");
  EXPECT_EQ(document_error(one_key({{"key", "a.b"}, {"kind", "boolean"}, {"doc", ""}})),
            "origin.json: keys[0].key: 'a.b' is not a key name ([A-Za-z0-9_-], 1 to 64 characters)");
  EXPECT_EQ(document_error(one_key({{"key", "o"}, {"kind", "object"}, {"doc", ""},
                                    {"presence", "maybe"}, {"schema", {{"keys", json::array()}}}})),
            "origin.json: keys[0].presence: 'maybe' is not one of: required, defaulted, optional");
  EXPECT_EQ(document_error(one_key({{"key", "o"}, {"kind", "object"}, {"doc", ""},
                                    {"presence", "required"}})),
            "origin.json: keys[0]: missing member 'schema'");
  const json twice = {{"key", "a"}, {"kind", "boolean"}, {"doc", ""}};
  EXPECT_EQ(document_error({{"doc", "d"}, {"keys", {twice, twice}}}),
            "origin.json: keys[1].key: key 'a' declared twice");
}

TEST(SchemaDocument, RefusesABadVariant) {
  json alternative = {{"keys", json::array({{{"key", "type"}, {"kind", "boolean"}, {"doc", ""}}})}};
  json variant = {{"key", "v"}, {"kind", "variant"}, {"doc", ""}, {"discriminator", "type"},
                  {"presence", "required"}, {"alternatives", {{"a", alternative}}}};
  EXPECT_EQ(document_error(one_key(variant)),
            "origin.json: keys[0].alternatives.a: declares the discriminator 'type' itself");
  variant["alternatives"] = {{"a", {{"keys", json::array()}}}};
  variant["default_choice"] = "b";
  EXPECT_EQ(document_error(one_key(variant)),
            "origin.json: keys[0].default_choice: 'b' is not one of the alternatives");
  variant["alternatives"] = json::object();
  EXPECT_EQ(document_error(one_key(variant)),
            "origin.json: keys[0].alternatives: expected a non-empty object, got {} (an object)");
}

TEST(SchemaDocument, RefusesDeepNestingAndAbsurdSizes) {
  json doc = {{"keys", json::array()}};
  for (int i = 0; i < 40; ++i)
    doc = one_key({{"key", "o"}, {"kind", "object"}, {"doc", ""}, {"presence", "required"},
                   {"schema", doc}});
  EXPECT_NE(document_error(doc).find("nested deeper than 32 levels"), std::string::npos);
  EXPECT_EQ(document_error(one_key({{"key", "v"}, {"kind", "vector"}, {"doc", ""},
                                    {"length", 1e12}})),
            "origin.json: keys[0].length: expected a whole number >= 0, got 1000000000000 (a number)");
  EXPECT_EQ(document_error(one_key({{"key", "v"}, {"kind", "vector"}, {"doc", ""},
                                    {"length", 1000000000000}})),
            "origin.json: keys[0].length: 1000000000000 is absurdly large; at most 1000000 is "
            "allowed");
  json many = {{"keys", json::array()}};
  for (int i = 0; i < 1001; ++i)
    many["keys"].push_back({{"key", "k" + std::to_string(i)}, {"kind", "boolean"}, {"doc", ""}});
  EXPECT_EQ(document_error(many), "origin.json: keys: 1001 keys; at most 1000 are allowed");
  EXPECT_EQ(document_error(one_key({{"key", "s"}, {"kind", "string"}, {"doc", std::string(100001, 'x')}})),
            "origin.json: keys[0].doc: a string of 100001 characters; at most 100000 are allowed");
}

TEST(DescribeDocument, RoundTripOfTheBundledDescriptions) {
  for (const char* exe : {"gas_solver", "solid_solver", "blast_test_linear_solid", "multi_gas"}) {
    const json once = description_to_json(test::bundled().describe("p", exe, {}));
    EXPECT_EQ(description_to_json(description_from_json(once, exe)), once) << exe;
    EXPECT_EQ(once.at("blastsim_describe"), 1);
  }
  const json gas = description_to_json(test::bundled().describe("p", "gas_solver", {}));
  EXPECT_EQ(gas.at("models").at("porous-flow").at("writes"), json::parse(R"(["pressure"])"));
  EXPECT_EQ(gas.at("models").at("porous-flow").at("order"), 0);
}

TEST(DescribeDocument, RefusesAMalformedDescription) {
  const auto error = [](const std::string& text) {
    return std::string(error_of([&] { (void)parse_description(text, "x --describe"); }).what());
  };
  EXPECT_EQ(error(R"({"blastsim_describe": 2, "models": {}})"),
            "x --describe: blastsim_describe: format 2 is not the one this coupler reads (1)");
  EXPECT_EQ(error(R"({"blastsim_describe": 1, "models": {}})"),
            "x --describe: models: expected an object of 1 to 64 models, got {} (an object)");
  EXPECT_EQ(error(R"({"blastsim_describe": 1, "models": {"m": {"doc": "", "writes": "p",
                "order": 0, "keys": {"keys": []}}}})"),
            R"(x --describe: models.m.writes: expected an array of at most 8 field names, got "p" (a string))");
  EXPECT_EQ(error(R"({"blastsim_describe": 1, "models": {"m": {"doc": "", "writes": [],
                "order": 0.5, "keys": {"keys": []}}}})"),
            "x --describe: models.m.order: expected an integer in [-1e6, 1e6], got 0.5 (a number)");
  EXPECT_EQ(error(R"({"blastsim_describe": 1, "models": {"m": {"doc": "", "writes": [],
                "order": 0, "keys": {"keys": [{"key": "a"}]}}}})"),
            "x --describe, models.m.keys: keys[0]: missing member 'kind'");
  EXPECT_EQ(error("hello").substr(0, 47), "x --describe: the output is not a JSON document");
  EXPECT_NE(error(std::string(100, '[') + std::string(100, ']')).find("not a JSON document"),
            std::string::npos);
}

}  // namespace
}  // namespace blast::config
