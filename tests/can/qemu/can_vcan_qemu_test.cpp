// The real-kernel CAN test of issue 7, host side: boots the QEMU guest once (run_vcan_guest.sh:
// Debian's kernel with vcan, can-dev, can and can-raw, the static vcan_guest, candump) and
// asserts on what crossed vcan0 as candump recorded it (identifiers, SYNC count, the SDO
// configuration bytes, PDO payloads, heartbeats, the EMCY) and on the guest's exit statuses.
// The expected wire contents come from CANOPEN.md and the plan in vcan_plan.hpp, not from
// the port's encoders. Skipped, saying why, only where QEMU cannot run at all.
#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vcan_plan.hpp"

namespace concerto::socketcan {
namespace {

namespace plan = vcan_plan;

struct Frame {
  std::uint32_t id = 0;
  std::vector<std::uint8_t> data;
  std::string line;  // as candump printed it, for messages
};

struct GuestRun {
  bool skipped = false;
  std::string skip_reason;
  std::string error;  // why the guest did not run to its end; empty when it did
  std::string console;
  std::map<std::string, int> results;              // CONCERTO_RESULT <step> <status>
  std::map<std::string, std::string> reports;      // guest: <key> <value>
  std::vector<std::string> guest_failures;         // FAIL: lines
  std::vector<Frame> trace;                        // candump -L lines in order
  std::vector<std::string> trace_other;            // anything else candump printed (DROPCOUNT)

  [[nodiscard]] unsigned long long number(const std::string& key) const {
    const auto it = reports.find(key);
    return it == reports.end() ? ~0ull : std::stoull(it->second);
  }
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
    out.push_back(line);
  }
  return out;
}

// "(1734240000.123456) vcan0 205#0F00A0860100": identifier and data in hex; an 8-digit
// identifier is an extended frame, "R" for data a remote request (flags as in can_id).
bool parse_candump_line(const std::string& line, Frame& f) {
  const std::size_t space = line.rfind(' ');
  if (line.empty() || line[0] != '(' || space == std::string::npos) return false;
  const std::string body = line.substr(space + 1);
  const std::size_t hash = body.find('#');
  if (hash == std::string::npos || hash == 0) return false;
  f.id = static_cast<std::uint32_t>(std::stoul(body.substr(0, hash), nullptr, 16));
  if (hash == 8) f.id |= 0x80000000u;
  std::string hex = body.substr(hash + 1);
  if (!hex.empty() && hex[0] == 'R') {
    f.id |= 0x40000000u;
    hex.clear();
  }
  if (hex.size() % 2 != 0) return false;
  f.data.clear();
  for (std::size_t i = 0; i < hex.size(); i += 2)
    f.data.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  f.line = line;
  return true;
}

GuestRun boot_guest() {
  GuestRun run;
  const std::string work = CONCERTO_VCAN_WORK_DIR;
  const std::string command = std::string("sh '") + CONCERTO_VCAN_SCRIPT + "' '" + CONCERTO_VCAN_GUEST + "' '" +
                              CONCERTO_VCAN_INIT + "' '" + work + "' > '" + work + ".log' 2>&1";
  std::fprintf(stderr, "booting the guest: %s\n", command.c_str());
  const int raw = std::system(command.c_str());
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  const std::string log = read_file(work + ".log");
  std::fprintf(stderr, "%s", log.c_str());
  if (status == 77) {
    run.skipped = true;
    run.skip_reason = read_file(work + "/skip_reason");
    return run;
  }
  run.console = read_file(work + "/console.log");
  if (status != 0) run.error = "run_vcan_guest.sh failed (status " + std::to_string(status) + "): " + log;

  for (const std::string& line : lines_of(run.console)) {
    std::istringstream s(line);
    std::string tag, key, value;
    s >> tag >> key >> value;
    if (tag == "CONCERTO_RESULT" && !key.empty() && !value.empty()) run.results[key] = std::stoi(value);
    else if (tag == "guest:" && !key.empty()) run.reports[key] = value;
    else if (tag == "FAIL:") run.guest_failures.push_back(line);
  }
  bool inside = false;
  for (const std::string& line : lines_of(read_file(work + "/trace.log"))) {
    if (line == "CONCERTO_TRACE_BEGIN") inside = true;
    else if (line == "CONCERTO_TRACE_END") inside = false;
    else if (inside && !line.empty()) {
      Frame f;
      if (parse_candump_line(line, f)) run.trace.push_back(f);
      else run.trace_other.push_back(line);
    }
  }
  return run;
}

const GuestRun& guest() {
  static const GuestRun run = boot_guest();  // one boot for every test of this binary
  return run;
}

std::uint16_t u16_at(const Frame& f, std::size_t at) {
  return static_cast<std::uint16_t>(f.data[at] | (f.data[at + 1] << 8));
}
std::int32_t i32_at(const Frame& f, std::size_t at) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(f.data[at]) | (static_cast<std::uint32_t>(f.data[at + 1]) << 8) |
                                   (static_cast<std::uint32_t>(f.data[at + 2]) << 16) |
                                   (static_cast<std::uint32_t>(f.data[at + 3]) << 24));
}

