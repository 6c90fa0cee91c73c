// The tracer participant on its own: its exact step keeps the budget to round-off, and it
// describes its keys with the defaults of its Params.
#include "common/config/scene.hpp"
#include "tests/coupling/participants/tracer/schema.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blast::testing::tracer {
namespace {

TEST(TracerParticipant, TheExactStepMatchesTheSolutionAndKeepsTheBudget) {
  const double s = 1.0, r = 100.0, h = 1e-6;
  double z = 0.0, decayed = 0.0, t = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 0.02 s = 2 relaxation times
    const Step st = step(z, s, r, k % 3 == 0 ? h : 2.5 * h);
    z = st.z;
    decayed += st.decayed;
    t += k % 3 == 0 ? h : 2.5 * h;
  }
  EXPECT_NEAR(z, s / r * (1.0 - std::exp(-r * t)), 1e-14);
  EXPECT_NEAR(s * t, z + decayed, 1e-12 * s * t);  // 20000 sums of round-off
  const Step big = step(0.5, 2.0, 1e4, 1.0);  // r h = 1e4: straight to s/r
  EXPECT_DOUBLE_EQ(big.z, 2e-4);
  EXPECT_NEAR(big.decayed, 2.0 + 0.5 - 2e-4, 1e-12);
  EXPECT_EQ(step(1.0, 3.0, 0.0, 0.5).z, 2.5);  // rate 0: z grows by s h
}

TEST(TracerParticipant, DescribesItsKeysWithItsOwnDefaults) {
  const config::Description d = description();
  ASSERT_EQ(d.count("tracer"), 1u);
  EXPECT_EQ(d.at("tracer").writes, std::vector<std::string>{"tracer"});
  const nlohmann::json keys = d.at("tracer").keys.resolve(nlohmann::json::object(), "tracer");
  EXPECT_EQ(keys, nlohmann::json::parse(
                      R"({"field": "tracer", "source": 1.0, "rate": 100.0, "time_step": 1e-6})"));
  const Params p = params_of(keys);
  EXPECT_EQ(p.field, Params{}.field);
  EXPECT_EQ(p.time_step, Params{}.time_step);
  const nlohmann::json doc = config::description_to_json(d);
  EXPECT_EQ(config::description_to_json(config::description_from_json(doc, "tracer")), doc);
}

}  // namespace
}  // namespace blast::testing::tracer
