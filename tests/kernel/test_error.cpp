// The exception family: every kind regionmill throws on purpose is a regionmill::Error,
// and the kind says whose fault it is (the CLI maps it to an exit code by kind alone).
#include <catch2/catch.hpp>
#include <type_traits>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/knot_vector.h>
#include <regionmill/kernel/nurbs_error.h>
#include <regionmill/kernel/nurbs_surface.h>

using namespace regionmill;

TEST_CASE("Error family: the kinds derive from regionmill::Error", "[kernel][error]") {
  STATIC_REQUIRE(std::is_base_of_v<Error, ArgumentError>);
  STATIC_REQUIRE(std::is_base_of_v<Error, LimitError>);
  STATIC_REQUIRE(std::is_base_of_v<Error, EnvironmentError>);
  STATIC_REQUIRE(std::is_base_of_v<ArgumentError, NurbsError>);
  STATIC_REQUIRE(std::is_base_of_v<std::runtime_error, Error>);
  // The kinds are distinct: a limit is not bad data, bad data not a failed write.
  STATIC_REQUIRE(!std::is_base_of_v<ArgumentError, LimitError>);
  STATIC_REQUIRE(!std::is_base_of_v<LimitError, EnvironmentError>);
  STATIC_REQUIRE(!std::is_base_of_v<EnvironmentError, ArgumentError>);
}

TEST_CASE("Error family: invalid NURBS data throws a NurbsError caught as ArgumentError",
          "[kernel][error]") {
  // Decreasing knots.
  try {
    KnotVector(1, {0, 0, 1, 0.5, 1, 1});
    FAIL("a decreasing knot vector was accepted");
  } catch (const ArgumentError& e) {
    const auto* n = dynamic_cast<const NurbsError*>(&e);
    REQUIRE(n != nullptr);
    CHECK(n->rule() == NurbsRule::KnotOrder);
  }
  // A weight <= 0, caught as the family's base.
  const std::vector<Vec3> pts(4, Vec3(0, 0, 0));
  CHECK_THROWS_AS(NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, pts, {1, 1, 0, 1}), Error);
}