constexpr std::uint32_t kNmt = 0x000, kSync = 0x080;
constexpr std::uint32_t kEmcy = 0x080 + plan::kNode, kTpdo1 = 0x180 + plan::kNode, kRpdo1 = 0x200 + plan::kNode;
constexpr std::uint32_t kSdoResponse = 0x580 + plan::kNode, kSdoRequest = 0x600 + plan::kNode;
constexpr std::uint32_t kHeartbeat = 0x700 + plan::kNode;

// The frames between one SYNC and the next: the SYNC window.
struct Window {
  std::vector<const Frame*> frames;
  const Frame* rpdo = nullptr;
  const Frame* tpdo = nullptr;
  int rpdos = 0, tpdos = 0;
};

std::vector<Window> windows_of(const std::vector<Frame>& trace) {
  std::vector<Window> w;
  for (const Frame& f : trace) {
    if (f.id == kSync) w.emplace_back();
    if (w.empty()) continue;
    w.back().frames.push_back(&f);
    if (f.id == kRpdo1) {
      w.back().rpdo = &f;
      ++w.back().rpdos;
    }
    if (f.id == kTpdo1) {
      w.back().tpdo = &f;
      ++w.back().tpdos;
    }
  }
  return w;
}

// Consecutive runs of one value: (value, index of the first window of the run).
template <class T>
std::vector<std::pair<T, std::size_t>> runs_of(const std::vector<T>& v) {
  std::vector<std::pair<T, std::size_t>> r;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (r.empty() || r.back().first != v[i]) r.emplace_back(v[i], i);
  return r;
}

class CanVcanQemu : public ::testing::Test {
 protected:
  void SetUp() override {
    const GuestRun& run = guest();
    if (run.skipped) GTEST_SKIP() << "QEMU cannot run here: " << run.skip_reason;
    ASSERT_TRUE(run.error.empty()) << run.error << "\nconsole:\n" << run.console;
    ASSERT_FALSE(run.trace.empty()) << "candump recorded nothing\nconsole:\n" << run.console;
  }
  const GuestRun& run_ = guest();
};

TEST_F(CanVcanQemu, EveryGuestStepSucceeded) {
  for (const char* step : {"insmod-can-dev", "insmod-vcan", "insmod-can", "insmod-can-raw", "vcan0", "canopen",
                           "candump", "linkdown", "overflow"}) {
    const auto it = run_.results.find(step);
    ASSERT_NE(it, run_.results.end()) << "no result for " << step << "\nconsole:\n" << run_.console;
    EXPECT_EQ(it->second, 0) << step << " exited " << it->second;
  }
  EXPECT_EQ(run_.results.at("candump-ready"), 1) << "candump's socket never appeared in /proc/net/can/rcvlist_all";
  for (const std::string& f : run_.guest_failures) ADD_FAILURE() << "guest: " << f;
  EXPECT_EQ(run_.reports.at("canopen"), "ok");
  EXPECT_EQ(run_.reports.at("linkdown"), "ok");
  EXPECT_EQ(run_.reports.at("overflow"), "ok");
}

