// concerto-demo: the dual-arm compressor assembly of Pane et al. in simulation, at 1 kHz
// simulated time. Prints each state change and a summary, writes per-cycle CSV traces
// through a lock-free ring drained by a writer thread, and renders the paper's Fig. 7 and
// Fig. 8 with gnuplot. Not RT (a host tool): it allocates, prints and writes files; the
// cycle it runs does not.
#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>
#include <thread>

#include "apps/assembly_simulation.hpp"
#include "apps/can_arm_simulation.hpp"
#include "apps/fri_assembly.hpp"
#include "apps/qp_dump.hpp"
#include "concerto/control/spsc_ring.hpp"
#include "rt/realtime_setup.hpp"

namespace {

using concerto::board::AssemblyOptions;
using concerto::board::AssemblySimulation;
using concerto::board::AssemblySummary;
using concerto::board::TraceRecord;
namespace cell = concerto::board::cell;

constexpr const char* kUsage =
    "usage: concerto-demo [options]\n"
    "Runs the dual-arm compressor assembly (KUKA LBR iiwa14 and LWR4+) in simulation at 1 kHz\n"
    "and prints each state change and a summary.\n"
    "  --duration S      simulated seconds at most (default 120; the run ends when both arms finish)\n"
    "  --no-disturbance  no pushes on the iiwa during its pre-pick\n"
    "  --seed N          seed of the sensor noise (default 1)\n"
    "  --out DIR         where the traces and plots go (default out/demo)\n"
    "  --dump-qp N       write the QP levels of cycle N in the solver's text format into DIR\n"
    "  --port fri        the same assembly in real time over KUKA FRI: the iiwa behind a simulated\n"
    "                    Sunrise controller, the LWR4 behind a simulated KRC, both on loopback UDP;\n"
    "                    the cycle clocked by the iiwa's packets, the LWR4's latest sample age-checked\n"
    "    --clock iiwa|timer   what clocks the cycle (default iiwa: its packets; timer: a local 1 kHz timer)\n"
    "    --period-ms N        both controllers' send period (default 1)\n"
    "    --max-sample-age-ms N  a sample older than this at a cycle is a fault (default: 3 periods with\n"
    "                         real controllers; 100 with the simulated ones, which share this host's CPUs:\n"
    "                         a shared host stalls threads for tens of ms)\n"
    "    --rt-priority N      SCHED_FIFO priority of the control thread (default 80; 0: leave the scheduler)\n"
    "    --cpu N              pin the control thread to CPU N (default: not pinned)\n"
    "                         (memory locked, FIFO and pinning fall back with a warning where not permitted)\n"
    "    --iiwa-controller A  with --lwr-controller B: the real robot controllers at these IPv4\n"
    "    --lwr-controller B   addresses instead of the simulated ones (ports 30200 and 49938 bound on\n"
    "                         --bind ADDR, default 0.0.0.0; the grippers on both controllers' IO as\n"
    "                         board/README.md describes). Ctrl-C ends the loop.\n"
    "  --port can        instead: a 7-joint arm on CiA 402 drives over three simulated CAN buses\n"
    "                    (3 + 2 + 2 drives at 1 kHz) running a joint motion, then holding\n"
    "  --help            this text\n"
    "Files: trace.csv (one row per cycle), fig7_pre_pick.png, fig8_synchronization.png (when gnuplot is installed).\n";

struct Arguments {
  AssemblyOptions options;
  bool can = false;
  bool fri = false;
  concerto::fri::CycleClock clock = concerto::fri::CycleClock::kIiwaPackets;
  std::uint32_t period_ms = 1;
  std::uint32_t max_sample_age_ms = 0;  // 0: the default of the mode (see the usage)
  const char* iiwa_controller = nullptr;
  const char* lwr_controller = nullptr;
  const char* bind_address = "0.0.0.0";
  concerto::board::RealtimeRequest realtime;
  std::filesystem::path out = "out/demo";
  long dump_qp = -1;
};

bool parse_number(std::string_view text, double& value) {
  char* end = nullptr;
  const std::string s(text);
  value = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}
template <class T>
bool parse_integer(std::string_view text, T& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc{} && ptr == text.data() + text.size();
}

// 0: run, 1: help printed, 2: bad usage.
int parse(int argc, char** argv, Arguments& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 1;
    } else if (arg == "--no-disturbance") {
      a.options.disturbance = false;
    } else if (arg == "--duration" && has_value) {
      if (!parse_number(argv[++i], a.options.duration) || !(a.options.duration > 0.0)) {
        std::cerr << "concerto-demo: --duration needs a positive number of seconds, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (arg == "--seed" && has_value) {
      if (!parse_integer(argv[++i], a.options.seed)) {
        std::cerr << "concerto-demo: --seed needs a non-negative integer, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (arg == "--port" && has_value) {
      const std::string_view port = argv[++i];
      if (port == "can") {
        a.can = true;
      } else if (port == "fri") {
        a.fri = true;
      } else if (port != "sim") {
        std::cerr << "concerto-demo: --port takes sim, fri or can, got '" << port << "'\n";
        return 2;
      }
    } else if (arg == "--clock" && has_value) {
      const std::string_view clock = argv[++i];
      if (clock == "timer") {
        a.clock = concerto::fri::CycleClock::kLocalTimer;
      } else if (clock != "iiwa") {
        std::cerr << "concerto-demo: --clock takes iiwa or timer, got '" << clock << "'\n";
        return 2;
      }
    } else if (arg == "--period-ms" && has_value) {
      if (!parse_integer(argv[++i], a.period_ms) || a.period_ms < 1 || a.period_ms > 100) {
        std::cerr << "concerto-demo: --period-ms needs an integer from 1 to 100, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (arg == "--max-sample-age-ms" && has_value) {
      if (!parse_integer(argv[++i], a.max_sample_age_ms) || a.max_sample_age_ms < 1 || a.max_sample_age_ms > 10000) {
        std::cerr << "concerto-demo: --max-sample-age-ms needs an integer from 1 to 10000, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (arg == "--iiwa-controller" && has_value) {
      a.iiwa_controller = argv[++i];
    } else if (arg == "--lwr-controller" && has_value) {
      a.lwr_controller = argv[++i];
    } else if (arg == "--bind" && has_value) {
      a.bind_address = argv[++i];
    } else if (arg == "--rt-priority" && has_value) {
      if (!parse_integer(argv[++i], a.realtime.priority) || a.realtime.priority < 0 || a.realtime.priority > 99) {
        std::cerr << "concerto-demo: --rt-priority needs an integer from 0 to 99, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (arg == "--cpu" && has_value) {
      if (!parse_integer(argv[++i], a.realtime.cpu) || a.realtime.cpu < 0) {
        std::cerr << "concerto-demo: --cpu needs a CPU number >= 0, got '" << argv[i] << "'\n";
        return 2;
      }
    } else if (arg == "--out" && has_value) {
      a.out = argv[++i];
    } else if (arg == "--dump-qp" && has_value) {
      if (!parse_integer(argv[++i], a.dump_qp) || a.dump_qp < 0) {
        std::cerr << "concerto-demo: --dump-qp needs a cycle number >= 0, got '" << argv[i] << "'\n";
        return 2;
      }
    } else {
      std::cerr << "concerto-demo: unknown or incomplete option '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if ((a.iiwa_controller == nullptr) != (a.lwr_controller == nullptr)) {
    std::cerr << "concerto-demo: the cell needs both --iiwa-controller and --lwr-controller, or neither\n";
    return 2;
  }
  if (a.iiwa_controller != nullptr) a.fri = true;
  return 0;
}

// Ctrl-C: the loop ends at its next cycle (async-signal-safe: one lock-free store).
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true, std::memory_order_relaxed); }

const char* state_name(int arm, int state) {
  return arm == cell::kIiwaArm ? cell::IiwaRegion::name_of(state) : cell::LwrRegion::name_of(state);
}

void write_header(std::ostream& csv) {
  csv << "t,iiwa_state,lwr_state,iiwa_s,lwr_s,scaling_w,motion_task_weight,motion_progress_weight,admittance_weight,"
         "iiwa_force,lwr_force,push,min_distance,coupled,sync_error";
  for (int j = 0; j < 14; ++j) csv << ",q" << j;
  for (int j = 0; j < 14; ++j) csv << ",q_cmd" << j;
  csv << ",qp_iterations,compute_us,status\n";
}
void write_row(std::ostream& csv, const TraceRecord& r) {
  char line[2048];
  int n = std::snprintf(line, sizeof line, "%.3f,%s,%s,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.5f,%d,%.6f", r.t,
                        state_name(0, r.state[0]), state_name(1, r.state[1]), r.progress[0], r.progress[1], r.scaling,
                        r.motion_task_weight, r.motion_progress_weight, r.admittance_weight, r.iiwa_force, r.lwr_force,
                        r.push, r.min_distance, r.coupled ? 1 : 0, r.sync_error);
  for (double v : r.q) n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.6f", v);
  for (double v : r.q_cmd) n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.6f", v);
  std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%d,%.2f,%s\n", r.qp_iterations, r.compute_us,
                concerto::control::to_string(static_cast<concerto::control::CycleStatus>(r.status)));
  csv << line;
}

// gnuplot scripts for the paper's two figures, from trace.csv.
void render_plots(const std::filesystem::path& out, const AssemblySummary& s) {
  const auto& iiwa = s.phases[cell::kIiwaArm];
  double pre_pick_start = 0.0, pre_pick_end = 0.0;
  for (int k = 0; k < s.phase_count[cell::kIiwaArm]; ++k)
    if (iiwa[static_cast<std::size_t>(k)].state == cell::IiwaRegion::index_of<cell::PrePick>) {
      pre_pick_start = iiwa[static_cast<std::size_t>(k)].start;
      pre_pick_end = iiwa[static_cast<std::size_t>(k)].end;
    }
  const double sync_start = s.sync_start;
  std::ofstream gp(out / "figures.gp");
  gp << "set datafile separator ','\nset terminal pngcairo size 1000,800\nset key outside top\nset lmargin 10\nset rmargin 34\nset grid\n";
  gp << "set output '" << (out / "fig7_pre_pick.png").string() << "'\n";
  gp << "set multiplot layout 3,1 title 'Fig. 7: pre-pick of the iiwa under two pushes (weight scaling with admittance)'\n";
  gp << "set xrange [" << pre_pick_start << ":" << pre_pick_end << "]\n";
  gp << "set ylabel 'weight'\nplot '" << (out / "trace.csv").string()
     << "' using 1:7 with lines title 'motion task weight (1-w) w_t', '' using 1:9 with lines title 'admittance weight w w_t'\n";
  gp << "set ylabel 'force (N)'\nplot '' using 1:10 with lines title '|F| measured', '' using 1:12 with lines title 'push (truth)'\n";
  gp << "set ylabel 'progress s'\nset xlabel 'time (s)'\nplot '' using 1:(strcol(2) eq \"pre-pick\" ? $4 : 1/0) with lines title 'iiwa pre-pick s'\n";
  gp << "unset multiplot\n";
  gp << "set output '" << (out / "fig8_synchronization.png").string() << "'\n";
  gp << "set multiplot layout 2,1 title 'Fig. 8: master-slave synchronization (LWR4 pre-pick master, iiwa pre-insert slave)'\n";
  gp << "set xrange [" << (sync_start - 1.0) << ":" << (sync_start + 12.0) << "]\nunset xlabel\n";
  gp << "set ylabel 'progress s'\nplot '' using 1:(strcol(3) eq \"pre-pick\" ? $5 : 1/0) with lines title 'master: LWR4 pre-pick', "
        "'' using 1:(strcol(2) eq \"pre-insert\" ? $4 : 1/0) with lines title 'slave: iiwa pre-insert'\n";
  gp << "set ylabel '|s_{slave} - s_{master}|'\nset xlabel 'time (s)'\nplot '' using 1:($14 == 1 ? $15 : 1/0) with lines title 'progress error'\n";
  gp << "unset multiplot\n";
  gp.close();
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    std::cout << "gnuplot is not installed: figures not rendered (script: " << (out / "figures.gp").string() << ")\n";
    return;
  }
  const std::string command = "gnuplot '" + (out / "figures.gp").string() + "'";
  if (std::system(command.c_str()) == 0)
    std::cout << "figures: " << (out / "fig7_pre_pick.png").string() << ", " << (out / "fig8_synchronization.png").string() << "\n";
  else
    std::cout << "gnuplot failed on " << (out / "figures.gp").string() << "\n";
}

void print_summary(const AssemblySummary& s) {
  std::printf("\nsummary\n");
  for (int a = 0; a < 2; ++a) {
    std::printf("  %s phases:", a == 0 ? "iiwa" : "lwr4");
    for (int k = 0; k < s.phase_count[static_cast<std::size_t>(a)]; ++k) {
      const auto& p = s.phases[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)];
      const char* separator = k + 1 < s.phase_count[static_cast<std::size_t>(a)] ? "," : "";
      if (p.end < 0.0)
        std::printf(" %s at %.2f s%s", state_name(a, p.state), p.start, separator);  // still active at the end
      else
        std::printf(" %s %.2f s%s", state_name(a, p.state), p.end - p.start, separator);
    }
    std::printf("\n  %s: %s at %.2f s, rotor %s (depth %.1f mm), peak contact force %.1f N\n", a == 0 ? "iiwa" : "lwr4",
                s.finished[static_cast<std::size_t>(a)] ? "finished" : "NOT finished", s.finish_time[static_cast<std::size_t>(a)],
                s.inserted[static_cast<std::size_t>(a)] ? "inserted" : "NOT inserted",
                1e3 * s.insertion_depth[static_cast<std::size_t>(a)], s.peak_insertion_force[static_cast<std::size_t>(a)]);
  }
  std::printf("  iiwa total %.2f s, nominal %.2f s (profiles, grippers, guarded and insertion at nominal speed)\n",
              s.finish_time[0], s.iiwa_nominal_total);
  std::printf("  minimum distance between the arms: %.1f mm (margin 50 mm)\n", 1e3 * s.min_distance);
  std::printf("  master-slave progress error: max %.4f, max %.4f from 1 s after the slave started, below 0.02 after %.2f s\n",
              s.max_sync_error, s.max_sync_error_after_1s, s.sync_below_002);
  for (int w = 0; w < 2; ++w)
    std::printf("  push %d: iiwa pre-pick advanced %.4f (nominal %.4f, %.1f %%), rate 1.5 s after it %.4f /s (cruise %.4f /s)\n",
                w + 1, s.push_s_end[static_cast<std::size_t>(w)] - s.push_s_start[static_cast<std::size_t>(w)],
                s.push_nominal_advance[static_cast<std::size_t>(w)],
                s.push_nominal_advance[static_cast<std::size_t>(w)] > 0.0
                    ? 100.0 * (s.push_s_end[static_cast<std::size_t>(w)] - s.push_s_start[static_cast<std::size_t>(w)]) /
                          s.push_nominal_advance[static_cast<std::size_t>(w)]
                    : 0.0,
                s.resume_rate[static_cast<std::size_t>(w)], s.pre_pick_cruise_rate);
  std::printf("  QP iterations: median %d, max %d; fallbacks %llu; overruns %llu; safe-stop cycles %llu\n",
              s.iterations_median, s.iterations_max, static_cast<unsigned long long>(s.fallbacks),
              static_cast<unsigned long long>(s.overruns), static_cast<unsigned long long>(s.safe_stop_cycles));
  std::printf("  cycle compute time: median %.1f us, p99 %.1f us, max %.1f us over %llu cycles\n", s.compute_median_us,
              s.compute_p99_us, s.compute_max_us, static_cast<unsigned long long>(s.cycles));
}

}  // namespace

