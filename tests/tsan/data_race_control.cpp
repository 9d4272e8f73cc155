// The ThreadSanitizer build's positive control: two threads increment one plain int with
// nothing ordering them, a data race TSan must report (tests/tsan/CMakeLists.txt checks the
// report), so a TSan step that instruments or reports nothing cannot pass.
#include <cstdio>
#include <thread>

namespace {

// Shared by both threads without a lock or an atomic: the race. volatile keeps the
// compiler from folding the loop into one store, so each thread really writes it.
volatile int g_unsynchronized_total = 0;

// noinline: the function's name stands in TSan's report, which the test matches.
[[gnu::noinline]] void unsynchronized_increment(int times) {
  for (int i = 0; i < times; ++i) g_unsynchronized_total = g_unsynchronized_total + 1;
}

}  // namespace

int main() {
  // Thread creation orders each thread after main, but nothing orders the two threads'
  // writes against each other, however they are scheduled: TSan reports this on any run.
  std::thread first(unsynchronized_increment, 1000);
  std::thread second(unsynchronized_increment, 1000);
  first.join();
  second.join();
  std::printf("total %d (at most 2000; the race may lose increments)\n", g_unsynchronized_total);
  return 0;
}