TEST_F(CanVcanQemu, TraceIsCompleteAndCarriesOnlyTheNodesObjects) {
  EXPECT_TRUE(run_.trace_other.empty()) << "candump printed " << run_.trace_other.front();  // DROPCOUNT: frames lost
  // Everything the three sockets sent, and nothing else, crossed vcan0.
  EXPECT_EQ(run_.number("stranger_frames_sent"), 3u);
  EXPECT_EQ(run_.trace.size(), run_.number("master_frames_sent") + run_.number("drive_frames_sent") +
                                   run_.number("stranger_frames_sent"));
  const std::vector<std::uint32_t> allowed = {kNmt,       kSync,        kEmcy,       kTpdo1,
                                              kRpdo1,     kSdoResponse, kSdoRequest, kHeartbeat,
                                              plan::kStrangerOtherNode, plan::kStrangerExtended,
                                              plan::kStrangerRemote};
  std::map<std::uint32_t, int> seen;
  for (const Frame& f : run_.trace) {
    ++seen[f.id];
    EXPECT_NE(std::find(allowed.begin(), allowed.end(), f.id), allowed.end()) << "unexpected frame " << f.line;
  }
  for (std::uint32_t id : allowed) EXPECT_GT(seen[id], 0) << "no frame with id 0x" << std::hex << id;
  for (std::uint32_t id : {plan::kStrangerOtherNode, plan::kStrangerExtended, plan::kStrangerRemote})
    EXPECT_EQ(seen[id], 1) << "id 0x" << std::hex << id;
}

// The third socket's frames were on the bus (above) but the master's socket never got them:
// the guest counted its receptions equal to the drive's sends, and the master counted no
// unknown frame; here, that they are where the plan put them, during the hold.
TEST_F(CanVcanQemu, FramesTheMastersFilterMustDropCrossedTheBusDuringTheHold) {
  const std::vector<Window> w = windows_of(run_.trace);
  int found = 0;
  for (const Window& x : w)
    for (const Frame* f : x.frames)
      if (f->id == plan::kStrangerOtherNode || f->id == plan::kStrangerExtended || f->id == plan::kStrangerRemote) {
        ++found;
        EXPECT_EQ(i32_at(*x.rpdo, 2), plan::kFinalCounts) << f->line;
        EXPECT_EQ(f->data.size(), f->id == plan::kStrangerRemote ? 0u : 8u) << f->line;
      }
  EXPECT_EQ(found, 3);
  EXPECT_EQ(run_.number("master_frames_received"), run_.number("drive_frames_sent"));
  EXPECT_EQ(run_.number("stranger_frames_received"), 0u);
}

TEST_F(CanVcanQemu, NmtResetsCommunicationBootsThenStarts) {
  std::vector<std::size_t> nmt;
  for (std::size_t i = 0; i < run_.trace.size(); ++i)
    if (run_.trace[i].id == kNmt) nmt.push_back(i);
  ASSERT_EQ(nmt.size(), 2u);
  EXPECT_EQ(run_.trace[nmt[0]].data, (std::vector<std::uint8_t>{0x82, plan::kNode}));  // reset communication
  EXPECT_EQ(run_.trace[nmt[1]].data, (std::vector<std::uint8_t>{0x01, plan::kNode}));  // start
  EXPECT_EQ(nmt[0], 0u) << "the reset is the first frame on the bus";
  // The boot-up follows the reset and precedes the first SDO; the start follows the last
  // SDO answer and precedes the first SYNC.
  std::size_t boot = 0, first_sdo = 0, last_sdo = 0, first_sync = 0;
  for (std::size_t i = run_.trace.size(); i-- > 0;) {
    const Frame& f = run_.trace[i];
    if (f.id == kHeartbeat && f.data == std::vector<std::uint8_t>{0x00}) boot = i;
    if (f.id == kSdoRequest) first_sdo = i;
    if (f.id == kSync) first_sync = i;
  }
  for (std::size_t i = 0; i < run_.trace.size(); ++i)
    if (run_.trace[i].id == kSdoResponse) last_sdo = i;
  EXPECT_GT(boot, nmt[0]);
  EXPECT_LT(boot, first_sdo);
  EXPECT_GT(nmt[1], last_sdo);
  EXPECT_LT(nmt[1], first_sync);
}

