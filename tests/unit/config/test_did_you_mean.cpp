#include "common/config/schema.hpp"

#include <gtest/gtest.h>

namespace blast::config {
namespace {

const std::vector<std::string> kKeys = {"permeability_max", "time_step", "rate", "window"};

TEST(DidYouMean, SuggestsAKeyWithOneTypo) {
  EXPECT_EQ(did_you_mean("permeabilty_max", kKeys), "permeability_max");  // deletion
  EXPECT_EQ(did_you_mean("windwo", kKeys), "window");                     // transposition
  EXPECT_EQ(did_you_mean("rete", kKeys), "rate");                         // substitution
}

TEST(DidYouMean, AllowsMoreEditsInLongerKeys) {
  // 15 characters: up to 5 edits.
  EXPECT_EQ(did_you_mean("perneabilty_mx", kKeys), "permeability_max");
  // 9 characters: up to 3 edits.
  EXPECT_EQ(did_you_mean("tabe_stap", {"time_step"}), "time_step");
  EXPECT_EQ(did_you_mean("tabe_stas", {"time_step"}), std::nullopt);
  // 3 characters: up to 2 edits.
  EXPECT_EQ(did_you_mean("wdw", {"window"}), std::nullopt);
}

TEST(DidYouMean, IgnoresCase) {
  EXPECT_EQ(did_you_mean("Time_Step", kKeys), "time_step");
  EXPECT_EQ(did_you_mean("WINDOW", kKeys), "window");
}

TEST(DidYouMean, SuggestsTheFullFormOfAShortenedChoice) {
  EXPECT_EQ(did_you_mean("serial", {"serial-explicit", "parallel-explicit"}), "serial-explicit");
  EXPECT_EQ(did_you_mean("parallel", {"serial-explicit", "parallel-explicit"}),
            "parallel-explicit");
}

TEST(DidYouMean, PrefersTheClosestCandidate) {
  EXPECT_EQ(did_you_mean("rates", {"ratio", "rate"}), "rate");
}

TEST(DidYouMean, SuggestsNothingWhenNothingIsClose) {
  EXPECT_EQ(did_you_mean("colour", kKeys), std::nullopt);
  EXPECT_EQ(did_you_mean("x", {"dt"}), std::nullopt);
  EXPECT_EQ(did_you_mean("abc", {}), std::nullopt);
}

}  // namespace
}  // namespace blast::config
