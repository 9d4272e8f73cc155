// concerto-demo run as a process in a folder of its own: it never loses data without
// saying so. Refused durations, a short run's summary, a requested QP dump that never came,
// a full disk (RLIMIT_FSIZE), a full standard output (/dev/full), a second demo on the same
// folder, gnuplot failing or absent, and one whole run with --duration 1e9 in bounded memory.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "concerto/io/hierarchical_qp_file.hpp"
#include "concerto/io/qp_file.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// How to start the demo: its arguments, its PATH (where it looks for gnuplot), a limit on
// the size of the files it writes (RLIMIT_FSIZE, with SIGXFSZ ignored so that a write past
// it fails with EFBIG as on a full disk), and where its standard output goes.
struct DemoLaunch {
  explicit DemoLaunch(std::vector<std::string> arguments) : args(std::move(arguments)) {}
  std::vector<std::string> args;
  std::string path_variable;               // "" keeps this process's PATH
  rlim_t file_size_limit = RLIM_INFINITY;  // bytes
  std::string stdout_target;               // "" a file read back into DemoRun::out
};

struct DemoRun {
  int exit_code = -1;  // -1 when it did not exit normally
  std::string out;
  std::string err;
  long max_rss_kb = 0;  // the child's peak resident memory (getrusage)
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& content) { std::ofstream(p, std::ios::binary) << content; }

