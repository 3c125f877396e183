#include <doctest/doctest.h>

#include "tdgr/rng.hpp"

using namespace tdgr;

TEST_CASE("rng: fixed streams, uniform range, derived seeds differ by name") {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next_u64();
    CHECK(x == b.next_u64());
    CHECK(x != c.next_u64());
  }
  // Golden value: the stream must never change, or every stored seed would replay differently.
  Rng g(1);
  CHECK(g.next_u64() == 0xB3F2AF6D0FC710C5ull);
  Rng u(5);
  for (int i = 0; i < 10000; ++i) {
    const double v = u.uniform(-0.1, 0.1);
    CHECK(v >= -0.1);
    CHECK(v < 0.1);
  }
  CHECK(derive_seed(1, "push") != derive_seed(1, "hammer"));
  CHECK(derive_seed(1, "push") != derive_seed(2, "push"));
  CHECK(derive_seed(1, std::uint64_t{3}) != derive_seed(1, std::uint64_t{4}));
}
