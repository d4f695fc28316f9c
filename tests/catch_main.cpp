// The one Catch2 main shared by every test executable. The tests run in the floating-point
// environment of a run (sph/float_environment.hpp), so that they check what a run computes.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "sph/float_environment.hpp"

int main(int argc, char** argv) {
  sphimpact::sph::flush_subnormals_to_zero();
  return Catch::Session().run(argc, argv);
}