// --port can: the CAN-driven arm of the SocketCAN port's board configuration.
int run_can_arm() {
  std::printf("concerto demo: a 7-joint arm on CiA 402 drives, three CAN buses at 1 Mbit/s (3 + 2 + 2 drives), 1 kHz\n");
  // Why three buses: the configuration check on all seven drives on one bus.
  concerto::socketcan::MasterConfig<7> one_bus;
  for (std::size_t i = 0; i < 7; ++i) {
    auto& d = one_bus.drives[i];
    d.node_id = static_cast<std::uint8_t>(1 + i);
    d.counts_per_radian = concerto::board::can_arm::kCountsPerRadian;
    d.velocity_units_per_radian_per_second = d.counts_per_radian;
    d.torque_units_per_newton_metre = 1000.0 / 176.0;
    d.rpdo = concerto::socketcan::default_rpdo(d.mode);
    d.tpdo = concerto::socketcan::default_tpdo(d.mode);
  }
  const auto rejected = concerto::socketcan::check_config(one_bus);
  char why[512];
  (void)concerto::socketcan::describe(rejected, one_bus.drives, why, sizeof why);
  std::printf("  seven drives on one bus: %s\n", rejected.ok() ? "accepted" : why);
  concerto::board::CanArmSimulation sim;
  const concerto::board::CanArmSummary s = sim.run(0.5);
  if (!s.enabled) {
    std::printf("  bring-up failed: %s\n", concerto::socketcan::to_string(s.master_fault));
    return 1;
  }
  std::printf("  bus loads (worst case): %.0f %%, %.0f %%, %.0f %% of the cycle\n", 100 * s.bus_load[0],
              100 * s.bus_load[1], 100 * s.bus_load[2]);
  std::printf("  boot, SDO configuration (PDO remapping), NMT start and enable: %.3f s\n", s.bring_up_s);
  std::printf("  joint motion: %s in %.3f s (profile %.3f s), largest |q_cmd - q| %.2f mrad\n",
              s.reached ? "done" : "NOT done", s.motion_s, s.motion_nominal_s, 1e3 * s.max_tracking_error);
  std::printf("  after 0.5 s of hold: %.3f mrad from the held position, %.2f mrad from the goal\n",
              1e3 * s.final_hold_error, 1e3 * s.final_error);
  std::printf("  malformed frames %llu, failed sends %llu, master fault: %s, controller faults: %s\n",
              static_cast<unsigned long long>(s.malformed_frames), static_cast<unsigned long long>(s.send_failures),
              concerto::socketcan::to_string(s.master_fault),
              s.controller_faults ? concerto::control::fault_name(s.controller_faults) : "none");
  return s.reached && s.master_fault == concerto::socketcan::MasterFault::kNone ? 0 : 1;
}

