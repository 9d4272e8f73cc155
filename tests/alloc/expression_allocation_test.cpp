// Allocation-freedom of the expression and kinematics cycle: the counter's positive
// controls, zero allocations over many cycles of both robots, and Eigen's runtime malloc guard.

// Before every include: Eigen checks its own heap use only with EIGEN_RUNTIME_NO_MALLOC,
// and reports through eigen_assert, which NDEBUG (Release, RelWithDebInfo) would compile
// out. Asserts do not allocate, so the counted loop below measures what Release runs. This
// TU is the binary's only user of Eigen, so the changed definitions cannot clash with
// another TU's copies of the same inline functions.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC

#include <array>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include <malloc.h>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "concerto/expr.hpp"
#include "robots/kuka_iiwa14.hpp"
#include "robots/kuka_lwr4.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kBuiltWithAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kBuiltWithAsan = true;
#else
constexpr bool kBuiltWithAsan = false;
#endif
#else
constexpr bool kBuiltWithAsan = false;
#endif

// ---------------------------------------------------------------------------------------
// The counter counts.

// Called through volatile pointers, the C functions are opaque to the optimizer: it
// cannot pair a malloc with its free and drop both, as it may for a visible call.
void* (*volatile g_malloc)(std::size_t) = &std::malloc;
void* (*volatile g_calloc)(std::size_t, std::size_t) = &std::calloc;
void* (*volatile g_realloc)(void*, std::size_t) = &std::realloc;
void (*volatile g_free)(void*) = &std::free;
int (*volatile g_posix_memalign)(void**, std::size_t, std::size_t) = &posix_memalign;
void* (*volatile g_aligned_alloc)(std::size_t, std::size_t) = &std::aligned_alloc;
void* (*volatile g_memalign)(std::size_t, std::size_t) = &memalign;
void* (*volatile g_valloc)(std::size_t) = &valloc;
char* (*volatile g_strdup)(const char*) = &strdup;

// Over-aligned for operator new: alignof above __STDCPP_DEFAULT_NEW_ALIGNMENT__ (16) makes
// a new-expression call the std::align_val_t forms.
struct alignas(64) Wide {
  double lanes[8];
};
static_assert(alignof(Wide) > __STDCPP_DEFAULT_NEW_ALIGNMENT__);

struct EntryPointCase {
  const char* name;
  void (*allocate_and_free)();
  std::uint64_t allocations;  // exactly what the counter must see, no more (no double counting)
  std::uint64_t deallocations;
};