std::size_t line_count(const fs::path& p) {
  const std::string text = read_file(p);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

bool gnuplot_installed() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

bool is_png(const fs::path& p) { return read_file(p).rfind("\x89PNG", 0) == 0; }

// Each test gets a fresh folder: the demo's --out is `folder/out`, its output files beside.
class DemoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The process id in the name: another build tree may run the same tests at once.
    root_ = fs::path(::testing::TempDir()) / ("concerto_demo_cli_" + std::to_string(getpid())) / info->name();
    fs::remove_all(root_);
    fs::create_directories(root_);
    out_ = root_ / "out";
  }
  void TearDown() override {  // a failed test's folder stays, to look at
    if (HasFailure()) return;
    fs::remove_all(root_);
    std::error_code ec;
    fs::remove(root_.parent_path(), ec);  // once empty
  }

  // A started demo: its pid and the folder of its stdout.txt and stderr.txt.
  struct Child {
    pid_t pid = -1;
    fs::path io_folder;
    bool stdout_captured = true;
  };

  // Starts the demo (fork and exec: the limit and the signal disposition are the child's
  // alone), its standard output and error into files in io_folder (root_ unless given).
  Child start(const DemoLaunch& launch, fs::path io_folder = {}) {
    if (io_folder.empty()) io_folder = root_;
    fs::create_directories(io_folder);
    Child child{-1, io_folder, launch.stdout_target.empty()};
    const std::string out_name = child.stdout_captured ? (io_folder / "stdout.txt").string() : launch.stdout_target;
    const std::string err_name = (io_folder / "stderr.txt").string();
    std::vector<std::string> argv_text{CONCERTO_DEMO_PATH};
    argv_text.insert(argv_text.end(), launch.args.begin(), launch.args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_text;
    for (char** e = environ; *e != nullptr; ++e)
      if (launch.path_variable.empty() || std::strncmp(*e, "PATH=", 5) != 0) env_text.emplace_back(*e);
    if (!launch.path_variable.empty()) env_text.push_back("PATH=" + launch.path_variable);
    std::vector<char*> envp;
    for (std::string& e : env_text) envp.push_back(e.data());
    envp.push_back(nullptr);
    child.pid = fork();
    if (child.pid == 0) {  // only async-signal-safe calls until exec
      const int out_fd = open(out_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err_fd = open(err_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out_fd < 0 || err_fd < 0 || dup2(out_fd, 1) < 0 || dup2(err_fd, 2) < 0) _exit(126);
      if (launch.file_size_limit != RLIM_INFINITY) {
        const rlimit limit{launch.file_size_limit, launch.file_size_limit};
        if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
        signal(SIGXFSZ, SIG_IGN);
      }
      execve(argv[0], argv.data(), envp.data());
      _exit(127);
    }
    return child;
  }

  static DemoRun wait_for(const Child& child) {
    DemoRun r;
    int status = 0;
    rusage usage{};
    if (wait4(child.pid, &status, 0, &usage) == child.pid && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    r.max_rss_kb = usage.ru_maxrss;
    if (child.stdout_captured) r.out = read_file(child.io_folder / "stdout.txt");
    r.err = read_file(child.io_folder / "stderr.txt");
    return r;
  }

  DemoRun run(const DemoLaunch& launch) { return wait_for(start(launch)); }
  DemoRun run(std::vector<std::string> args) {
    args.insert(args.end(), {"--out", out_.string()});
    return run(DemoLaunch{args});
  }

  fs::path root_;
  fs::path out_;
};

// Not finite, not above 0, not a number: refused before anything is written. 1e20 and inf
// were converted to a cycle count (undefined behaviour); inf and 1e400 (ERANGE) ran.
TEST_F(DemoCli, RefusesADurationThatIsNotAFiniteNumberAboveZero) {
  for (const char* bad : {"inf", "-inf", "nan", "1e400", "0", "-5", "abc", "5s", ""}) {
    SCOPED_TRACE(bad);
    const DemoRun r = run({"--duration", bad});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("--duration"));
    EXPECT_THAT(r.err, HasSubstr(std::string("'") + bad + "'"));
    EXPECT_FALSE(fs::exists(out_)) << "nothing is written for a refused run";
  }
}

// A run shorter than the assembly: it succeeds (the duration asked for was reached) and its
// summary says what did not happen; no negative or meaningless time, no empty plot.
TEST_F(DemoCli, AShortRunSucceedsAndSaysWhatDidNotHappen) {
  fs::create_directories(out_);
  write_file(out_ / "fig8_synchronization.png", "a previous run's figure");
  const DemoRun r = run({"--duration", "5"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("iiwa: NOT finished within the 5 s requested"));
  EXPECT_THAT(r.out, HasSubstr("lwr4: NOT finished within the 5 s requested"));
  EXPECT_THAT(r.out, HasSubstr("master-slave synchronization: did not happen"));
  EXPECT_THAT(r.out, HasSubstr("push 1: not reached"));
  EXPECT_THAT(r.out, HasSubstr("Fig. 8 not drawn"));
  EXPECT_THAT(r.out, Not(HasSubstr("-1.00")));
  EXPECT_THAT(r.out, Not(HasSubstr(" at 0.00 s")));
  EXPECT_THAT(r.out, HasSubstr("(5000 rows)"));
  EXPECT_EQ(line_count(out_ / "trace.csv"), 5001u);  // the header and one row per cycle
  EXPECT_FALSE(fs::exists(out_ / "trace.csv.partial"));
  EXPECT_FALSE(fs::exists(out_ / "fig8_synchronization.png")) << "the previous run's Fig. 8 is not this trace's";
  if (!gnuplot_installed()) GTEST_SKIP() << "gnuplot is not installed: Fig. 7 not checked";
  EXPECT_TRUE(is_png(out_ / "fig7_pre_pick.png")) << "the pre-pick began at 4.14 s: Fig. 7 shows its first 0.86 s";
  EXPECT_THAT(r.err, Not(HasSubstr("gnuplot")));
}

// --dump-qp N for a cycle the run never reached, or one that solved no QP: said, and a failure.
TEST_F(DemoCli, ARequestedQpDumpThatNeverCameIsAFailure) {
  const DemoRun past = run({"--duration", "0.3", "--dump-qp", "5000"});
  EXPECT_EQ(past.exit_code, 3);
  EXPECT_THAT(past.err, HasSubstr("--dump-qp 5000"));
  EXPECT_THAT(past.err, HasSubstr("300 cycles"));
  const DemoRun early = run({"--duration", "0.3", "--dump-qp", "5"});
  EXPECT_EQ(early.exit_code, 3);
  EXPECT_THAT(early.err, HasSubstr("cycle 5 solved no QP"));
  for (const auto& entry : fs::directory_iterator(out_))
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr("qp_cycle")));
  // A cycle the run solved: one file per priority level, each a QP the reader takes.
  const DemoRun solved = run({"--duration", "0.3", "--dump-qp", "200"});
  EXPECT_EQ(solved.exit_code, 0) << solved.err;
  for (const char* name : {"qp_cycle200_level1.txt", "qp_cycle200_level2.txt"}) {
    SCOPED_TRACE(name);
    EXPECT_THAT(solved.out, HasSubstr(name));
    const io::QpFileResult qp = io::read_qp_file(out_ / name);
    EXPECT_TRUE(qp.ok()) << qp.error;
    EXPECT_FALSE(fs::exists(out_ / (std::string(name) + ".partial")));
  }
}

// --dump-qp LIST: cycles and ranges, refused before anything runs when the list is not one
// (an empty item, a reversed range, not a number) or names more than 128 cycles.
TEST_F(DemoCli, RefusesADumpListThatIsNotOneOrTooLong) {
  for (const char* bad : {"0-128", "200,0-127", "5,,6", "6,", "7-3", "a", "3-", "-3", "1.5", ""}) {
    SCOPED_TRACE(bad);
    const DemoRun r = run({"--duration", "0.3", "--dump-qp", bad});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("--dump-qp"));
    EXPECT_THAT(r.err, HasSubstr(std::string("'") + bad + "'"));
    EXPECT_FALSE(fs::exists(out_)) << "nothing is written for a refused run";
  }
  const DemoRun too_many = run({"--duration", "0.3", "--dump-qp", "0-128"});
  EXPECT_THAT(too_many.err, HasSubstr("more than 128 distinct cycles"));
}

