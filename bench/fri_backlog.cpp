// concerto-fri-backlog: what a backlog of iiwa messages should get, measured. DualArmLink
// (clocked by the iiwa's packets) against the simulated Sunrise on loopback, each run with
// one backlog policy (IiwaBacklog: answer every due message in order, as KUKA's client
// does, or only the newest), interleaved, optionally beside busy threads that load the
// machine; per run the simulated controller's counts: replies on time (before the next
// message was due), late, missing (never). The controller's cycle is a busy wait of the
// measured median cycle time. board/README.md has the rule, the figures and the choice.
// Not RT: a measurement tool (threads, printf).
//   concerto-fri-backlog [--seconds S] [--runs R] [--load N] [--compute-us U]
//                        [--period-ms T] [--multiplier M]
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "fri/dual_arm_link.hpp"
#include "fri/sim/simulated_sunrise.hpp"

namespace {

using namespace concerto;

struct Options {
  double seconds = 5.0;   // of COMMANDING_ACTIVE per run
  int runs = 3;           // per policy
  int load = 0;           // busy threads beside the run
  int compute_us = 23;    // the controller's cycle (its median over FRI, board/README.md)
  unsigned period_ms = 1;
  unsigned multiplier = 1;
};

struct RunResult {
  std::uint32_t due = 0;  // messages due a reply
  std::uint32_t replies = 0;
  std::uint32_t on_time = 0;
  std::uint32_t late = 0;
  std::uint32_t missing = 0;
  std::uint32_t violations = 0;
  std::uint32_t observations = 0;
  std::uint64_t backlog_replies = 0;
  std::uint32_t skipped = 0;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void busy_wait_us(int us) {
  const std::int64_t end = now_ns() + static_cast<std::int64_t>(us) * 1000;
  while (now_ns() < end) {
  }
}

RunResult run_once(const Options& o, fri::IiwaBacklog policy) {
  fri::DualArmLinkConfig config;
  config.iiwa_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
  config.lwr_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
  config.iiwa.lower_limit.fill(-2.9);
  config.iiwa.upper_limit.fill(2.9);
  config.iiwa.max_torque.fill(100.0);
  config.clock = fri::CycleClock::kIiwaPackets;
  config.fallback_after_ns = 100'000'000;  // as the demo with simulated controllers: the cell waits for its clock
  config.timer_period_ns = static_cast<std::int64_t>(o.period_ms) * 1'000'000;
  config.iiwa_backlog = policy;
  auto link = std::make_unique<fri::DualArmLink>(config);
  if (link->open() != fri::DualArmLinkStatus::kOk) {
    std::fprintf(stderr, "concerto-fri-backlog: the link did not open\n");
    std::exit(2);
  }
  fri::SimulatedSunriseConfig sc;
  sc.client_port = link->iiwa_endpoint().bound_port();
  sc.send_period_ms = o.period_ms;
  sc.receive_multiplier = o.multiplier;
  const int active = static_cast<int>(o.seconds * 1000.0 / o.period_ms);
  sc.messages_per_state = {20, 20, 20, active, 20};
  sc.start_position = {0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0};
  auto sunrise = std::make_unique<fri::SimulatedSunrise>();
  if (sunrise->open(sc) != fri::UdpStatus::kOk) {
    std::fprintf(stderr, "concerto-fri-backlog: the simulated Sunrise did not open\n");
    std::exit(2);
  }
  link->set_iiwa_controller_port(sunrise->port());
  std::atomic<bool> done{false};
  fri::SimulatedSunriseReport report;
  std::thread controller([&] {
    report = sunrise->run();
    done.store(true, std::memory_order_release);
  });
  const JointCommand<fri::iiwa::kJoints> hold;  // kNone: the session holds the position
  const JointCommand<fri::lwr4::kJoints> lwr_hold;
  while (!done.load(std::memory_order_acquire)) {
    fri::CycleTick tick;
    if (link->wait_cycle(tick) != fri::DualArmLinkStatus::kOk) break;
    if (!tick.timer_driven) busy_wait_us(o.compute_us);
    link->send(hold, lwr_hold);
  }
  controller.join();
  RunResult r;
  const std::uint32_t non_idle = report.messages - 20;
  r.due = non_idle / o.multiplier;
  r.replies = report.replies;
  r.late = report.late_replies;
  r.on_time = report.replies - report.late_replies;
  r.missing = report.missing_replies;
  r.violations = report.violations();
  r.observations = report.observations();
  r.backlog_replies = link->counters().iiwa_backlog_replies;
  r.skipped = link->iiwa().skipped_replies();
  return r;
}

const char* name(fri::IiwaBacklog p) { return p == fri::IiwaBacklog::kAnswerEach ? "answer-each" : "answer-newest"; }

void print(const char* what, int run, const RunResult& r) {
  char label[16];
  if (run < 0) {
    std::snprintf(label, sizeof label, "all runs");
  } else {
    std::snprintf(label, sizeof label, "run %d", run);
  }
  std::printf("%-13s %s: %u due, %u replies: %u on time (%.3f %%), %u late, %u missing (%.3f %%); %llu answered in a "
              "backlog, %u skipped; %u violations, %u observations\n",
              what, label, r.due, r.replies, r.on_time, 100.0 * r.on_time / r.due, r.late, r.missing,
              100.0 * r.missing / r.due, static_cast<unsigned long long>(r.backlog_replies), r.skipped, r.violations,
              r.observations);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "usage: concerto-fri-backlog [--seconds S] [--runs R] [--load N] [--compute-us U] "
                           "[--period-ms T] [--multiplier M]\n");
      return 2;
    }
    const char* v = argv[++i];
    if (a == "--seconds") o.seconds = std::atof(v);
    else if (a == "--runs") o.runs = std::atoi(v);
    else if (a == "--load") o.load = std::atoi(v);
    else if (a == "--compute-us") o.compute_us = std::atoi(v);
    else if (a == "--period-ms") o.period_ms = static_cast<unsigned>(std::atoi(v));
    else if (a == "--multiplier") o.multiplier = static_cast<unsigned>(std::atoi(v));
    else {
      std::fprintf(stderr, "concerto-fri-backlog: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (o.seconds <= 0.0 || o.runs < 1 || o.load < 0 || o.compute_us < 0 || o.period_ms < 1 || o.multiplier < 1) {
    std::fprintf(stderr, "concerto-fri-backlog: an option is out of range\n");
    return 2;
  }
  std::printf("concerto-fri-backlog: %u ms period, receiveMultiplier %u, %.1f s of COMMANDING_ACTIVE per run, %d runs per "
              "policy interleaved, %d busy threads, %d us of compute per cycle, %u CPUs\n",
              o.period_ms, o.multiplier, o.seconds, o.runs, o.load, o.compute_us, std::thread::hardware_concurrency());
  std::atomic<bool> stop{false};
  std::vector<std::thread> load;
  for (int k = 0; k < o.load; ++k) {
    load.emplace_back([&stop] {
      volatile std::uint64_t x = 0;
      while (!stop.load(std::memory_order_relaxed)) x = x + 1;
    });
  }
  const fri::IiwaBacklog policies[] = {fri::IiwaBacklog::kAnswerEach, fri::IiwaBacklog::kAnswerNewest};
  RunResult total[2];
  for (int run = 0; run < o.runs; ++run) {
    for (int p = 0; p < 2; ++p) {
      const RunResult r = run_once(o, policies[p]);
      print(name(policies[p]), run, r);
      total[p].due += r.due;
      total[p].replies += r.replies;
      total[p].on_time += r.on_time;
      total[p].late += r.late;
      total[p].missing += r.missing;
      total[p].violations += r.violations;
      total[p].observations += r.observations;
      total[p].backlog_replies += r.backlog_replies;
      total[p].skipped += r.skipped;
    }
  }
  stop.store(true);
  for (std::thread& t : load) t.join();
  for (int p = 0; p < 2; ++p) print(name(policies[p]), -1, total[p]);
  return 0;
}