// new-expressions may be elided in pairs ([expr.new]/14); escape() publishes each pointer
// so the allocation is observable and must happen.
const EntryPointCase kEntryPoints[] = {
    {"new", [] { int* p = new int(7); escape(p); delete p; }, 1, 1},
    {"new_array", [] { int* p = new int[16]; escape(p); delete[] p; }, 1, 1},
    {"aligned_new", [] { Wide* p = new Wide; escape(p); delete p; }, 1, 1},
    {"aligned_new_array", [] { Wide* p = new Wide[3]; escape(p); delete[] p; }, 1, 1},
    {"nothrow_new", [] { int* p = new (std::nothrow) int(3); escape(p); delete p; }, 1, 1},
    {"nothrow_new_array", [] { int* p = new (std::nothrow) int[5]; escape(p); delete[] p; }, 1, 1},
    {"nothrow_aligned_new", [] { Wide* p = new (std::nothrow) Wide; escape(p); delete p; }, 1, 1},
    {"nothrow_aligned_new_array", [] { Wide* p = new (std::nothrow) Wide[2]; escape(p); delete[] p; }, 1, 1},
#if defined(__cpp_sized_deallocation)  // clang 14 declares the sized forms only with -fsized-deallocation
    {"operator_new_sized_delete",
     [] {
       void* p = ::operator new(48);
       escape(p);
       ::operator delete(p, 48);
     },
     1, 1},
    {"operator_new_array_sized_delete",
     [] {
       void* p = ::operator new[](48);
       escape(p);
       ::operator delete[](p, 48);
     },
     1, 1},
    {"operator_new_aligned_sized_delete",
     [] {
       void* p = ::operator new(128, std::align_val_t{64});
       escape(p);
       ::operator delete(p, 128, std::align_val_t{64});
     },
     1, 1},
    {"operator_new_array_aligned_sized_delete",
     [] {
       void* p = ::operator new[](128, std::align_val_t{64});
       escape(p);
       ::operator delete[](p, 128, std::align_val_t{64});
     },
     1, 1},
#endif
    {"operator_new_nothrow_delete",
     [] {
       void* p = ::operator new(24, std::nothrow);
       escape(p);
       ::operator delete(p, std::nothrow);
     },
     1, 1},
    {"operator_new_aligned_nothrow_delete",
     [] {
       void* p = ::operator new(24, std::align_val_t{32}, std::nothrow);
       escape(p);
       ::operator delete(p, std::align_val_t{32}, std::nothrow);
     },
     1, 1},
    {"operator_new_array_nothrow_delete",
     [] {
       void* p = ::operator new[](24, std::nothrow);
       escape(p);
       ::operator delete[](p, std::nothrow);
     },
     1, 1},
    {"operator_new_array_aligned_nothrow_delete",
     [] {
       void* p = ::operator new[](24, std::align_val_t{32}, std::nothrow);
       escape(p);
       ::operator delete[](p, std::align_val_t{32}, std::nothrow);
     },
     1, 1},
    {"malloc", [] { void* p = g_malloc(40); escape(p); g_free(p); }, 1, 1},
    {"calloc", [] { void* p = g_calloc(10, 8); escape(p); g_free(p); }, 1, 1},
    // realloc from null allocates; growing to a page moves the block: allocate + free.
    {"realloc",
     [] {
       void* p = g_realloc(nullptr, 16);
       escape(p);
       p = g_realloc(p, 1 << 16);
       escape(p);
       g_free(p);
     },
     2, 2},
    {"posix_memalign",
     [] {
       void* p = nullptr;
       if (g_posix_memalign(&p, 64, 100) != 0) std::abort();
       escape(p);
       g_free(p);
     },
     1, 1},
    {"aligned_alloc", [] { void* p = g_aligned_alloc(64, 128); escape(p); g_free(p); }, 1, 1},
    {"memalign", [] { void* p = g_memalign(32, 96); escape(p); g_free(p); }, 1, 1},
    {"valloc", [] { void* p = g_valloc(64); escape(p); g_free(p); }, 1, 1},
    // libc allocating on its own behalf goes through the same (interposed) malloc.
    {"strdup_inside_libc", [] { char* p = g_strdup("allocation-free, except for this"); escape(p); g_free(p); }, 1, 1},
    {"vector_push_back",
     [] {
       std::vector<double> v;
       v.push_back(1.0);
       escape(v.data());
     },
     1, 1},
    {"string_longer_than_sso",
     [] {
       std::string s(100, 'x');  // libstdc++ keeps 15 chars inline
       escape(s.data());
     },
     1, 1},
};

// Names the case in test output, instead of gtest's byte dump of the struct.
void PrintTo(const EntryPointCase& c, std::ostream* os) { *os << c.name; }

class EntryPointTest : public ::testing::TestWithParam<EntryPointCase> {};

TEST_P(EntryPointTest, CountsEveryAllocationAndDeallocationExactlyOnce) {
  const EntryPointCase& c = GetParam();
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    c.allocate_and_free();
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  EXPECT_EQ(allocations, c.allocations) << c.name << " with the " << to_string(counter_backend());
  EXPECT_EQ(deallocations, c.deallocations) << c.name << " with the " << to_string(counter_backend());
}

INSTANTIATE_TEST_SUITE_P(AllocationCounter, EntryPointTest, ::testing::ValuesIn(kEntryPoints),
                         // the parameter is not `info`: the macro has one of that name, and -Wshadow
                         [](const ::testing::TestParamInfo<EntryPointCase>& c) { return std::string(c.param.name); });

TEST(AllocationCounterTest, BackendMatchesTheBuild) {
  EXPECT_EQ(counter_backend(),
            kBuiltWithAsan ? CounterBackend::kSanitizerHooks : CounterBackend::kReplacedEntryPoints);
}