// The start-up SDOs byte for byte: 0x1000 read, PDOs 2..4 off, the remapping sequence of
// CANOPEN.md for RPDO1 (controlword, target position) and TPDO1 (statusword, position
// actual, torque actual), mode 8, 0x1006 = 1000 us, 0x60C2 = 1 * 10^-3 s, 0x1017 = 10 ms.
TEST_F(CanVcanQemu, SdoConfigurationIsTheRemappingSequenceOfCanopenMd) {
  struct Request {
    std::uint8_t command;
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;
  };
  const std::uint32_t off = 0x80000000u, n = plan::kNode;
  const std::vector<Request> expected = {
      {0x40, 0x1000, 0, 0},
      {0x23, 0x1401, 1, off | (0x300 + n)}, {0x23, 0x1801, 1, off | (0x280 + n)},
      {0x23, 0x1402, 1, off | (0x400 + n)}, {0x23, 0x1802, 1, off | (0x380 + n)},
      {0x23, 0x1403, 1, off | (0x500 + n)}, {0x23, 0x1803, 1, off | (0x480 + n)},
      {0x23, 0x1400, 1, off | (0x200 + n)}, {0x2F, 0x1600, 0, 0},
      {0x23, 0x1600, 1, 0x60400010},        {0x23, 0x1600, 2, 0x607A0020},
      {0x2F, 0x1600, 0, 2},                 {0x2F, 0x1400, 2, 1},
      {0x23, 0x1400, 1, 0x200 + n},
      {0x23, 0x1800, 1, off | (0x180 + n)}, {0x2F, 0x1A00, 0, 0},
      {0x23, 0x1A00, 1, 0x60410010},        {0x23, 0x1A00, 2, 0x60640020},
      {0x23, 0x1A00, 3, 0x60770010},        {0x2F, 0x1A00, 0, 3},
      {0x2F, 0x1800, 2, 1},                 {0x23, 0x1800, 1, 0x180 + n},
      {0x2F, 0x6060, 0, 8},                 {0x23, 0x1006, 0, 1000},
      {0x2F, 0x60C2, 1, 1},                 {0x2F, 0x60C2, 2, 0xFD /* -3 */},
      {0x2B, 0x1017, 0, 10},
  };
  std::vector<const Frame*> requests, responses, order;
  for (const Frame& f : run_.trace) {
    if (f.id == kSdoRequest) requests.push_back(&f);
    if (f.id == kSdoResponse) responses.push_back(&f);
    if (f.id == kSdoRequest || f.id == kSdoResponse) order.push_back(&f);
  }
  ASSERT_EQ(requests.size(), expected.size());
  ASSERT_EQ(responses.size(), expected.size());
  EXPECT_EQ(run_.number("drive_sdo_requests"), expected.size());
  for (std::size_t i = 0; i < order.size(); ++i)  // one transfer at a time: request, answer, request...
    EXPECT_EQ(order[i]->id, i % 2 == 0 ? kSdoRequest : kSdoResponse) << order[i]->line;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Request& e = expected[i];
    const Frame& q = *requests[i];
    const Frame& r = *responses[i];
    ASSERT_EQ(q.data.size(), 8u) << q.line;
    ASSERT_EQ(r.data.size(), 8u) << r.line;
    EXPECT_EQ(q.data[0], e.command) << "request " << i << ": " << q.line;
    EXPECT_EQ(u16_at(q, 1), e.index) << "request " << i << ": " << q.line;
    EXPECT_EQ(q.data[3], e.sub) << "request " << i << ": " << q.line;
    EXPECT_EQ(static_cast<std::uint32_t>(i32_at(q, 4)), e.value) << "request " << i << ": " << q.line;
    EXPECT_EQ(u16_at(r, 1), e.index) << "response " << i << ": " << r.line;
    EXPECT_EQ(r.data[3], e.sub) << "response " << i << ": " << r.line;
    if (i == 0) {  // read reply, 4 bytes: device type 0x00020192 (profile 402, servo)
      EXPECT_EQ(r.data[0], 0x43) << r.line;
      EXPECT_EQ(static_cast<std::uint32_t>(i32_at(r, 4)), 0x00020192u) << r.line;
    } else {
      EXPECT_EQ(r.data[0], 0x60) << "write " << i << " not confirmed: " << r.line;
    }
  }
}

