// concerto-kin: prints the flange pose and the geometric Jacobian of a chain file at given
// joint positions, for checking robot descriptions against other tools. Not RT.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "concerto/io/chain_file.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"

namespace {

// The largest joint count the tool handles (the kinematics' capacity).
constexpr int kMaxDof = 16;

// Exit codes: 0 success, 1 the chain file or its kinematics failed, 2 a usage error.
constexpr int kExitChainError = 1;
constexpr int kExitUsage = 2;

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: concerto-kin CHAIN_FILE q1 ... qn\n"
               "       concerto-kin --robot NAME q1 ... qn\n"
               "       concerto-kin --help\n"
               "\n"
               "Forward kinematics of the serial chain in CHAIN_FILE (the chain-table format of\n"
               "refdata/kinematics/*.chain: rows `name type x y z roll pitch yaw axis_x axis_y\n"
               "axis_z lower upper velocity`, URDF convention) at joint positions q1..qn, one per\n"
               "moving joint in chain order (rad for revolute/continuous, m for prismatic;\n"
               "n must equal the chain's moving-joint count, at most %d; limits are not checked).\n"
               "--robot NAME uses a description built into concerto instead of a file: iiwa14\n"
               "(KUKA LBR iiwa 14 R820, base to flange) or lwr4 (KUKA LWR4+, base to flange).\n"
               "\n"
               "Output on stdout, 10 lines, numbers separated by one space, each printed with\n"
               "%%.17g (17 significant digits, enough to read back the exact double):\n"
               "  lines 1-4   the flange pose T (4x4, row-major): T = [R p; 0 0 0 1], R the flange\n"
               "              axes and p the flange origin in base coordinates (m);\n"
               "  lines 5-10  the 6 x n geometric Jacobian J, one row per line in the order\n"
               "              vx vy vz wx wy wz: [v; w] = J qdot, v the velocity of the flange\n"
               "              origin (m/s), w the angular velocity (rad/s), both in base\n"
               "              coordinates.\n"
               "\n"
               "Exit status: 0 success; 1 the chain file cannot be read or is malformed (the\n"
               "message names the line), or the kinematics refuses a segment (the message names\n"
               "it, counted from 1); 2 usage error (wrong joint count, a q that is not a finite\n"
               "number, an unknown option). Errors go to stderr.\n",
               kMaxDof);
}