// FRI: what the link and the two simulated controllers saw.
void print_fri_report(const concerto::board::FriAssembly& run, bool real_controllers) {
  const auto& c = run.run_counters();
  const auto& sunrise = run.sunrise_report();
  const auto& krc = run.krc_report();
  std::printf("  FRI link: %llu cycles (%llu driven by the fallback timer), largest gap between cycles %.2f ms, "
              "LWR4 sample age at most %.2f ms\n",
              static_cast<unsigned long long>(c.cycles), static_cast<unsigned long long>(c.timer_cycles),
              1e-6 * static_cast<double>(c.max_cycle_gap_ns), 1e-6 * static_cast<double>(c.max_lwr_age_ns));
  std::printf("  replies: iiwa %llu, LWR4 %llu (clamped or held by the sessions' guards: iiwa %u, LWR4 %u); malformed LWR4 "
              "datagrams %llu, failed sends %llu, trace rows dropped %llu\n",
              static_cast<unsigned long long>(c.iiwa_replies), static_cast<unsigned long long>(c.lwr_replies),
              run.link().iiwa().faults(), run.link().lwr().faults(),
              static_cast<unsigned long long>(c.lwr_malformed), static_cast<unsigned long long>(c.send_errors),
              static_cast<unsigned long long>(run.trace_drops()));
  std::printf("  held (its controller not taking the cycle's command): iiwa %llu cycles in %llu holds, LWR4 %llu cycles "
              "in %llu holds; of those overdue (a late message): iiwa %llu cycles, LWR4 %llu\n",
              static_cast<unsigned long long>(run.held_cycles()[0]), static_cast<unsigned long long>(run.holds()[0]),
              static_cast<unsigned long long>(run.held_cycles()[1]), static_cast<unsigned long long>(run.holds()[1]),
              static_cast<unsigned long long>(c.iiwa_overdue_cycles), static_cast<unsigned long long>(c.lwr_overdue_cycles));
  std::printf("  foreign datagrams dropped (another address, or another port of the controller's once pinned): iiwa %u, "
              "LWR4 %u; controllers pinned: iiwa %u, LWR4 %u; iiwa replies to a backlog %llu, skipped %u; iiwa IO writes "
              "refused %u\n",
              run.link().iiwa_endpoint().foreign_datagrams(), run.link().lwr_endpoint().foreign_datagrams(),
              run.link().iiwa_endpoint().pins(), run.link().lwr_endpoint().pins(),
              static_cast<unsigned long long>(c.iiwa_backlog_replies), run.link().iiwa().skipped_replies(),
              run.link().iiwa().refused_io_writes());
  if (real_controllers) return;
  std::printf("  simulated Sunrise: %u messages, %u replies in COMMANDING_ACTIVE, %u late, %u missing, %u contract "
              "violations%s%s, %u observations, largest step %.3f mrad\n",
              sunrise.messages, sunrise.active_replies, sunrise.late_replies, sunrise.missing_replies,
              sunrise.violations(), sunrise.violations() ? ": " : "", sunrise.first_violation.data(),
              sunrise.observations(), 1e3 * sunrise.max_active_delta);
  std::printf("  simulated KRC: %u measurements, %u command replies, %u late, %u missing, %u drops from command mode, "
              "%u contract violations%s%s, %u observations, largest step %.3f mrad\n",
              krc.messages, krc.command_replies, krc.late_replies, krc.missing_replies, krc.command_drops, krc.violations(),
              krc.violations() ? ": " : "", krc.first_violation.data(), krc.observations(), 1e3 * krc.max_command_delta);
}