TEST(AllocationCounterTest, CountsRequestedBytes) {
  CountingScope scope;
  void* p = g_malloc(1000);
  escape(p);
  g_free(p);
  EXPECT_EQ(scope.bytes_requested(), 1000u);
}

TEST(AllocationCounterTest, IgnoresAllocationsWhileNoScopeIsArmed) {
  const AllocationCounts before = counted_totals();
  void* p = g_malloc(64);
  escape(p);
  g_free(p);
  int* q = new int(1);
  escape(q);
  delete q;
  const AllocationCounts after = counted_totals();
  EXPECT_EQ(after.allocations, before.allocations);
  EXPECT_EQ(after.deallocations, before.deallocations);
  EXPECT_EQ(after.bytes_requested, before.bytes_requested);
}

TEST(AllocationCounterTest, NestedScopesEachSeeTheirOwnWindow) {
  CountingScope outer;
  void* a = g_malloc(8);
  escape(a);
  {
    CountingScope inner;
    void* b = g_malloc(8);
    escape(b);
    g_free(b);
    EXPECT_EQ(inner.allocations(), 1u);
    EXPECT_EQ(inner.deallocations(), 1u);
  }
  g_free(a);  // the outer scope is still armed after the inner one closed
  EXPECT_EQ(outer.allocations(), 2u);
  EXPECT_EQ(outer.deallocations(), 2u);
}

// Counting is process-wide and the counters are atomic: two threads allocating at once
// while a scope is open lose no event.
TEST(AllocationCounterTest, CountsOtherThreadsWithoutLosingEvents) {
  constexpr int kPerThread = 5000;
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  std::atomic<int> done{0};
  std::atomic<bool> leave{false};
  auto work = [&] {
    ready.fetch_add(1);
    while (!go.load()) std::this_thread::yield();
    for (int i = 0; i < kPerThread; ++i) {
      void* p = g_malloc(16);
      escape(p);
      g_free(p);
    }
    done.fetch_add(1);
    // Thread exit frees glibc's per-thread cache: only once the scope has closed.
    while (!leave.load()) std::this_thread::yield();
  };
  // Started, and running, before the scope opens: creating a thread allocates, and so does
  // its start-up on the new thread (ASan's thread registration reads its attributes).
  std::thread first(work);
  std::thread second(work);
  while (ready.load() < 2) std::this_thread::yield();
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    go.store(true);
    while (done.load() < 2) std::this_thread::yield();
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  leave.store(true);
  first.join();
  second.join();
  EXPECT_EQ(allocations, 2u * kPerThread);
  EXPECT_EQ(deallocations, 2u * kPerThread);
}

TEST(AllocationCounterDeathTest, AbortOnCountedAllocationStopsAtTheAllocation) {
  EXPECT_EXIT(
      {
        set_abort_on_counted_allocation(true);
        CountingScope scope;
        escape(g_malloc(8));
      },
      ::testing::KilledBySignal(SIGABRT), "");
}

// ---------------------------------------------------------------------------------------
// The cycle: both robots' kinematics and a mixed expression over every kind of node.

using Iiwa = expr::JointGroup<0, 7>;
using Lwr = expr::JointGroup<1, 7>;
using Features = expr::FeatureGroup<2, 2>;
using Space = expr::VariableSpace<Iiwa, Lwr, Features>;
using Context = expr::EvalContext<Space>;

constexpr int kCycles = 10'000;