// The whole argument must be a finite number; a leading '+' is allowed.
std::optional<double> parse_joint_position(std::string_view arg) {
  if (arg.size() > 1 && arg[0] == '+' && arg[1] != '-') arg.remove_prefix(1);
  double value = 0.0;
  const char* end = arg.data() + arg.size();
  const auto [ptr, ec] = std::from_chars(arg.data(), end, value);
  if (ec != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

// The built-in robot descriptions of board/robots, widened to the file reader's capacity.
std::optional<concerto::SerialChain<concerto::io::kChainFileMaxSegments>> builtin_robot(std::string_view name) {
  concerto::SerialChain<concerto::io::kChainFileMaxSegments> out;
  const auto copy = [&out](const auto& chain) {
    for (int i = 0; i < chain.segment_count; ++i) out.segments[static_cast<std::size_t>(i)] = chain.segments[static_cast<std::size_t>(i)];
    out.segment_count = chain.segment_count;
    return out;
  };
  if (name == "iiwa14") return copy(concerto::robots::kKukaIiwa14);
  if (name == "lwr4") return copy(concerto::robots::kKukaLwr4);
  return std::nullopt;
}

void print_row(const double* values, int count, int stride) {
  for (int i = 0; i < count; ++i) std::printf(i == 0 ? "%.17g" : " %.17g", values[i * stride]);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string_view> args(argv + 1, argv + argc);
  for (std::string_view a : args) {
    if (a == "--help" || a == "-h") {
      print_usage(stdout);
      return 0;
    }
  }
  if (args.empty()) {
    std::fprintf(stderr, "concerto-kin: missing CHAIN_FILE\n");
    print_usage(stderr);
    return kExitUsage;
  }
  std::optional<concerto::SerialChain<concerto::io::kChainFileMaxSegments>> chain;
  std::vector<std::string> names;  // the file's segment names; none for a built-in robot
  std::string_view source = args[0];
  std::size_t first_q = 1;
  if (args[0] == "--robot") {
    if (args.size() < 2) {
      std::fprintf(stderr, "concerto-kin: --robot needs a NAME (iiwa14 or lwr4)\n");
      return kExitUsage;
    }
    source = args[1];
    first_q = 2;
    chain = builtin_robot(args[1]);
    if (!chain) {
      std::fprintf(stderr, "concerto-kin: unknown robot '%s' (iiwa14 or lwr4)\n", argv[2]);
      return kExitUsage;
    }
  } else if (args[0].starts_with("-") && !parse_joint_position(args[0])) {
    std::fprintf(stderr, "concerto-kin: unknown option '%s' (try --help)\n", argv[1]);
    return kExitUsage;
  } else {
    concerto::io::ChainFileResult file = concerto::io::read_chain_file(argv[1]);
    if (!file.ok()) {
      std::fprintf(stderr, "concerto-kin: %s\n", file.error.c_str());
      return kExitChainError;
    }
    chain = std::move(file.chain);
    names = std::move(file.names);
  }
  const int joints = chain->joint_count();
  const int given = static_cast<int>(args.size() - first_q);
  if (given != joints) {
    std::fprintf(stderr, "concerto-kin: %.*s has %d moving joints but %d joint positions were given\n",
                 static_cast<int>(source.size()), source.data(), joints, given);
    return kExitUsage;
  }
  std::vector<double> q(static_cast<std::size_t>(joints));
  for (int j = 0; j < joints; ++j) {
    const std::string_view arg = args[static_cast<std::size_t>(j) + first_q];
    const std::optional<double> v = parse_joint_position(arg);
    if (!v) {
      std::fprintf(stderr, "concerto-kin: q%d is not a finite number: '%.*s'\n", j + 1, static_cast<int>(arg.size()),
                   arg.data());
      return kExitUsage;
    }
    q[static_cast<std::size_t>(j)] = *v;
  }

  concerto::ChainKinematics<kMaxDof> kinematics;
  const concerto::ChainStatus status = kinematics.configure(*chain);
  if (status != concerto::ChainStatus::kOk) {
    // The refused segment, counted from 1 in chain order (the row among the file's rows),
    // with its name when the chain came from a file.
    const int segment = kinematics.failed_segment();
    std::string where;
    if (segment >= 0) {
      where = "segment ";
      where += std::to_string(segment + 1);
      if (static_cast<std::size_t>(segment) < names.size()) {
        where += " '";
        where += names[static_cast<std::size_t>(segment)];
        where += '\'';
      }
      where += ": ";
    }
    std::fprintf(stderr, "concerto-kin: %.*s: %s%s\n", static_cast<int>(source.size()), source.data(), where.c_str(),
                 concerto::to_string(status));
    return kExitChainError;
  }
  kinematics.update(Eigen::Map<const Eigen::VectorXd>(q.data(), joints));

  const concerto::Frame& flange = kinematics.flange();
  for (int r = 0; r < 3; ++r) {
    const double row[4] = {flange.rotation(r, 0), flange.rotation(r, 1), flange.rotation(r, 2), flange.origin[r]};
    print_row(row, 4, 1);
  }
  const double last[4] = {0.0, 0.0, 0.0, 1.0};
  print_row(last, 4, 1);
  // The Jacobian is column-major with 6 rows: row r of column j is at data()[r + 6 j].
  const auto& jacobian = kinematics.flange_jacobian();
  for (int r = 0; r < 6; ++r) print_row(jacobian.data() + r, joints, 6);
  return std::fflush(stdout) == 0 ? 0 : kExitChainError;
}