TEST_F(CanVcanQemu, SyncCountMatchesBothSidesAndThePlan) {
  std::size_t syncs = 0;
  for (const Frame& f : run_.trace) {
    if (f.id != kSync) continue;
    ++syncs;
    EXPECT_TRUE(f.data.empty()) << "SYNC without counter expected: " << f.line;
  }
  EXPECT_EQ(syncs, run_.number("master_syncs"));
  EXPECT_EQ(syncs, run_.number("drive_syncs"));
  // Ramp and hold, plus at least the 3 enable steps and 3 disable steps of CiA 402.
  EXPECT_GE(syncs, static_cast<std::size_t>(plan::kRampCycles + plan::kHoldCycles + 6));
  // And not far more: enabling and disabling take a few cycles each, not tens.
  EXPECT_LE(syncs, static_cast<std::size_t>(plan::kRampCycles + plan::kHoldCycles + 40));
}

TEST_F(CanVcanQemu, EverySyncWindowCarriesOneRpdoThenOneTpdo) {
  const std::vector<Window> w = windows_of(run_.trace);
  ASSERT_FALSE(w.empty());
  for (const Frame& f : run_.trace) {  // no process data before the first SYNC
    if (f.id == kSync) break;
    EXPECT_NE(f.id, kRpdo1) << f.line;
    EXPECT_NE(f.id, kTpdo1) << f.line;
  }
  for (std::size_t k = 0; k < w.size(); ++k) {
    ASSERT_EQ(w[k].rpdos, 1) << "window " << k;
    ASSERT_EQ(w[k].tpdos, 1) << "window " << k;
    // SYNC, then the master's RPDO in the same send, then the drive's answer to the SYNC.
    EXPECT_EQ(w[k].frames[1], w[k].rpdo) << "window " << k << ": " << w[k].frames[1]->line;
    EXPECT_EQ(w[k].rpdo->data.size(), 6u) << w[k].rpdo->line;  // controlword + target position
    EXPECT_EQ(w[k].tpdo->data.size(), 8u) << w[k].tpdo->line;  // statusword + position + torque
    EXPECT_LT(std::find(w[k].frames.begin(), w[k].frames.end(), w[k].rpdo),
              std::find(w[k].frames.begin(), w[k].frames.end(), w[k].tpdo));
  }
}