// The loop of both runs: state changes printed, the trace through the ring, the summary.
// before_loop: called in this thread once the writer runs (the real-time set-up, so that
// the writer does not inherit SCHED_FIFO).
template <class Run, class BeforeLoop>
AssemblySummary run_assembly(Run& run, const Arguments& args, std::ofstream& csv, BeforeLoop&& before_loop) {
  // The trace leaves the loop through the ring; this thread writes it (not RT).
  auto ring = std::make_unique<concerto::control::SpscRing<TraceRecord, 8192>>();
  std::atomic<bool> running{true};
  std::thread writer([&] {
    TraceRecord r;
    for (;;) {
      if (ring->pop(r)) {
        write_row(csv, r);
      } else if (!running.load(std::memory_order_acquire)) {
        if (!ring->pop(r)) break;
        write_row(csv, r);
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
  });
  before_loop();
  bool going = true;
  while (going) {
    going = run.step() && !g_interrupted.load(std::memory_order_relaxed);
    // Simulated time waits for the writer; real time drops a row rather than wait (and
    // records from the controller's start: before it, no cycle of the run's time passed).
    if constexpr (requires { run.count_trace_drop(); }) {
      if (run.controller().report().status != concerto::control::CycleStatus::kNotStarted && !ring->push(run.record()))
        run.count_trace_drop();
    } else {
      while (!ring->push(run.record())) std::this_thread::yield();
    }
    const std::uint64_t changed = run.transitions();
    for (int a = 0; a < 2; ++a)
      if ((changed >> a) & 1u)
        std::printf("%8.3f s  %-4s -> %-16s (on %s%s%s)\n", run.time(), a == 0 ? "iiwa" : "lwr4",
                    state_name(a, run.record().state[static_cast<std::size_t>(a)]),
                    run.controller().report().event[static_cast<std::size_t>(a)],
                    run.controller().report().faults ? ": " : "",
                    run.controller().report().faults ? concerto::control::fault_name(run.controller().report().faults) : "");
    if (args.dump_qp >= 0 && run.cycle() == static_cast<std::uint64_t>(args.dump_qp) + 1)
      concerto::board::dump_cycle_qp(run.controller(), args.out, args.dump_qp);
  }
  running.store(false, std::memory_order_release);
  writer.join();
  return run.summary();
}

int main(int argc, char** argv) {
  Arguments args;
  if (const int r = parse(argc, argv, args); r != 0) return r == 1 ? 0 : 2;
  if (args.can) return run_can_arm();
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  std::ofstream csv(args.out / "trace.csv");
  if (!csv) {
    std::cerr << "concerto-demo: cannot write " << (args.out / "trace.csv").string() << "\n";
    return 1;
  }
  write_header(csv);

  AssemblySummary s;
  std::uint64_t rows = 0;
  if (args.fri) {
    concerto::board::FriAssemblyOptions options;
    options.duration = args.options.duration;
    options.disturbance = args.options.disturbance;
    options.seed = args.options.seed;
    options.period_ms = args.period_ms;
    options.clock = args.clock;
    const bool real = args.iiwa_controller != nullptr;
    const std::uint32_t age_ms = args.max_sample_age_ms > 0 ? args.max_sample_age_ms : real ? 3 * args.period_ms : 100;
    options.max_sample_age_ns = 1'000'000LL * age_ms;
    options.iiwa_controller = args.iiwa_controller;
    options.lwr_controller = args.lwr_controller;
    options.bind_address = args.bind_address;
    concerto::board::FriAssembly run(options);
    if (options.real_controllers())
      std::printf("concerto: dual-arm compressor assembly over KUKA FRI with the robot controllers at %s (iiwa) and %s "
                  "(LWR4), clocked by %s\n",
                  args.iiwa_controller, args.lwr_controller,
                  args.clock == concerto::fri::CycleClock::kIiwaPackets ? "the iiwa's packets" : "a local timer");
    else
      std::printf("concerto demo: dual-arm compressor assembly over KUKA FRI (loopback UDP, %u ms, clocked by %s), %s\n",
                  args.period_ms,
                  args.clock == concerto::fri::CycleClock::kIiwaPackets ? "the iiwa's packets" : "a local timer",
                  args.options.disturbance ? "pushes on the iiwa" : "no disturbance");
    std::signal(SIGINT, on_interrupt);
    const char* reason = "";
    if (!run.start(reason)) {
      std::cerr << "concerto-demo: " << reason << "\n";
      return 1;
    }
    // The simulated controllers' threads and the writer stay at the normal policy: only
    // the control loop is real-time.
    s = run_assembly(run, args, csv, [&] {
      const concerto::board::RealtimeResult rt = concerto::board::configure_realtime(args.realtime);
      if (!rt.warnings.empty()) std::printf("%s", rt.warnings.c_str());
    });
    run.finish();
    if (run.link_status() != concerto::fri::DualArmLinkStatus::kOk)
      std::printf("FRI link: %s\n", concerto::fri::to_string(run.link_status()));
    csv.close();
    print_summary(s);
    print_fri_report(run, options.real_controllers());
    rows = s.cycles;
  } else {
    std::printf("concerto demo: dual-arm compressor assembly, %s, seed %llu\n",
                args.options.disturbance ? "pushes on the iiwa" : "no disturbance",
                static_cast<unsigned long long>(args.options.seed));
    AssemblySimulation sim(args.options);
    s = run_assembly(sim, args, csv, [] {});
    csv.close();
    print_summary(s);
    rows = sim.cycle();
  }
  std::printf("  trace: %s (%llu rows)\n", (args.out / "trace.csv").string().c_str(), static_cast<unsigned long long>(rows));
  render_plots(args.out, s);
  return s.finished[0] && s.finished[1] ? 0 : 1;
}
