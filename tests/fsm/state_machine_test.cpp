// The compile-time state machine on minimal feature-variable skills, one QP per cycle:
// sequencing on Done, After, InState and Fault with entry actions; a master-slave and a
// peers coupling active exactly while both of their states are; row identities that change
// only with their region's state; the capacity the machine reports.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "concerto/fsm/machine.hpp"
#include "concerto/fsm/master_slave_coupling.hpp"
#include "concerto/fsm/peers_coupling.hpp"
#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/task/task_row_writer.hpp"
#include "skill/feature_skills.hpp"

namespace concerto::test {
namespace {

using ChiA = expr::FeatureGroup<1, 1>;
using ChiB = expr::FeatureGroup<2, 1>;
using Space = expr::VariableSpace<ChiA, ChiB>;
using Context = expr::EvalContext<Space, 8, 8>;
using Layout = expr::ColumnLayout<Space>;
using Problem = qp::HierarchicalProblem<2, 0, 16>;
using Solver = qp::HierarchicalSolver<2, 0, 16, 2>;
using Writer = task::TaskRowWriter<Problem, Layout>;
constexpr double kDt = 0.001;

struct Io {
  int entries_into_second = 0;  // counted by an entry action
};

// Entry action: the ramp restarts its feature variable at 0 (chi of the new motion).
template <class G>
struct RestartAtZero {
  template <class Skill, class Ctx, class IoT>
  static void on_entry(Skill&, Ctx& ctx, IoT&) noexcept {
    ctx.template set_values<G>(Eigen::Matrix<double, 1, 1>::Zero().eval());
  }
};
struct CountSecond {
  template <class Skill, class Ctx>
  static void on_entry(Skill&, Ctx& ctx, Io& io) noexcept {
    ++io.entries_into_second;
    ctx.template set_values<ChiA>(Eigen::Matrix<double, 1, 1>::Zero().eval());
  }
};

struct First { static constexpr const char* kName = "first"; };
struct Pause { static constexpr const char* kName = "pause"; };
struct Second { static constexpr const char* kName = "second"; };
struct Waiting { static constexpr const char* kName = "waiting"; };
struct Follow { static constexpr const char* kName = "follow"; };
struct Safe { static constexpr const char* kName = "safe"; };

using RampA = FeatureRamp<ChiA>;
using RampB = FeatureRamp<ChiB>;
using HoldA = FeatureHold<ChiA>;
using HoldB = FeatureHold<ChiB>;

// Region 0: first (ramp at 0.5/s) -> Done -> pause (hold) -> 100 ms -> second (ramp) -> Done -> safe.
using RegionA = fsm::Region<First,
                            fsm::StateList<fsm::State<First, RampA, RestartAtZero<ChiA>>, fsm::State<Pause, HoldA>,
                                           fsm::State<Second, RampA, CountSecond>, fsm::State<Safe, HoldA>>,
                            fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, Safe>,
                                                 fsm::Transition<First, fsm::Done, Pause>,
                                                 fsm::Transition<Pause, fsm::After<100>, Second>,
                                                 fsm::Transition<Second, fsm::Done, Safe>>>;
// Region 1: waiting (hold) until region 0 is in second, then follow (ramp at 2/s alone).
using RegionB = fsm::Region<Waiting,
                            fsm::StateList<fsm::State<Waiting, HoldB>, fsm::State<Follow, RampB, RestartAtZero<ChiB>>,
                                           fsm::State<Safe, HoldB>>,
                            fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, Safe>,
                                                 fsm::Transition<Waiting, fsm::InState<0, Second>, Follow>,
                                                 fsm::Transition<Follow, fsm::Done, Safe>>>;
using Slaved = fsm::MasterSlaveCoupling<0, Second, 1, Follow>;
using Coupled = fsm::Machine<fsm::Regions<RegionA, RegionB>, fsm::Couplings<Slaved>>;
using Uncoupled = fsm::Machine<fsm::Regions<RegionA, RegionB>>;
using Peered = fsm::Machine<fsm::Regions<RegionA, RegionB>, fsm::Couplings<fsm::PeersCoupling<0, Second, 1, Follow>>>;

static_assert(RegionA::kMaxRows == 1 && RegionA::kStates == 4);
static_assert(Coupled::kRows == 1 + 1 + 1, "each region's largest state plus the coupling's row");
static_assert(Peered::kRows == 1 + 1 + 2);
static_assert(Coupled::state_exists<0, Second> && !Coupled::state_exists<1, Second> && !Coupled::state_exists<2, First>);
static_assert(RegionA::index_of<Pause> == 1 && RegionA::index_of<Follow> == -1);

template <class M>
struct Harness {
  Context ctx;
  Layout layout;
  M machine;
  Io io;
  std::unique_ptr<Problem> problem = std::make_unique<Problem>();
  std::unique_ptr<Solver> solver = std::make_unique<Solver>();
  double t = 0.0;
  std::uint32_t faults = 0;
  std::vector<std::pair<double, std::string>> changes;  // (time, "region:state"), test only
  std::vector<std::string> events;                      // the event of each change

