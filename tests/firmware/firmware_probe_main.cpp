// Host runner of the firmware probe built with -fno-exceptions -fno-rtti: its result must
// be finite, repeatable and move with its inputs.
#include <cmath>
#include <cstdio>

extern "C" double concerto_firmware_probe(const double* q, double feature, double t);

int main() {
  const double q[14] = {0.1, -0.2, 0.3, -1.1, 0.5, 0.6, -0.7, 0.2, 0.4, -0.3, 1.2, 0.1, -0.5, 0.9};
  const double a = concerto_firmware_probe(q, 0.3, 1.5);
  const double b = concerto_firmware_probe(q, 0.3, 1.5);
  // Only the feature moves: the result must change, and evaluation must be repeatable.
  const double c = concerto_firmware_probe(q, 0.4, 1.5);
  if (!std::isfinite(a) || a == 0.0 || a != b || c == a) {
    std::printf("firmware probe failed: %.17g %.17g %.17g\n", a, b, c);
    return 1;
  }
  std::printf("firmware probe: %.17g\n", a);
  return 0;
}
