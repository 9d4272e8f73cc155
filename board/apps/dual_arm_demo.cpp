// concerto-demo: the dual-arm compressor assembly of Pane et al. in simulation, at 1 kHz
// simulated time. Prints each state change and a summary, writes per-cycle CSV traces
// through a lock-free ring drained by a writer thread, and renders the paper's Fig. 7 and
// Fig. 8 with gnuplot. Every file is written beside its name and renamed once whole, every
// write checked, and whatever was not written is said (and makes the exit status 3). Not RT
// (a host tool): it allocates, prints and writes files; the cycle it runs does not.
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include "apps/assembly_simulation.hpp"
#include "apps/can_arm_simulation.hpp"
#include "apps/fri_assembly.hpp"
#include "apps/output_folder.hpp"
#include "apps/qp_dump.hpp"
#include "concerto/core/spsc_ring.hpp"
#include "rt/realtime_setup.hpp"

namespace {

using concerto::board::AssemblyOptions;
using concerto::board::AssemblySimulation;
using concerto::board::AssemblySummary;
using concerto::board::CycleQpDump;
using concerto::board::OutputFolder;
using concerto::board::OutputStatus;
using concerto::board::StagedFile;
using concerto::board::TraceRecord;
namespace cell = concerto::board::cell;
namespace fs = std::filesystem;

// The exit status (kUsage states the contract).
enum ExitStatus : int {
  kExitDone = 0,            // the run completed, or reached the --duration given, and every output was written
  kExitRunIncomplete = 1,   // a fault, the link, Ctrl-C or the default duration ended it before both arms finished
  kExitUsage = 2,           // bad arguments: nothing run, nothing written
  kExitOutputLost = 3,      // an output was not written (each one named on standard error)
  kExitFolderInUse = 4,     // another concerto-demo holds the output folder: nothing run, nothing written
};

constexpr double kDefaultDuration = 120.0;  // s

constexpr const char* kUsage =
    "usage: concerto-demo [options]\n"
    "Runs the dual-arm compressor assembly (KUKA LBR iiwa14 and LWR4+) in simulation (at 1 kHz unless --period-ms)\n"
    "and prints each state change and a summary.\n"
    "  --duration S      simulated seconds at most, a finite number above 0 (default 120; the run\n"
    "                    ends when both arms finish, after about 54 s: a larger S changes nothing)\n"
    "  --no-disturbance  no pushes on the iiwa during its pre-pick\n"
    "  --seed N          seed of the sensor noise (default 1)\n"
    "  --out DIR         where the traces and plots go (default out/demo); one concerto-demo at a time\n"
    "  --dump-qp LIST    for each cycle of LIST (cycles N and ranges A-B separated by commas, at most 128\n"
    "                    cycles: 199,200,4000-4019) write into DIR its QP levels in the solver's text format\n"
    "                    (qp_cycle<N>_level<L>.txt), its whole prioritized problem (qp_cycle<N>_stack.txt)\n"
    "                    and the cycle in eTaSL's slack formulation (qp_cycle<N>_etasl.txt)\n"
    "  --port fri        the same assembly in real time over KUKA FRI: the iiwa behind a simulated\n"
    "                    Sunrise controller, the LWR4 behind a simulated KRC, both on loopback UDP;\n"
    "                    the cycle clocked by the iiwa's packets, the LWR4's latest sample age-checked\n"
    "    --clock iiwa|timer   what clocks the cycle (default iiwa: its packets; timer: a local 1 kHz timer)\n"
    "    --period-ms N        the cell's period, the controller's dt and both simulated controllers' send period\n"
    "                         (default 1; without --port fri the simulation's step); robot controllers that\n"
    "                         tell another period are refused (exit 1)\n"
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
    "Files in DIR: trace.csv (one row per cycle), fig7_pre_pick.png and fig8_synchronization.png with\n"
    "their gnuplot scripts (when gnuplot is installed and the run reached what they show), the\n"
    "--dump-qp files, concerto-demo.lock (held while a run writes DIR). Each is written beside its\n"
    "name (NAME.partial) and renamed once whole: a failed run leaves the previous file as it was.\n"
    "Exit status: 0 both arms finished, or the run reached the --duration given before they did;\n"
    "1 the run did not complete: a fault ended it (a safe stop held for 1 s, the FRI link failed),\n"
    "Ctrl-C, or the default 120 s passed first; 2 bad usage; 3 an output was not written (the trace,\n"
    "a figure gnuplot failed on, the requested QP dump, standard output), each named on standard\n"
    "error, whatever the run did; 4 another concerto-demo holds DIR (nothing run or written).\n";

struct Arguments {
  AssemblyOptions options;
  bool duration_given = false;  // --duration: reaching it is a complete run
  bool can = false;
  bool fri = false;
  concerto::fri::CycleClock clock = concerto::fri::CycleClock::kIiwaPackets;
  std::uint32_t period_ms = 1;
  std::uint32_t max_sample_age_ms = 0;  // 0: the default of the mode (see the usage)
  const char* iiwa_controller = nullptr;
  const char* lwr_controller = nullptr;
  const char* bind_address = "0.0.0.0";
  concerto::board::RealtimeRequest realtime;
  fs::path out = "out/demo";
  std::vector<std::uint64_t> dump_qp;  // --dump-qp's cycles, increasing (none: no dump)
};

// A number of seconds: the whole text a decimal number (no sign, no spaces), finite (not
// inf, nan or out of the double's range) and above 0.
bool parse_duration(std::string_view text, double& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc{} && ptr == text.data() + text.size() && std::isfinite(value) && value > 0.0;
}
template <class T>
bool parse_integer(std::string_view text, T& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc{} && ptr == text.data() + text.size();
}

// 0: run, 1: help printed, 2: bad usage.
int parse(int argc, char** argv, Arguments& a) {
  a.options.duration = kDefaultDuration;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 1;
    } else if (arg == "--no-disturbance") {
      a.options.disturbance = false;
    } else if (arg == "--duration" && has_value) {
      if (!parse_duration(argv[++i], a.options.duration)) {
        std::cerr << "concerto-demo: --duration needs a finite number of seconds above 0 (the run ends earlier "
                     "when both arms finish), got '"
                  << argv[i] << "'\n";
        return 2;
      }
      a.duration_given = true;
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
      const concerto::board::CycleListStatus list = concerto::board::parse_cycle_list(argv[++i], a.dump_qp);
      if (list != concerto::board::CycleListStatus::kOk) {
        std::cerr << "concerto-demo: --dump-qp needs cycle numbers >= 0 and ranges A-B separated by commas, at most "
                  << concerto::board::kMaxDumpCycles << " cycles, got '" << argv[i]
                  << "': " << concerto::board::to_string(list) << "\n";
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

// Standard output is an output too: the first error of a flush of it is kept, so that the
// end can say the summary was lost (a full disk under a redirect, /dev/full).
int g_stdout_error = 0;
void flush_stdout() {
  if (std::fflush(stdout) != 0 && g_stdout_error == 0) g_stdout_error = errno != 0 ? errno : EIO;
}
// The exit status once standard output is checked: kExitOutputLost when any of it was lost.
int checked_exit(int status) {
  flush_stdout();
  if (g_stdout_error == 0 && std::ferror(stdout) == 0) return status;
  std::fprintf(stderr, "concerto-demo: standard output not written: %s\n",
               std::strerror(g_stdout_error != 0 ? g_stdout_error : EIO));
  return status == kExitDone || status == kExitRunIncomplete ? kExitOutputLost : status;
}

const char* state_name(int arm, int state) {
  return arm == cell::kIiwaArm ? cell::IiwaRegion::name_of(state) : cell::LwrRegion::name_of(state);
}

std::string trace_header() {
  std::string header =
      "t,iiwa_state,lwr_state,iiwa_s,lwr_s,scaling_w,motion_task_weight,motion_progress_weight,admittance_weight,"
      "iiwa_force,lwr_force,push,min_distance,coupled,sync_error";
  for (int j = 0; j < 14; ++j) header += ",q" + std::to_string(j);
  for (int j = 0; j < 14; ++j) header += ",q_cmd" + std::to_string(j);
  header += ",qp_iterations,compute_us,status\n";
  return header;
}

// One row of trace.csv into `line` (its length returned; a row is about 600 characters).
constexpr std::size_t kRowCapacity = 4096;
std::size_t format_row(const TraceRecord& r, char (&line)[kRowCapacity]) {
  std::size_t n = 0;
  const auto advance = [&](int written) {
    if (written > 0) n = std::min(kRowCapacity - 1, n + static_cast<std::size_t>(written));
  };
  advance(std::snprintf(line, kRowCapacity, "%.3f,%s,%s,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.5f,%d,%.6f", r.t,
                        state_name(0, r.state[0]), state_name(1, r.state[1]), r.progress[0], r.progress[1], r.scaling,
                        r.motion_task_weight, r.motion_progress_weight, r.admittance_weight, r.iiwa_force, r.lwr_force,
                        r.push, r.min_distance, r.coupled ? 1 : 0, r.sync_error));
  for (double v : r.q) advance(std::snprintf(line + n, kRowCapacity - n, ",%.6f", v));
  for (double v : r.q_cmd) advance(std::snprintf(line + n, kRowCapacity - n, ",%.6f", v));
  advance(std::snprintf(line + n, kRowCapacity - n, ",%d,%.2f,%s\n", r.qp_iterations, r.compute_us,
                        concerto::control::to_string(static_cast<concerto::control::CycleStatus>(r.status))));
  return n;
}

// How the run ended (what step() returned false for, read off the run afterwards).
enum class RunEnd : std::uint8_t {
  kFinished,         // both arms reached "finished"
  kDurationReached,  // the duration passed first
  kSafeStop,         // a latched fault held the arms in a safe stop (for 1 s)
  kLinkFailed,       // FRI: the link failed
  kPeriodRefused,    // FRI: a robot controller runs at another period than --period-ms: nothing commanded
  kInterrupted,      // Ctrl-C
};

const char* to_string(RunEnd end) {
  switch (end) {
    case RunEnd::kFinished: return "both arms finished";
    case RunEnd::kDurationReached: return "the duration passed before both arms finished";
    case RunEnd::kSafeStop: return "a fault stopped the arms (safe stop)";
    case RunEnd::kLinkFailed: return "the FRI link failed";
    case RunEnd::kPeriodRefused: return "refused to command: a robot controller's period is not --period-ms";
    case RunEnd::kInterrupted: return "interrupted (Ctrl-C)";
  }
  return "unknown";
}

template <class Run>
RunEnd run_end(const Run& run, const AssemblySummary& s, bool link_ok) {
  if (s.finished[0] && s.finished[1]) return RunEnd::kFinished;
  if (!link_ok) return RunEnd::kLinkFailed;
  if (run.controller().report().status == concerto::control::CycleStatus::kSafeStop) return RunEnd::kSafeStop;
  if (g_interrupted.load(std::memory_order_relaxed)) return RunEnd::kInterrupted;
  return RunEnd::kDurationReached;
}

// The start of the iiwa's pre-pick and its end (the run's end while it was still active);
// false when the run never reached it.
bool iiwa_pre_pick(const AssemblySummary& s, double end_time, double& start, double& end) {
  bool found = false;
  for (int k = 0; k < s.phase_count[cell::kIiwaArm]; ++k) {
    const auto& p = s.phases[cell::kIiwaArm][static_cast<std::size_t>(k)];
    if (p.state != cell::IiwaRegion::index_of<cell::PrePick>) continue;
    found = true;
    start = p.start;
    end = p.end >= 0.0 ? p.end : end_time;
  }
  return found;
}

// What the run measured, and what it did not reach. end_time: the last cycle's time (s).
void print_summary(const AssemblySummary& s, RunEnd end, double end_time, double duration) {
  std::printf("\nsummary\n");
  if (end == RunEnd::kFinished)
    std::printf("  run: both arms finished (%.2f s)\n", end_time);
  else if (end == RunEnd::kDurationReached)
    std::printf("  run: ended at the %g s requested, before both arms finished\n", duration);
  else
    std::printf("  run: ended at %.2f s: %s\n", end_time, to_string(end));
  if (s.cycles == 0) {
    std::printf("  no cycle ran the controller (it starts once both wrench sensors are tared, after 100 ms)\n");
    return;
  }
  for (int a = 0; a < 2; ++a) {
    const auto arm = static_cast<std::size_t>(a);
    std::printf("  %s phases:", a == 0 ? "iiwa" : "lwr4");
    for (int k = 0; k < s.phase_count[arm]; ++k) {
      const auto& p = s.phases[arm][static_cast<std::size_t>(k)];
      const char* separator = k + 1 < s.phase_count[arm] ? "," : "";
      if (p.end >= 0.0)
        std::printf(" %s %.2f s%s", state_name(a, p.state), p.end - p.start, separator);
      else if (s.finished[arm])
        std::printf(" %s at %.2f s%s", state_name(a, p.state), p.start, separator);
      else
        std::printf(" %s from %.2f s, still active%s", state_name(a, p.state), p.start, separator);
    }
    std::printf("\n  %s: ", a == 0 ? "iiwa" : "lwr4");
    if (s.finished[arm])
      std::printf("finished at %.2f s", s.finish_time[arm]);
    else if (end == RunEnd::kDurationReached)
      std::printf("NOT finished within the %g s requested", duration);
    else
      std::printf("NOT finished (the run ended at %.2f s)", end_time);
    if (s.released[arm])
      std::printf(", rotor %s (depth %.1f mm)", s.inserted[arm] ? "inserted" : "NOT inserted", 1e3 * s.insertion_depth[arm]);
    else
      std::printf(", rotor not released");
    std::printf(", peak contact force %.1f N\n", s.peak_insertion_force[arm]);
  }
  if (s.finished[0])
    std::printf("  iiwa total %.2f s, nominal %.2f s (profiles, grippers, guarded and insertion at nominal speed)\n",
                s.finish_time[0], s.iiwa_nominal_total);
  else
    std::printf("  iiwa total: none, it did not finish (its nominal time needs every phase)\n");
  std::printf("  minimum distance between the arms: %.1f mm (margin 50 mm)\n", 1e3 * s.min_distance);
  if (s.sync_start < 0.0) {
    std::printf("  master-slave synchronization: did not happen (the run ended before the LWR4's pre-pick and the "
                "iiwa's pre-insert were active together)\n");
  } else {
    std::printf("  master-slave progress error: max %.4f, ", s.max_sync_error);
    if (s.sync_end - s.sync_start >= 1.0)
      std::printf("max %.4f from 1 s after the slave started, ", s.max_sync_error_after_1s);
    else
      std::printf("the coupling ran %.2f s (less than 1 s), ", s.sync_end - s.sync_start);
    if (s.sync_settled)
      std::printf("below 0.02 after %.2f s\n", s.sync_below_002);
    else
      std::printf("still at least 0.02 at its last cycle (%.2f s after it started)\n", s.sync_end - s.sync_start);
  }
  const auto windows = concerto::board::pre_pick_pushes().windows;
  for (int w = 0; w < 2; ++w) {
    const auto k = static_cast<std::size_t>(w);
    if (!s.push_began[k]) {
      std::printf("  push %d: not reached (its window, %.1f-%.1f s into the iiwa's pre-pick, did not begin in it)\n",
                  w + 1, windows[k].start, windows[k].end);
      continue;
    }
    if (!s.push_ended[k]) {
      std::printf("  push %d: began, but the run or the pre-pick ended before its window's end (%.1f s into the "
                  "pre-pick)\n",
                  w + 1, windows[k].end);
      continue;
    }
    const double advance = s.push_s_end[k] - s.push_s_start[k];
    std::printf("  push %d: iiwa pre-pick advanced %.4f (nominal %.4f, %.1f %%), ", w + 1, advance,
                s.push_nominal_advance[k], s.push_nominal_advance[k] > 0.0 ? 100.0 * advance / s.push_nominal_advance[k] : 0.0);
    if (s.resume_measured[k])
      std::printf("rate 1.5 s after it %.4f /s (cruise %.4f /s)\n", s.resume_rate[k], s.pre_pick_cruise_rate);
    else
      std::printf("rate 1.5 s after it: not reached (cruise %.4f /s)\n", s.pre_pick_cruise_rate);
  }
  std::printf("  QP iterations: median %d, max %d; fallbacks %llu; overruns %llu; safe-stop cycles %llu\n",
              s.iterations_median, s.iterations_max, static_cast<unsigned long long>(s.fallbacks),
              static_cast<unsigned long long>(s.overruns), static_cast<unsigned long long>(s.safe_stop_cycles));
  // The quantiles to 0.1 us (AssemblySummary): one above the histogram's range is a cycle
  // slower than the 1 ms period, said as such.
  const auto quantile = [](double us) {
    char text[48];
    if (std::isfinite(us))
      std::snprintf(text, sizeof text, "%.1f us", us);
    else
      std::snprintf(text, sizeof text, "at least %.2f us", AssemblySummary::kComputeResolvedBelowUs);
    return std::string(text);
  };
  std::printf("  cycle compute time: median %s, p99 %s, max %.1f us over %llu cycles\n", quantile(s.compute_median_us).c_str(),
              quantile(s.compute_p99_us).c_str(), s.compute_max_us, static_cast<unsigned long long>(s.cycles));
}

// A figure of the paper drawn by gnuplot from trace.csv: its script, or why this run's
// trace cannot show it. The scripts name their files relative to the folder they are in.
struct Figure {
  const char* label;  // "Fig. 7"
  std::string name;   // "fig7_pre_pick": name.png from name.gp
  std::string script;
  std::string not_drawn;  // why not, when the trace does not hold what it shows
};

constexpr const char* kGnuplotPreamble =
    "set datafile separator ','\nset terminal pngcairo size 1000,800\nset key outside top\nset lmargin 10\n"
    "set rmargin 34\nset grid\n";

std::string script_opening(const std::string& name, const char* label) {
  std::string s = "# ";
  s += label;
  s += " of Pane et al. from trace.csv (concerto-demo). In this folder: gnuplot " + name + ".gp\n";
  s += "if (!exists(\"output\")) output = '" + name + ".png'\n";
  s += kGnuplotPreamble;
  s += "set output output\n";
  return s;
}

Figure figure_7(const AssemblySummary& s, double end_time) {
  Figure f{"Fig. 7", "fig7_pre_pick", "", ""};
  double start = 0.0, end = 0.0;
  if (!iiwa_pre_pick(s, end_time, start, end) || !(end > start)) {
    char why[160];
    std::snprintf(why, sizeof why, "the iiwa's pre-pick did not begin before the run ended at %.2f s", end_time);
    f.not_drawn = why;
    return f;
  }
  char range[96];
  std::snprintf(range, sizeof range, "set xrange [%.17g:%.17g]\n", start, end);
  f.script = script_opening(f.name, f.label);
  f.script += "set multiplot layout 3,1 title 'Fig. 7: pre-pick of the iiwa under two pushes (weight scaling with admittance)'\n";
  f.script += range;
  f.script += "set ylabel 'weight'\nplot 'trace.csv' using 1:7 with lines title 'motion task weight (1-w) w_t', '' using 1:9 "
              "with lines title 'admittance weight w w_t'\n";
  f.script += "set ylabel 'force (N)'\nplot '' using 1:10 with lines title '|F| measured', '' using 1:12 with lines title "
              "'push (truth)'\n";
  f.script += "set ylabel 'progress s'\nset xlabel 'time (s)'\nplot '' using 1:(strcol(2) eq \"pre-pick\" ? $4 : 1/0) with "
              "lines title 'iiwa pre-pick s'\n";
  f.script += "unset multiplot\nset output\n";
  return f;
}

Figure figure_8(const AssemblySummary& s) {
  Figure f{"Fig. 8", "fig8_synchronization", "", ""};
  if (s.sync_start < 0.0) {
    f.not_drawn = "no master-slave synchronization happened in the run (the LWR4's pre-pick and the iiwa's pre-insert "
                  "were never active together)";
    return f;
  }
  char range[96];
  std::snprintf(range, sizeof range, "set xrange [%.17g:%.17g]\n", s.sync_start - 1.0, s.sync_start + 12.0);
  f.script = script_opening(f.name, f.label);
  f.script += "set multiplot layout 2,1 title 'Fig. 8: master-slave synchronization (LWR4 pre-pick master, iiwa pre-insert slave)'\n";
  f.script += range;
  f.script += "unset xlabel\nset ylabel 'progress s'\nplot 'trace.csv' using 1:(strcol(3) eq \"pre-pick\" ? $5 : 1/0) with "
              "lines title 'master: LWR4 pre-pick', '' using 1:(strcol(2) eq \"pre-insert\" ? $4 : 1/0) with lines title "
              "'slave: iiwa pre-insert'\n";
  f.script += "set ylabel '|s_{slave} - s_{master}|'\nset xlabel 'time (s)'\nplot '' using 1:($14 == 1 ? $15 : 1/0) with "
              "lines title 'progress error'\n";
  f.script += "unset multiplot\nset output\n";
  return f;
}

// gnuplot's absolute path, found on PATH as the shell's `command -v` finds it; "" when it
// is not installed.
std::string find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::string_view dirs = path;
  for (;;) {
    const std::size_t colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    std::error_code ec;
    const fs::path candidate = fs::absolute(fs::path(dir.empty() ? std::string_view(".") : dir) / "gnuplot", ec);
    if (!ec && ::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate, ec)) return candidate.string();
    if (colon == std::string_view::npos) return "";
    dirs.remove_prefix(colon + 1);
  }
}

// Runs `gnuplot -e "output='OUTPUT'" SCRIPT` in `folder`; "" when it exited with 0, else
// what went wrong.
std::string run_gnuplot(const std::string& gnuplot, const fs::path& folder, const std::string& script, const std::string& output) {
  const std::string folder_text = folder.string();
  const std::string expression = "output='" + output + "'";
  std::vector<std::string> args{gnuplot, "-e", expression, script};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  flush_stdout();  // nothing buffered is written twice by the child
  const pid_t pid = ::fork();
  if (pid < 0) return std::string("it could not be started: ") + std::strerror(errno);
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (::chdir(folder_text.c_str()) != 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return std::string("waiting for it failed: ") + std::strerror(errno);
  char why[96] = "";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFEXITED(status))
    std::snprintf(why, sizeof why, "gnuplot exited with status %d", WEXITSTATUS(status));
  else if (WIFSIGNALED(status))
    std::snprintf(why, sizeof why, "gnuplot was killed by signal %d", WTERMSIG(status));
  return why;
}

// Removes a figure a previous run drew from another trace (a new trace was published and
// this run did not draw it again); says so when there was one.
void remove_stale(const fs::path& figure) {
  std::error_code ec;
  if (fs::remove(figure, ec))
    std::printf("  (the previous run's %s removed: it showed another trace)\n", figure.filename().string().c_str());
}

// The figures of the published trace: each script written, each figure drawn beside its
// name and renamed once gnuplot succeeded; every figure not drawn is said, with why.
void render_figures(const fs::path& out, const std::vector<Figure>& figures, std::vector<std::string>& losses) {
  const std::string gnuplot = find_gnuplot();
  std::string drawn;
  for (const Figure& f : figures) {
    const fs::path png = out / (f.name + ".png");
    if (!f.not_drawn.empty()) {
      std::printf("%s not drawn: %s\n", f.label, f.not_drawn.c_str());
      remove_stale(png);
      std::error_code ec;
      fs::remove(out / (f.name + ".gp"), ec);  // a previous run's script, with that run's ranges
      continue;
    }
    StagedFile script(out / (f.name + ".gp"));
    if (script.open() == OutputStatus::kOk) (void)script.write(f.script);
    if (script.commit() != OutputStatus::kOk) {
      losses.push_back(f.name + ".png not written: its script was not: " + script.describe());
      remove_stale(png);
      continue;
    }
    if (gnuplot.empty()) {
      std::printf("%s not drawn: gnuplot is not installed (in %s: gnuplot %s.gp)\n", f.label, out.string().c_str(),
                  f.name.c_str());
      remove_stale(png);
      continue;
    }
    const fs::path partial = concerto::board::partial_path_of(png);
    const std::string failure = run_gnuplot(gnuplot, out, f.name + ".gp", partial.filename().string());
    if (!failure.empty()) {
      std::error_code ec;
      fs::remove(partial, ec);
      losses.push_back(f.name + ".png not written: " + failure + " on " + script.final_path().string());
      remove_stale(png);
      continue;
    }
    int error_number = 0;
    const OutputStatus published = concerto::board::publish(partial, png, error_number);
    if (published != OutputStatus::kOk) {
      losses.push_back(f.name + ".png not written: gnuplot succeeded, but " +
                       concerto::board::describe(published, published == OutputStatus::kMissing ? partial : png, error_number));
      remove_stale(png);
      continue;
    }
    drawn += drawn.empty() ? "" : ", ";
    drawn += png.string();
  }
  if (!drawn.empty()) std::printf("figures: %s\n", drawn.c_str());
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


// A state change of one arm, printed by the writer thread (the loop prints nothing).
struct StateChange {
  double t = 0.0;  // s
  int arm = 0;
  int state = 0;
  const char* event = "";  // static strings: the event's and the fault's names
  const char* fault = "";
};

void print_state_change(const StateChange& c) {
  std::printf("%8.3f s  %-4s -> %-16s (on %s%s%s)\n", c.t, c.arm == 0 ? "iiwa" : "lwr4", state_name(c.arm, c.state),
              c.event, c.fault[0] != '\0' ? ": " : "", c.fault);
}

// The loop of both runs: the trace and the state changes through rings to the writer
// thread (the only one that touches the file and standard output while the loop runs),
// the requested QP captured in its cycle. before_loop: called in this thread once the
// writer runs (the real-time set-up, so that the writer does not inherit SCHED_FIFO).
// rows: the rows the writer wrote.
template <class Run, class BeforeLoop>
AssemblySummary run_assembly(Run& run, StagedFile& trace, std::uint64_t& rows, CycleQpDump* dump,
                             BeforeLoop&& before_loop) {
  auto ring = std::make_unique<concerto::SpscRing<TraceRecord, 8192>>();
  // A run has a few dozen state changes; the writer prints them as they come.
  auto changes = std::make_unique<concerto::SpscRing<StateChange, 256>>();
  std::atomic<bool> running{true};
  std::thread writer([&] {
    TraceRecord r;
    StateChange c;
    char line[kRowCapacity];
    // Once a write failed the rest is drained unwritten (the file will not be published,
    // and the simulated run waits for the ring).
    const auto write = [&] {
      if (trace.write(std::string_view(line, format_row(r, line)))) ++rows;
    };
    for (;;) {
      while (changes->pop(c)) print_state_change(c);
      if (ring->pop(r)) {
        write();
      } else if (!running.load(std::memory_order_acquire)) {
        while (changes->pop(c)) print_state_change(c);
        if (!ring->pop(r)) break;
        write();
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
    const auto& report = run.controller().report();
    for (int a = 0; a < 2; ++a)
      if ((report.transitions >> a) & 1u)
        (void)changes->push({run.time(), a, run.record().state[static_cast<std::size_t>(a)],
                             report.event[static_cast<std::size_t>(a)],
                             report.faults ? concerto::control::fault_name(report.faults) : ""});
    if (dump != nullptr) dump->after_cycle(run.controller(), run.cycle() - 1);
  }
  running.store(false, std::memory_order_release);
  writer.join();
  if (changes->dropped() > 0)
    std::printf("(%zu state changes not printed: more than %zu waited for the writer)\n", changes->dropped(),
                changes->capacity());
  return run.summary();
}

// One cycle of the dump: its files written, or why they never came.
void write_qp_dump_cycle(const CycleQpDump& dump, std::size_t k, std::uint64_t cycles_run, const fs::path& out,
                         std::vector<std::string>& losses) {
  const CycleQpDump::Capture& capture = dump.capture(k);
  const std::string option = "--dump-qp " + std::to_string(capture.cycle) + ": ";
  switch (capture.outcome) {
    case CycleQpDump::Outcome::kPending:
      losses.push_back(option + "the run ended after " + std::to_string(cycles_run) + " cycles" +
                       (cycles_run > 0 ? " (0 to " + std::to_string(cycles_run - 1) + ")" : std::string()) +
                       ", so that cycle never ran and no QP was written");
      return;
    case CycleQpDump::Outcome::kNoQp:
      losses.push_back(option + "cycle " + std::to_string(capture.cycle) + " solved no QP (the controller's status: " +
                       concerto::control::to_string(capture.cycle_status) +
                       "; it starts once both wrench sensors are tared, after 100 ms), so none was written");
      return;
    case CycleQpDump::Outcome::kCaptured:
      for (std::string& loss : dump.write(k, out)) losses.push_back(std::move(loss));
      return;
  }
}

// The requested QP dump: each cycle's files written, or why they never came (a loss: they
// were asked for).
void write_qp_dump(const CycleQpDump& dump, std::uint64_t cycles_run, const fs::path& out,
                   std::vector<std::string>& losses) {
  for (std::size_t k = 0; k < dump.size(); ++k) write_qp_dump_cycle(dump, k, cycles_run, out, losses);
}

int run_cell(const Arguments& args) {
  OutputFolder folder;
  const OutputStatus locked = folder.acquire(args.out);
  if (locked == OutputStatus::kInUse) {
    std::fprintf(stderr, "concerto-demo: %s is in use by another concerto-demo (it holds %s): nothing run, nothing written\n",
                 args.out.string().c_str(), folder.lock_path().string().c_str());
    return kExitFolderInUse;
  }
  if (locked != OutputStatus::kOk) {
    std::fprintf(stderr, "concerto-demo: nothing run, the output folder is not usable: %s\n",
                 concerto::board::describe(locked, locked == OutputStatus::kNoFolder ? args.out : folder.lock_path(),
                                           folder.error_number())
                     .c_str());
    return kExitOutputLost;
  }
  // The new trace goes beside the old one, which stays whole until the new one is.
  StagedFile trace(args.out / "trace.csv");
  if (trace.open() != OutputStatus::kOk || !trace.write(trace_header())) {
    std::fprintf(stderr, "concerto-demo: nothing run, trace.csv cannot be written: %s\n", trace.describe().c_str());
    return kExitOutputLost;
  }
  // Every requested cycle's storage before the run: the loop only copies into it.
  std::unique_ptr<CycleQpDump> dump = args.dump_qp.empty() ? nullptr : std::make_unique<CycleQpDump>(args.dump_qp);

  AssemblySummary s;
  RunEnd end = RunEnd::kFinished;
  std::uint64_t rows = 0;
  std::uint64_t cycles_run = 0;
  double end_time = 0.0;
  std::uint64_t trace_drops = 0;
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
    flush_stdout();
    std::signal(SIGINT, on_interrupt);
    const char* reason = "";
    if (!run.start(reason)) {
      std::fprintf(stderr, "concerto-demo: %s\n", reason);
      return kExitRunIncomplete;
    }
    // The simulated controllers' threads and the writer stay at the normal policy: only
    // the control loop is real-time.
    s = run_assembly(run, trace, rows, dump.get(), [&] {
      const concerto::board::RealtimeResult rt = concerto::board::configure_realtime(args.realtime);
      if (!rt.warnings.empty()) std::printf("%s", rt.warnings.c_str());
    });
    run.finish();
    if (run.link_status() != concerto::fri::DualArmLinkStatus::kOk)
      std::printf("FRI link: %s\n", concerto::fri::to_string(run.link_status()));
    const std::string period_refusal = run.period_refusal();
    if (!period_refusal.empty())
      std::fprintf(stderr, "concerto-demo: refused to command: --period-ms %u: %s\n", args.period_ms, period_refusal.c_str());
    end = !period_refusal.empty() ? RunEnd::kPeriodRefused
                                  : run_end(run, s, run.link_status() == concerto::fri::DualArmLinkStatus::kOk);
    end_time = run.record().t;
    cycles_run = run.cycle();
    trace_drops = run.trace_drops();
    print_summary(s, end, end_time, args.options.duration);
    print_fri_report(run, options.real_controllers());
  } else {
    std::printf("concerto demo: dual-arm compressor assembly, %s, seed %llu\n",
                args.options.disturbance ? "pushes on the iiwa" : "no disturbance",
                static_cast<unsigned long long>(args.options.seed));
    flush_stdout();
    AssemblyOptions options = args.options;
    options.period_ns = 1'000'000LL * args.period_ms;  // the simulation's step: the controller's dt
    AssemblySimulation sim(options);
    s = run_assembly(sim, trace, rows, dump.get(), [] {});
    end = run_end(sim, s, true);
    end_time = sim.record().t;
    cycles_run = sim.cycle();
    print_summary(s, end, end_time, args.options.duration);
  }

  std::vector<std::string> losses;
  if (trace.commit() == OutputStatus::kOk) {
    std::printf("  trace: %s (%llu rows", trace.final_path().string().c_str(), static_cast<unsigned long long>(rows));
    if (trace_drops > 0)
      std::printf("; %llu cycles' rows dropped: the writer fell behind the real-time loop", static_cast<unsigned long long>(trace_drops));
    std::printf(")\n");
  } else {
    std::printf("  trace: NOT written (standard error says why)\n");
    losses.push_back("trace.csv not written: " + trace.describe() + "; the previous trace.csv, if any, is as it was");
  }
  if (dump) write_qp_dump(*dump, cycles_run, args.out, losses);
  if (trace.committed())
    render_figures(args.out, {figure_7(s, end_time), figure_8(s)}, losses);
  else
    std::printf("figures not drawn: no new trace (those in %s, if any, are the previous trace's)\n", args.out.string().c_str());

  for (const std::string& loss : losses) std::fprintf(stderr, "concerto-demo: %s\n", loss.c_str());
  if (!losses.empty()) return kExitOutputLost;
  const bool complete = end == RunEnd::kFinished || (end == RunEnd::kDurationReached && args.duration_given);
  return complete ? kExitDone : kExitRunIncomplete;
}

int main(int argc, char** argv) {
  Arguments args;
  if (const int r = parse(argc, argv, args); r != 0) return checked_exit(r == 1 ? kExitDone : kExitUsage);
  if (args.can) return checked_exit(run_can_arm());
  return checked_exit(run_cell(args));
}