// The controlwords walk CiA 402's enable (shutdown, switch on, enable operation) and disable
// (disable operation, shutdown, disable voltage) sequences; each state the drive reports
// follows one SYNC after the controlword that asked for it (synchronous RPDO: it takes
// effect at the next SYNC, and the TPDO answering that SYNC shows it).
TEST_F(CanVcanQemu, ControlwordsAndStatuswordsWalkEnableAndDisable) {
  const std::vector<Window> w = windows_of(run_.trace);
  std::vector<std::uint16_t> cw, state;
  for (const Window& x : w) {
    cw.push_back(u16_at(*x.rpdo, 0));
    state.push_back(static_cast<std::uint16_t>(u16_at(*x.tpdo, 0) & 0x6F));  // CANOPEN.md masks
  }
  const auto cw_runs = runs_of(cw);
  const auto state_runs = runs_of(state);
  std::vector<std::uint16_t> cw_values, state_values;
  for (const auto& r : cw_runs) cw_values.push_back(r.first);
  for (const auto& r : state_runs) state_values.push_back(r.first);
  EXPECT_EQ(cw_values, (std::vector<std::uint16_t>{0x00, 0x06, 0x07, 0x0F, 0x07, 0x06, 0x00}));
  // switch on disabled, ready to switch on, switched on, operation enabled, and back.
  EXPECT_EQ(state_values, (std::vector<std::uint16_t>{0x40, 0x21, 0x23, 0x27, 0x23, 0x21, 0x40}));
  ASSERT_EQ(cw_runs.size(), state_runs.size());
  for (std::size_t i = 1; i < cw_runs.size(); ++i)
    EXPECT_EQ(state_runs[i].second, cw_runs[i].second + 1)
        << "controlword 0x" << std::hex << cw_runs[i].first << " in window " << std::dec << cw_runs[i].second;
  // Enabled for the whole ramp and hold.
  EXPECT_GE(cw_runs[4].second - cw_runs[3].second, static_cast<std::size_t>(plan::kRampCycles + plan::kHoldCycles));
}

TEST_F(CanVcanQemu, TargetPositionsFollowThePlannedRamp) {
  const std::vector<Window> w = windows_of(run_.trace);
  std::vector<std::int32_t> enabled_targets;
  for (const Window& x : w) {
    const std::int32_t target = i32_at(*x.rpdo, 2);
    if (u16_at(*x.rpdo, 0) == 0x0F) {
      enabled_targets.push_back(target);
    } else {
      // Not enabled: the master sends where the joint is (nothing before its first TPDO),
      // so enabling starts without a jump.
      EXPECT_TRUE(target == 0 || target == plan::kInitialCounts || target == plan::kFinalCounts) << x.rpdo->line;
    }
  }
  const auto runs = runs_of(enabled_targets);
  // The start plateau, one window per ramp step, the end plateau.
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(plan::kRampCycles + 1));
  EXPECT_EQ(runs.front().first, plan::kInitialCounts);
  for (std::size_t k = 1; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].first, plan::kInitialCounts + static_cast<std::int32_t>(k) * plan::kRampCountsPerCycle);
    if (k + 1 < runs.size()) {
      EXPECT_EQ(runs[k + 1].second - runs[k].second, 1u) << "ramp step " << k;
    }
  }
  EXPECT_EQ(runs.back().first, plan::kFinalCounts);
  EXPECT_GE(enabled_targets.size() - runs.back().second, static_cast<std::size_t>(plan::kHoldCycles));
}

// Stated before the run: the simulated drive follows with a 4 ms first-order lag updated
// once per 1 ms SYNC, a = 1 - exp(-1/4) = 0.221; on a ramp of 250 counts per cycle it
// trails its applied target by 250 (1 - a) / a = 880 counts, and the TPDO of a window
// answers the RPDO of the window before, one more step: ~1130 counts behind the RPDO of
// the same window at the ramp's end. Accepted 700..1600. After the 100-cycle hold it is at
// the end count exactly.
TEST_F(CanVcanQemu, PositionActualTracksTheRampWithItsLag) {
  const std::vector<Window> w = windows_of(run_.trace);
  std::int32_t previous = i32_at(*w.front().tpdo, 2);
  EXPECT_EQ(previous, plan::kInitialCounts);
  std::int32_t worst_lag = 0;
  for (const Window& x : w) {
    const std::int32_t position = i32_at(*x.tpdo, 2);
    EXPECT_GE(position, previous) << "position actual went back: " << x.tpdo->line;
    previous = position;
    EXPECT_EQ(u16_at(*x.tpdo, 6), 0) << "torque actual is zero in position mode: " << x.tpdo->line;
    const std::int32_t target = i32_at(*x.rpdo, 2);
    if (u16_at(*x.rpdo, 0) == 0x0F && target == plan::kFinalCounts && worst_lag == 0) worst_lag = target - position;
  }
  EXPECT_GE(worst_lag, 700);
  EXPECT_LE(worst_lag, 1600);
  EXPECT_EQ(i32_at(*w.back().tpdo, 2), plan::kFinalCounts);
}

