// Checks that JsonWriter's integer fast path for fixed-point numbers prints
// exactly what std::to_chars(fixed) printed before (the display protocol's
// bytes must not change): random values, values on and next to .5 ties at
// every precision 0..9, and special cases. Prints the count of differences;
// exit status 1 if any.
//   usage: json_number_check [millions of values, default 30]
#include "text/json_number.hpp"
#include "text/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
using namespace mwd::text;
static std::string ref(double v, int d) {
  if (!std::isfinite(v)) return "null";
  char tmp[kJsonNumberMax];
  auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::fixed, d);
  if (r.ec != std::errc{}) return "{\"x\":null}";
  return "{\"x\":" + std::string(drop_sign_of_rounded_zero({tmp, static_cast<std::size_t>(r.ptr - tmp)})) + "}";
}
static std::string got(double v, int d) {
  char b[512];
  JsonWriter w(b, sizeof b);
  w.begin().field("x", v, d).end();
  return std::string(b, w.size());
}
int main(int argc, char** argv) {
  const long count = (argc > 1 ? std::atol(argv[1]) : 30) * 1000000L;
  std::mt19937_64 g(1);
  long bad = 0, n = 0;
  std::uniform_real_distribution<double> u(-1, 1);
  for (long i = 0; i < count; ++i) {
    int d = int(g() % 10);
    double v;
    switch (i % 5) {
      case 0: v = u(g) * 400; break;
      case 1: v = u(g) * std::pow(10.0, double(g() % 14)); break;
      case 2: {
        double k = std::round(u(g) * 1e6);
        v = (k + 0.5) / std::pow(10.0, d);
        break;
      }
      case 3: {
        double k = std::round(u(g) * 1e7);
        v = k / std::pow(10.0, d + 1) + (g() % 2 ? 5e-17 : -5e-17);
        break;
      }
      default:
        v = std::nextafter((std::round(u(g) * 1e5) + 0.5) / std::pow(10.0, d), (g() % 2) ? 1e300 : -1e300);
        break;
    }
    ++n;
    if (ref(v, d) != got(v, d)) {
      if (bad++ < 10) std::printf("%.17g d=%d ref=%s got=%s\n", v, d, ref(v, d).c_str(), got(v, d).c_str());
    }
  }
  // specials
  for (double v : {0.0, -0.0, -0.00001, 0.00005, -0.00005, 1e12, -1e15, 1e300, 0.5, 1.5, 2.5, -2.5, 0.125, 0.375})
    for (int d = 0; d < 10; ++d) {
      ++n;
      if (ref(v, d) != got(v, d)) {
        ++bad;
        std::printf("%.17g d=%d ref=%s got=%s\n", v, d, ref(v, d).c_str(), got(v, d).c_str());
      }
    }
  std::printf("%ld checked, %ld differ\n", n, bad);
  return bad == 0 ? 0 : 1;
}
