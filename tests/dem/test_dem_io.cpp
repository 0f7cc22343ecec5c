#include <doctest/doctest.h>
TEST_SUITE("dem_io") {
  TEST_CASE("placeholder") { CHECK(true); }
}