// --dump-qp LIST for cycles the run solved: per cycle its levels, its stack and its eTaSL QP,
// each read back by its reader; the stack file is the problem the levels came from (copied
// into a HierarchicalProblem, its sizes are the levels' own); a listed cycle past the run is
// still a loss, the others written.
TEST_F(DemoCli, DumpsEveryListedCycleAndSaysWhichNeverCame) {
  const DemoRun r = run({"--duration", "0.3", "--dump-qp", "250-252,200,251,5000"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--dump-qp 5000: the run ended after 300 cycles"));
  EXPECT_THAT(r.err, Not(HasSubstr("--dump-qp 200")));
  for (const int cycle : {200, 250, 251, 252}) {
    const std::string stem = "qp_cycle" + std::to_string(cycle);
    SCOPED_TRACE(stem);
    for (const std::string suffix : {"_level1.txt", "_level2.txt", "_etasl.txt"}) {
      const io::QpFileResult qp = io::read_qp_file(out_ / (stem + suffix));
      EXPECT_TRUE(qp.ok()) << qp.error;
      EXPECT_THAT(r.out, HasSubstr(stem + suffix));
    }
    const io::HierarchicalQpFileResult stack = io::read_hierarchical_qp_file(out_ / (stem + "_stack.txt"));
    ASSERT_TRUE(stack.ok()) << stack.error;
    EXPECT_THAT(r.out, HasSubstr(stem + "_stack.txt"));
    const io::QpFileResult level2 = io::read_qp_file(out_ / (stem + "_level2.txt"));
    const io::QpFileResult etasl = io::read_qp_file(out_ / (stem + "_etasl.txt"));
    ASSERT_TRUE(level2.ok() && etasl.ok());
    const io::HierarchicalQpData& d = *stack.data;
    const int n = d.variables();
    int below_first = 0;
    for (const int level : d.level) below_first += level >= 2 ? 1 : 0;
    // The levels' x is the stack's (its bounds the stack's); the eTaSL QP has a row per hard
    // and task row, and a slack per row below level 1.
    EXPECT_EQ(level2.data->lb.head(n), d.lb);
    EXPECT_EQ(level2.data->ub.head(n), d.ub);
    EXPECT_EQ(etasl.data->rows(), d.hard_rows() + d.task_rows());
    EXPECT_EQ(etasl.data->variables(), n + below_first);
    EXPECT_GT(below_first, 0);
    EXPECT_GT(d.regularization, 0.0);
  }
  EXPECT_FALSE(fs::exists(out_ / "qp_cycle201_stack.txt")) << "only the listed cycles";
}

// Writes that fail (EFBIG past RLIMIT_FSIZE, as ENOSPC on a full disk): no trace claimed,
// the previous trace as it was, a message that says what was lost, a failure exit.
TEST_F(DemoCli, AFullDiskLosesNoTraceSilently) {
  fs::create_directories(out_);
  write_file(out_ / "trace.csv", "the previous run's trace\n");
  DemoLaunch launch{{"--duration", "2", "--no-disturbance", "--out", out_.string()}};
  launch.file_size_limit = 64 * 1024;  // the 2 s trace is about 780 kB
  const DemoRun r = run(launch);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("trace.csv not written"));
  EXPECT_THAT(r.err, HasSubstr(std::strerror(EFBIG)));
  EXPECT_THAT(r.out, Not(HasSubstr("rows)")));
  EXPECT_EQ(read_file(out_ / "trace.csv").substr(0, 80), "the previous run's trace\n");
  EXPECT_FALSE(fs::exists(out_ / "trace.csv.partial"));
  EXPECT_FALSE(fs::exists(out_ / "fig7_pre_pick.png"));
}

// The summary itself lost (standard output on a full device): a message and a failure exit.
TEST_F(DemoCli, AFullStandardOutputIsAFailure) {
  DemoLaunch launch{{"--duration", "0.2", "--out", out_.string()}};
  launch.stdout_target = "/dev/full";
  const DemoRun r = run(launch);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("standard output"));
  EXPECT_THAT(r.err, HasSubstr(std::strerror(ENOSPC)));
}