  Harness() {
    layout.place<ChiA>(0);
    layout.place<ChiB>(1);
    machine.template region<0>().template skill<First>().rate = 0.5;
    machine.template region<0>().template skill<Second>().rate = 0.25;
    machine.template region<1>().template skill<Follow>().rate = 2.0;
    machine.start(ctx, io);
  }
  // One cycle; false on a failure (reported by the caller's assertions).
  bool cycle() {
    if (!problem->resize(2, 0, M::kRows)) return false;
    problem->hard.lb.setConstant(-10.0);
    problem->hard.ub.setConstant(10.0);
    Writer writer(*problem, layout);
    if (!machine.write_rows(ctx, writer, [](const char*, int, int) {})) return false;
    if (solver->solve(*problem, qp::QpSettings{}) != qp::QpStatus::kOptimal) return false;
    Eigen::Matrix<double, 1, 1> a, b;
    a << ctx.template values<ChiA>()[0] + solver->x()[0] * kDt;
    b << ctx.template values<ChiB>()[0] + solver->x()[1] * kDt;
    ctx.template set_values<ChiA>(a);
    ctx.template set_values<ChiB>(b);
    t += kDt;
    ctx.set_time(t);
    machine.step(ctx, kDt);
    const std::uint64_t changed = machine.dispatch(ctx, io, faults);
    for (int r = 0; r < 2; ++r)
      if (changed & (1u << r)) {
        changes.emplace_back(t, std::to_string(r) + ":" + machine.active_name(r));
        events.emplace_back(machine.fired_event(r));
      }
    return true;
  }
};

TEST(StateMachine, SequencesOnDoneAfterAndAnotherRegionsState) {
  Harness<Uncoupled> run;
  EXPECT_STREQ(run.machine.active_name(0), "first");
  EXPECT_STREQ(run.machine.active_name(1), "waiting");
  for (int k = 0; k < 3000; ++k) ASSERT_TRUE(run.cycle()) << k;
  // first: 1 / 0.5 = 2 s; pause 100 ms; then region 1 follows in the same cycle's dispatch
  // (region 1 is dispatched after region 0 and sees it in second).
  ASSERT_GE(run.changes.size(), 4u);
  EXPECT_EQ(run.changes[0].second, "0:pause");
  EXPECT_NEAR(run.changes[0].first, 2.0, 1.5 * kDt);
  EXPECT_EQ(run.changes[1].second, "0:second");
  EXPECT_NEAR(run.changes[1].first - run.changes[0].first, 0.1, 1.5 * kDt);
  EXPECT_EQ(run.changes[2].second, "1:follow");
  EXPECT_DOUBLE_EQ(run.changes[2].first, run.changes[1].first);
  // follow: 1 / 2 = 0.5 s alone (uncoupled).
  EXPECT_EQ(run.changes[3].second, "1:safe");
  EXPECT_NEAR(run.changes[3].first - run.changes[2].first, 0.5, 1.5 * kDt);
  EXPECT_EQ(run.io.entries_into_second, 1);
  ASSERT_EQ(run.events.size(), run.changes.size());
  EXPECT_EQ(run.events[0], "done");
  EXPECT_EQ(run.events[1], "after");
  EXPECT_EQ(run.events[2], "in state");
  EXPECT_EQ(run.events[3], "done");
  EXPECT_EQ(run.machine.region<0>().entries(), 3u);  // first, pause, second
}

// Region 1 starts when region 0's first ramp is 60 % done.
using RegionEarly = fsm::Region<Waiting,
                                fsm::StateList<fsm::State<Waiting, HoldB>, fsm::State<Follow, RampB, RestartAtZero<ChiB>>>,
                                fsm::TransitionTable<fsm::Transition<Waiting, fsm::Reached<0, First, 600>, Follow>>>;

TEST(StateMachine, ReachedFiresAtTheOtherRegionsProgress) {
  Harness<fsm::Machine<fsm::Regions<RegionA, RegionEarly>>> run;
  while (run.changes.empty()) ASSERT_TRUE(run.cycle());
  EXPECT_EQ(run.changes[0].second, "1:follow");
  EXPECT_NEAR(run.changes[0].first, 0.6 / 0.5, 1.5 * kDt);  // s = 0.5 t reaches 0.6
  EXPECT_TRUE(run.machine.region<0>().is_active<First>());
}

TEST(StateMachine, AFaultLeadsEveryRegionToItsSafeState) {
  Harness<Uncoupled> run;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(run.cycle());
  run.faults = 1;
  ASSERT_TRUE(run.cycle());
  EXPECT_STREQ(run.machine.active_name(0), "safe");
  EXPECT_STREQ(run.machine.active_name(1), "safe");
  EXPECT_STREQ(run.machine.fired_event(0), "fault");
  EXPECT_EQ(run.machine.region<0>().fired_row(), 0) << "the wildcard row, first in the table";
  const std::uint32_t entries = run.machine.region<0>().entries();
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(run.cycle());
  EXPECT_EQ(run.machine.region<0>().entries(), entries) << "a wildcard transition never re-enters its own target";
  // Held: the chis stop (the hold's row chidot = 0 is the only one on them).
  EXPECT_NEAR(run.solver->x()[0], 0.0, 1e-9);
  EXPECT_NEAR(run.solver->x()[1], 0.0, 1e-9);
}

TEST(StateMachine, MasterSlaveCouplingHoldsTheSlaveToTheMasterWhileBothAreActive) {
  Harness<Coupled> run;
  run.machine.coupling<0>().gain = 20.0;
  bool checked = false;
  for (int k = 0; k < 8000 && !checked; ++k) {
    ASSERT_TRUE(run.cycle());
    if (run.machine.region<1>().is_active<Follow>() && run.machine.region<1>().time_in_state() > 1.0) {
      EXPECT_TRUE(run.machine.coupling_active(0));
      // Alone the follower would be done after 0.5 s at 2/s; coupled it moves with the
      // master (0.25/s), both started at 0 in the same cycle.
      const double master = run.machine.region<0>().skill<Second>().progress();
      const double slave = run.machine.region<1>().skill<Follow>().progress();
      EXPECT_NEAR(master, 0.25 * (1.0 + kDt), 0.01);
      EXPECT_NEAR(slave, master, 0.01);
      EXPECT_NEAR(run.machine.region<1>().skill<Follow>().progress_rate(), 0.25, 0.01);
      checked = true;
    }
  }
  ASSERT_TRUE(checked);
}

TEST(StateMachine, PeersCouplingMeetsBetweenTheTwoRates) {
  Harness<Peered> run;
  run.machine.coupling<0>().gain = 50.0;
  bool checked = false;
  for (int k = 0; k < 8000 && !checked; ++k) {
    ASSERT_TRUE(run.cycle());
    if (run.machine.region<1>().is_active<Follow>() && run.machine.region<1>().time_in_state() > 0.2) {
      // Two equal-weight rows per peer: each moves at the mean of the nominal rates,
      // (0.25 + 2) / 2 = 1.125 / s, the gap at (2 - 0.25) / (2 K) = 0.0175.
      EXPECT_NEAR(run.machine.region<0>().skill<Second>().progress_rate(), 1.125, 0.01);
      EXPECT_NEAR(run.machine.region<1>().skill<Follow>().progress_rate(), 1.125, 0.01);
      EXPECT_NEAR(run.machine.region<1>().skill<Follow>().progress() - run.machine.region<0>().skill<Second>().progress(),
                  0.0175, 1e-3);
      checked = true;
    }
  }
  ASSERT_TRUE(checked);
}

TEST(StateMachine, RowIdentitiesChangeOnlyWithTheirRegionsState) {
  Harness<Uncoupled> run;
  ASSERT_TRUE(run.cycle());
  const std::uint32_t a0 = run.problem->row_id[0];  // region 0's progress row
  const std::uint32_t b0 = run.problem->row_id[1];  // region 1's hold row
  EXPECT_NE(a0, b0);
  while (run.machine.region<0>().is_active<First>()) ASSERT_TRUE(run.cycle());
  ASSERT_TRUE(run.cycle());  // the first cycle written in pause
  EXPECT_NE(run.problem->row_id[0], a0) << "region 0 changed state: its rows are new to the solver";
  EXPECT_EQ(run.problem->row_id[1], b0) << "region 1 did not: its rows keep their identity";
}

}  // namespace
}  // namespace concerto::test