TEST_F(CanVcanQemu, HeartbeatsBootUpThenReportTheNmtState) {
  std::vector<const Frame*> beats;
  for (const Frame& f : run_.trace)
    if (f.id == kHeartbeat) beats.push_back(&f);
  ASSERT_FALSE(beats.empty());
  EXPECT_EQ(beats.front()->data, std::vector<std::uint8_t>{0x00}) << "the first is the boot-up";
  for (const Frame* b : beats) {
    ASSERT_EQ(b->data.size(), 1u) << b->line;
    EXPECT_TRUE(b->data[0] == 0x00 || b->data[0] == 0x7F || b->data[0] == 0x05) << b->line;
  }
  // Once SYNCs flow the node is operational and beats every 10 ms: one per 10 windows.
  const std::vector<Window> w = windows_of(run_.trace);
  std::size_t operational = 0;
  for (const Window& x : w)
    for (const Frame* f : x.frames)
      if (f->id == kHeartbeat) {
        EXPECT_EQ(f->data[0], 0x05) << f->line;
        ++operational;
      }
  EXPECT_GE(operational + 1, w.size() / 10);
  EXPECT_LE(operational, w.size() / 10 + 1);
}

TEST_F(CanVcanQemu, TheEmergencyCrossedTheBusDuringTheHold) {
  const std::vector<Window> w = windows_of(run_.trace);
  int count = 0;
  for (const Window& x : w)
    for (const Frame* f : x.frames)
      if (f->id == kEmcy) {
        ++count;
        EXPECT_EQ(f->data, (std::vector<std::uint8_t>{static_cast<std::uint8_t>(plan::kEmcyCode & 0xFF),
                                                      static_cast<std::uint8_t>(plan::kEmcyCode >> 8),
                                                      plan::kEmcyRegister, 0, 0, 0, 0, 0}))
            << f->line;
        EXPECT_EQ(u16_at(*x.rpdo, 0), 0x0F);
        EXPECT_EQ(i32_at(*x.rpdo, 2), plan::kFinalCounts) << "sent in the hold";
      }
  EXPECT_EQ(count, 1);
}

TEST_F(CanVcanQemu, LinkDownGivesEnetdownAndTheSocketsRecover) {
  EXPECT_EQ(run_.number("linkdown_a_network_down"), 1u);
  EXPECT_EQ(run_.number("linkdown_a_tx_dropped"), 1u);
  EXPECT_EQ(run_.number("linkdown_a_frames_sent"), 1u);  // the one after the link came back
  EXPECT_EQ(run_.number("linkdown_b_network_down"), 1u);
  EXPECT_EQ(run_.number("linkdown_b_frames_received"), 1u);
  // The probe frame was sent after candump stopped: it is not in the trace.
  for (const Frame& f : run_.trace) EXPECT_NE(f.id, plan::kLinkProbeId) << f.line;
}

// SO_RXQ_OVFL on the real kernel: a socket left undrained under 2000 frames keeps what its
// queue holds, and once one more frame arrives after the drain the transport counts the
// rest from the kernel's running total, exactly.
TEST_F(CanVcanQemu, ReceiveOverflowIsCountedExactly) {
  EXPECT_EQ(run_.number("overflow_sent"), 2001u);
  const unsigned long long received = run_.number("overflow_received");
  EXPECT_GT(received, 1u);
  EXPECT_LT(received, 2000u) << "the queue did not overflow: the check proves nothing";
  EXPECT_EQ(received + run_.number("overflow_rx_overflow"), 2001u);
}

}  // namespace
}  // namespace concerto::socketcan