// A second demo on a folder another one is writing: refused at once, naming the folder,
// the first one's files untouched (its trace is written beside trace.csv until it is whole).
TEST_F(DemoCli, ASecondDemoOnTheSameFolderIsRefused) {
  fs::create_directories(out_);
  write_file(out_ / "trace.csv", "the previous run's trace\n");
  const Child first = start(DemoLaunch{{"--duration", "10", "--no-disturbance", "--out", out_.string()}}, root_ / "first");
  // Stopped once it runs (its first line is printed after it holds the folder), so that
  // the second one certainly meets it: 10 s of simulated time leave it a second of CPU
  // time or more to be caught in.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (read_file(first.io_folder / "stdout.txt").find("concerto demo:") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(first.pid, SIGSTOP), 0);
  int stopped = 0;
  ASSERT_EQ(waitpid(first.pid, &stopped, WUNTRACED), first.pid);
  ASSERT_TRUE(WIFSTOPPED(stopped)) << "the first demo ended before it was stopped (a host too slow for this test)";
  EXPECT_EQ(read_file(out_ / "trace.csv").substr(0, 80), "the previous run's trace\n")
      << "not truncated while the new one is written";

  const DemoRun second =
      wait_for(start(DemoLaunch{{"--duration", "3", "--no-disturbance", "--out", out_.string()}}, root_ / "second"));
  EXPECT_EQ(second.exit_code, 4) << second.out << second.err;
  EXPECT_THAT(second.err, HasSubstr(out_.string()));
  EXPECT_THAT(second.err, HasSubstr("in use"));
  EXPECT_THAT(second.out, Not(HasSubstr("summary")));

  ASSERT_EQ(kill(first.pid, SIGCONT), 0);
  const DemoRun r = wait_for(first);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("(10000 rows)"));
  EXPECT_EQ(line_count(out_ / "trace.csv"), 10001u);
}

// gnuplot that fails: its exit status reported, the figure not claimed, a failure exit.
TEST_F(DemoCli, GnuplotFailingIsReported) {
  const fs::path bin = root_ / "bin";
  fs::create_directories(bin);
  write_file(bin / "gnuplot", "#!/bin/sh\necho 'gnuplot: broken' >&2\nexit 3\n");
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  DemoLaunch launch{{"--duration", "4.5", "--no-disturbance", "--out", out_.string()}};
  launch.path_variable = bin.string();
  const DemoRun r = run(launch);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("fig7_pre_pick.png not written"));
  EXPECT_THAT(r.err, HasSubstr("gnuplot exited with status 3"));
  EXPECT_FALSE(fs::exists(out_ / "fig7_pre_pick.png"));
  EXPECT_EQ(line_count(out_ / "trace.csv"), 4501u) << "the trace itself was written";
}

// --duration is "at most": 1e9 runs the assembly to its end (both arms finished after about
// 48 s of simulated time without the pushes) in memory that does not depend on it, and replaces the previous
// trace only once the new one is whole. Without gnuplot on PATH the figures are said to be
// not drawn, and that is not a failure.
TEST_F(DemoCli, AHugeDurationRunsToTheEndInBoundedMemory) {
  fs::create_directories(out_);
  write_file(out_ / "trace.csv", "the previous run's trace\n");
  const fs::path empty_bin = root_ / "bin";
  fs::create_directories(empty_bin);
  DemoLaunch launch{{"--duration", "1e9", "--no-disturbance", "--out", out_.string()}};
  launch.path_variable = empty_bin.string();
  const DemoRun r = run(launch);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("iiwa: finished at"));
  EXPECT_THAT(r.out, HasSubstr("lwr4: finished at"));
  EXPECT_THAT(r.out, HasSubstr("gnuplot is not installed"));
  EXPECT_THAT(r.out, HasSubstr("run: both arms finished"));
  // Ended by the arms (the LWR4 finishes last, at 48.25 s without the pushes), long before
  // even the default 120 s: the trace's last row has both arms finished.
  const std::string trace = read_file(out_ / "trace.csv");
  const std::size_t rows = line_count(out_ / "trace.csv") - 1;
  EXPECT_GT(rows, 40'000u);
  EXPECT_LT(rows, 120'000u);
  EXPECT_THAT(r.out, HasSubstr("(" + std::to_string(rows) + " rows)"));
  const std::size_t last_row = trace.rfind('\n', trace.size() - 2) + 1;
  EXPECT_THAT(trace.substr(last_row, 40), HasSubstr(",finished,finished,"));
  EXPECT_FALSE(fs::exists(out_ / "fig7_pre_pick.png"));
  // The ring (8192 records of 0.3 kB), the controller and the recorder's histograms: 7.5 MB
  // measured, for a 5 s run as for this one, where keeping every cycle of 1e9 s would take
  // terabytes (ASan's shadow memory aside).
  if (counter_backend() != CounterBackend::kSanitizerHooks) {
    EXPECT_LT(r.max_rss_kb, 64 * 1024) << "peak resident memory (kB)";
  }
}

}  // namespace
}  // namespace concerto::test
