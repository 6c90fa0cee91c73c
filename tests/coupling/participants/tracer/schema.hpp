// The tracer participant's scene keys and what `blast_test_tracer --describe` prints.
#pragma once

#include "common/config/describe.hpp"
#include "tests/coupling/participants/tracer/tracer.hpp"

#include <nlohmann/json.hpp>

namespace blast::testing::tracer {

/// Model "tracer": writes its `field` ("tracer" by default), reads nothing, order 2.
config::Description description();

/// The parameters of a resolved scene section.
Params params_of(const nlohmann::json& section);

}  // namespace blast::testing::tracer