// Frames, points, rotations, scalar functions of features and time, input and parameter
// slots, composition and inverse: one tree, so one eval walks every node kind once.
auto mixed_expression() {
  using namespace concerto::expr;
  const auto iiwa_flange = flange<Iiwa>();
  const auto lwr_flange = flange<Lwr>();
  const auto chi0 = feature<Features>(0);
  const auto chi1 = feature<Features>(1);
  // 6: position and orientation error between the flanges, base coordinates.
  const auto pose_error = pose_difference(iiwa_flange, lwr_flange);
  // 3: a tool point fixed to iiwa link 4, in base coordinates.
  const auto tool_point = link_frame<Iiwa>(4) * Eigen::Vector3d(0.05, -0.02, 0.1);
  // 1: a scalar of features, a robot coordinate and time.
  const auto shaped = sin(chi0) * atan2(z_of(origin(lwr_flange)), 1.0 + time()) + tanh(chi1 - 0.5 * time());
  // 3: rotation error of the iiwa flange, turned by a feature, against LWR link 5.
  const auto rotation_error =
      orientation_difference(rotation(iiwa_flange) * rot_z(chi0), rotation(link_frame<Lwr>(5)));
  // 1: distance to a runtime parameter point along the LWR tool axis, scaled by an input.
  const auto slot_term =
      dot(origin(iiwa_flange) - parameter<Vector3, 0>(), unit_z(lwr_flange)) * input<Scalar, 0>();
  // 1: the LWR flange seen from the iiwa flange.
  const auto relative = norm(origin(inverse(iiwa_flange) * lwr_flange)) / (2.0 + cos(chi1));
  return stack(stack(pose_error, tool_point), stack(stack(shaped, rotation_error), stack(slot_term, relative)));
}

// A deliberately broken node: allocates on the heap in every eval, the way a careless
// std::vector scratch buffer would. It shows the harness below would catch one.
struct HeapTouchingScalar {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = expr::Scalar;
  using Cols = expr::NoColumns;

  template <class Ctx>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Ctx&) const {
    std::vector<double> scratch(4, 0.25);
    escape(scratch.data());
    return {scratch[0], {}};
  }
};

// The same mistake made with an Eigen dynamic-size vector, which Eigen's guard sees.
struct EigenHeapScalar {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = expr::Scalar;
  using Cols = expr::NoColumns;
  int size = 4;

  template <class Ctx>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Ctx&) const {
    const Eigen::VectorXd scratch = Eigen::VectorXd::Constant(size, 0.25);
    return {scratch.sum(), {}};
  }
};

// Forbids Eigen's heap for its lifetime (EIGEN_RUNTIME_NO_MALLOC): any dynamic Eigen
// allocation then fails eigen_assert and aborts.
class EigenHeapForbidden {
 public:
  EigenHeapForbidden() noexcept { Eigen::internal::set_is_malloc_allowed(false); }
  ~EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(true); }
  EigenHeapForbidden(const EigenHeapForbidden&) = delete;
  EigenHeapForbidden& operator=(const EigenHeapForbidden&) = delete;
};

// kCycles control cycles as the controller will run them: new joint positions of both
// robots (their kinematics recomputed), features, time and an input; one eval; the
// Jacobian written into QP rows. Everything that reaches the result goes into the
// checksum, so the optimizer cannot drop any of the work.
template <class E>
double run_cycles(Context& ctx, const expr::ColumnLayout<Space>& layout, const E& expression, int cycles) {
  constexpr int kRows = expr::KindOf<E>::kRows;
  Eigen::Matrix<double, 7, 1> q;
  Eigen::Matrix<double, 7, 1> q2;
  std::array<double, 2> chi{};
  Eigen::Matrix<double, kRows, Space::kSize> qp_rows;
  double checksum = 0.0;
  for (int k = 0; k < cycles; ++k) {
    const double t = 1e-3 * k;  // s, a 1 kHz cycle
    for (int i = 0; i < 7; ++i) {
      // Within the joint limits; the LWR stays near the iiwa so the relative rotations
      // stay well below a half turn, where log and its Jacobian are singular.
      q[i] = 0.6 * std::sin(0.9 * i + 2.0 * t * (1.0 + 0.1 * i));
      q2[i] = q[i] + 0.2 * std::cos(0.7 * i + 1.5 * t);
    }
    chi = {0.3 + 0.2 * std::sin(t), 0.5 * std::cos(3.0 * t)};
    ctx.set_values<Iiwa>(q);
    ctx.set_values<Lwr>(q2);
    ctx.set_values<Features>(chi);
    ctx.set_time(t);
    ctx.inputs()[0] = 1.0 + 0.25 * std::sin(5.0 * t);
    const auto r = expression.eval(ctx);
    qp_rows.setZero();
    layout.add_jacobian(r, qp_rows);
    checksum += r.value.sum() + 1e-3 * r.jacobian.sum() + qp_rows.sum() + r.template jacobian_of<Iiwa>().sum() +
                r.time_derivative().sum();
  }
  return checksum;
}

class ExpressionAllocationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Configuration, outside any counting scope: the design lets it allocate (it does not).
    ASSERT_EQ(ctx_.set_chain<Iiwa>(robots::kKukaIiwa14), ChainStatus::kOk);
    ASSERT_EQ(ctx_.set_chain<Lwr>(robots::kKukaLwr4), ChainStatus::kOk);
    ctx_.parameters()[0] = 0.4;  // m, a point in base coordinates
    ctx_.parameters()[1] = -0.1;
    ctx_.parameters()[2] = 0.6;
    layout_.place<Iiwa>(0);
    layout_.place<Lwr>(7);
    layout_.place<Features>(14);
  }

  Context ctx_;
  expr::ColumnLayout<Space> layout_;
};

constexpr const char* kHowToFindIt =
    "; to see where, run this test under gdb with CONCERTO_ALLOCATION_ABORT=1 and read the backtrace";

TEST_F(ExpressionAllocationTest, TenThousandCyclesOfBothRobotsAllocateNothing) {
  const auto expression = mixed_expression();
  double checksum = 0.0;
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    checksum = run_cycles(ctx_, layout_, expression, kCycles);
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  EXPECT_EQ(allocations, 0u) << "heap allocations in " << kCycles << " cycles" << kHowToFindIt;
  EXPECT_EQ(deallocations, 0u) << "heap frees in " << kCycles << " cycles" << kHowToFindIt;
  EXPECT_TRUE(std::isfinite(checksum)) << checksum;
  EXPECT_NE(checksum, 0.0);
}

TEST_F(ExpressionAllocationTest, TenThousandCyclesRunUnderEigensMallocGuard) {
  const auto expression = mixed_expression();
  double checksum = 0.0;
  std::uint64_t allocations = 0;
  {
    CountingScope scope;
    EigenHeapForbidden guard;  // a dynamic Eigen allocation in here aborts the binary
    checksum = run_cycles(ctx_, layout_, expression, kCycles);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u) << kHowToFindIt;
  EXPECT_TRUE(std::isfinite(checksum)) << checksum;
  EXPECT_NE(checksum, 0.0);
}

// The harness can fail: the same cycles with one allocating node added count one
// allocation and one free per cycle, exactly.
TEST_F(ExpressionAllocationTest, HarnessCountsAnAllocatingNodeOncePerCycle) {
  const auto expression = expr::stack(mixed_expression(), HeapTouchingScalar{});
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    const double checksum = run_cycles(ctx_, layout_, expression, kCycles);
    escape(&checksum);
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  EXPECT_EQ(allocations, static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(deallocations, static_cast<std::uint64_t>(kCycles));
}

// Without the guard, the Eigen-allocating node runs and the counter sees it: the twin of
// the death test below, so that one dies because of the guard and not of the node itself.
TEST_F(ExpressionAllocationTest, EigenHeapNodeRunsAndCountsWithoutTheGuard) {
  const auto expression = expr::stack(mixed_expression(), EigenHeapScalar{});
  std::uint64_t allocations = 0;
  double checksum = 0.0;
  {
    CountingScope scope;
    checksum = run_cycles(ctx_, layout_, expression, 10);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 10u);
  EXPECT_TRUE(std::isfinite(checksum));
}

using ExpressionAllocationDeathTest = ExpressionAllocationTest;

TEST_F(ExpressionAllocationDeathTest, EigensMallocGuardFiresOnADynamicMatrixInTheCycle) {
  const auto expression = expr::stack(mixed_expression(), EigenHeapScalar{});
  EXPECT_DEATH(
      {
        EigenHeapForbidden guard;
        const double checksum = run_cycles(ctx_, layout_, expression, 10);
        escape(&checksum);
      },
      "heap allocation is forbidden");
}

TEST(EigenMallocGuardDeathTest, FiresOnAPlainDynamicMatrix) {
  volatile int n = 8;  // run-time size: a MatrixXd of it must take Eigen's heap path
  EXPECT_DEATH(
      {
        EigenHeapForbidden guard;
        Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
        escape(m.data());
      },
      "heap allocation is forbidden");
}

}  // namespace
}  // namespace concerto::test
