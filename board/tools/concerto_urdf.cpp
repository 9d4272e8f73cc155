// concerto-urdf: imports the serial chain from a base link to a tip link of a URDF and prints it
// as a chain table (what concerto-kin and read_chain_file read) or as a constexpr robot header
// in the form of board/robots/*.hpp. Not RT.
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "concerto/io/chain_file.hpp"
#include "concerto/io/urdf_import.hpp"

namespace {

// Exit codes: 0 success, 1 the URDF, the limits or the chain cannot be imported, 2 a usage error.
constexpr int kExitImportError = 1;
constexpr int kExitUsage = 2;

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: concerto-urdf FILE --base LINK --tip LINK --chain  [LIMITS]\n"
               "       concerto-urdf FILE --base LINK --tip LINK --header NAME  [LIMITS]\n"
               "       concerto-urdf --help\n"
               "LIMITS: --limits FILE.yaml | --acceleration JOINT=VALUE ... | --no-limits\n"
               "\n"
               "Imports the serial chain from link --base to link --tip of the URDF in FILE (one\n"
               "segment per URDF joint on the path; branches and mimic joints off the path are\n"
               "ignored; floating, planar and mimic joints on it are refused by name).\n"
               "  --chain        prints the chain table (rows `name type x y z roll pitch yaw\n"
               "                 axis_x axis_y axis_z lower upper velocity`, URDF convention) that\n"
               "                 concerto-kin reads; the accelerations follow as comment lines;\n"
               "  --header NAME  prints a constexpr header: concerto::robots::NAME, a SerialChain\n"
               "                 with the position and velocity limits, and NAMEAccelerationMax,\n"
               "                 one acceleration limit per moving joint (none with --no-limits).\n"
               "Acceleration limits (rad/s^2 or m/s^2; URDF has none) come from a ros2_control\n"
               "joint_limits.yaml (--limits: has_acceleration_limits and max_acceleration per joint)\n"
               "and/or --acceleration JOINT=VALUE (repeatable, wins over the file). Every moving\n"
               "joint needs one, and a velocity limit, unless --no-limits says they are not wanted.\n"
               "\n"
               "Exit status: 0 success; 1 the URDF or the limits cannot be imported (the message\n"
               "names the file and the link, joint or line); 2 usage error. Errors go to stderr.\n");
}

// A C++ identifier: the header's constant must compile.
bool is_identifier(std::string_view name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front())) != 0) return false;
  for (const char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') return false;
  }
  return true;
}

// A double as a C++ literal that reads back exactly (the shortest form; -0.0 keeps its sign,
// infinities spelled with numeric_limits).
std::string literal(double v) {
  if (std::isinf(v)) return v > 0 ? "std::numeric_limits<double>::infinity()" : "-std::numeric_limits<double>::infinity()";
  if (v == 0.0 && std::signbit(v)) return "-0.0";
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc{} ? std::string(buffer, ptr) : std::string("0");
}

const char* type_literal(concerto::JointType type) {
  switch (type) {
    case concerto::JointType::kRevolute: return "JointType::kRevolute";
    case concerto::JointType::kPrismatic: return "JointType::kPrismatic";
    case concerto::JointType::kFixed: return "JointType::kFixed";
  }
  return "JointType::kFixed";
}

// Appended piece by piece: GCC 12's -Wrestrict misfires at -O3 on "{" + std::string&&.
std::string triple(const std::array<double, 3>& v) {
  std::string out = "{";
  out.append(literal(v[0])).append(", ").append(literal(v[1])).append(", ").append(literal(v[2])).append("}");
  return out;
}

// Printable ASCII only, without '\\' (a URDF name or path may hold anything; a // comment must
// stay one line, and a backslash at its end would splice the next line of code into it).
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) out += c >= ' ' && c <= '~' && c != '\\' ? c : '?';
  return out;
}

struct Options {
  std::string file, base, tip, header_name, command_line;
  bool chain = false;
  bool header = false;
  concerto::io::UrdfChainRequest request;
};

std::string header_text(const Options& o, const concerto::io::UrdfChainResult& r) {
  const concerto::SerialChain<concerto::io::kUrdfMaxSegments>& chain = *r.chain;
  bool infinite = false;
  for (int i = 0; i < chain.segment_count; ++i) {
    const concerto::ChainSegment& s = chain.segments[static_cast<std::size_t>(i)];
    infinite = infinite || std::isinf(s.lower) || std::isinf(s.upper) || std::isinf(s.velocity);
  }
  std::ostringstream h;
  h << "// " << printable(r.robot_name) << " as data: base (" << printable(o.base) << ") to flange ("
    << printable(o.tip) << "), URDF convention,\n"
    << "// generated by concerto-urdf from " << printable(o.file) << ": " << printable(o.command_line) << "\n"
    << "#pragma once\n\n";
  if (!r.acceleration_max.empty()) h << "#include <array>\n";
  if (infinite) h << "#include <limits>\n";
  if (!r.acceleration_max.empty() || infinite) h << "\n";
  h << "#include \"concerto/kinematics/serial_chain.hpp\"\n\n"
    << "namespace concerto::robots {\n\n"
    << "// Limits: positions in rad (m for a prismatic joint), velocities in rad/s (m/s); a continuous\n"
    << "// joint has lower -inf and upper +inf. Each row's comment is its URDF joint.\n"
    << "inline constexpr SerialChain<" << chain.segment_count << "> " << o.header_name << "{\n"
    << "    {{\n";
  for (int i = 0; i < chain.segment_count; ++i) {
    const concerto::ChainSegment& s = chain.segments[static_cast<std::size_t>(i)];
    const bool fixed = s.type == concerto::JointType::kFixed;
    h << "        {" << type_literal(s.type) << ", " << triple(s.xyz) << ", " << triple(s.rpy) << ", " << triple(s.axis)
      << ", " << literal(fixed ? 0.0 : s.lower) << ", " << literal(fixed ? 0.0 : s.upper) << ", "
      << literal(fixed ? 0.0 : s.velocity) << "},  // " << printable(r.names[static_cast<std::size_t>(i)]) << "\n";
  }
  h << "    }},\n    " << chain.segment_count << "};\n";
  if (!r.acceleration_max.empty()) {
    h << "\n// Acceleration limits in rad/s^2 (m/s^2 for a prismatic joint), one per moving joint in chain order:\n//";
    for (const std::string& name : r.joint_names) h << " " << printable(name);
    h << ".\ninline constexpr std::array<double, " << r.acceleration_max.size() << "> " << o.header_name
      << "AccelerationMax{";
    for (std::size_t j = 0; j < r.acceleration_max.size(); ++j) h << (j == 0 ? "" : ", ") << literal(r.acceleration_max[j]);
    h << "};\n";
  }
  h << "\n}  // namespace concerto::robots\n";
  return h.str();
}

// The options, or the usage error's message.
std::optional<Options> parse_options(const std::vector<std::string_view>& args, std::string& error) {
  Options o;
  bool no_limits = false;
  bool limits_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (!o.command_line.empty()) o.command_line += ' ';
    o.command_line += a;
    const bool takes_value = a == "--base" || a == "--tip" || a == "--header" || a == "--limits" || a == "--acceleration";
    if (takes_value && i + 1 == args.size()) {
      error = std::string(a) + " needs a value";
      return std::nullopt;
    }
    if (takes_value) {
      o.command_line += ' ';
      o.command_line += args[i + 1];
    }
    if (a == "--base") {
      o.base = args[++i];
    } else if (a == "--tip") {
      o.tip = args[++i];
    } else if (a == "--chain") {
      o.chain = true;
    } else if (a == "--header") {
      o.header = true;
      o.header_name = args[++i];
      if (!is_identifier(o.header_name)) {
        error = "--header NAME must be a C++ identifier, got '" + printable(o.header_name) + "'";
        return std::nullopt;
      }
    } else if (a == "--limits") {
      o.request.joint_limits_file = std::string(args[++i]);
      limits_given = true;
    } else if (a == "--acceleration") {
      const std::string_view v = args[++i];
      const std::size_t eq = v.rfind('=');
      double value = 0.0;
      const char* end = v.data() + v.size();
      const auto parsed = eq == std::string_view::npos || eq == 0
                              ? std::from_chars_result{v.data(), std::errc::invalid_argument}
                              : std::from_chars(v.data() + eq + 1, end, value);
      if (parsed.ec != std::errc{} || parsed.ptr != end) {
        error = "--acceleration needs JOINT=VALUE with VALUE a number, got '" + printable(v) + "'";
        return std::nullopt;
      }
      o.request.acceleration_max.emplace_back(std::string(v.substr(0, eq)), value);
      limits_given = true;
    } else if (a == "--no-limits") {
      no_limits = true;
    } else if (a.starts_with("-")) {
      error = "unknown option '" + printable(a) + "' (try --help)";
      return std::nullopt;
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      error = "more than one FILE: '" + printable(o.file) + "' and '" + printable(a) + "'";
      return std::nullopt;
    }
  }
  if (o.file.empty()) error = "missing FILE";
  else if (o.base.empty() || o.tip.empty()) error = "--base LINK and --tip LINK are required";
  else if (o.chain == o.header) error = "give exactly one of --chain and --header NAME";
  else if (no_limits && limits_given) error = "--no-limits excludes --limits and --acceleration";
  if (!error.empty()) return std::nullopt;
  o.request.base_link = o.base;
  o.request.tip_link = o.tip;
  o.request.limits = no_limits ? concerto::io::LimitsWanted::kNotWanted : concerto::io::LimitsWanted::kRequired;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  for (const std::string_view a : args) {
    if (a == "--help" || a == "-h") {
      print_usage(stdout);
      return 0;
    }
  }
  std::string usage_error;
  const std::optional<Options> options = parse_options(args, usage_error);
  if (!options) {
    std::fprintf(stderr, "concerto-urdf: %s\n", usage_error.c_str());
    return kExitUsage;
  }
  const concerto::io::UrdfChainResult imported = concerto::io::read_urdf_chain(options->file, options->request);
  if (!imported.ok()) {
    std::fprintf(stderr, "concerto-urdf: %s\n", imported.error.c_str());
    return kExitImportError;
  }
  std::string text;
  if (options->chain) {
    std::ostringstream out;
    out << "# chain imported by concerto-urdf from " << printable(options->file) << " (robot "
        << printable(imported.robot_name) << ")\n# base link: " << printable(options->base)
        << "   tip link: " << printable(options->tip) << "\n";
    std::string error;
    if (concerto::io::write_chain(out, *imported.chain, imported.names, error) != concerto::io::ChainFileStatus::kOk) {
      std::fprintf(stderr, "concerto-urdf: %s: %s\n", options->file.c_str(), error.c_str());
      return kExitImportError;
    }
    if (!imported.acceleration_max.empty()) {
      out << "# acceleration limits (rad/s^2 or m/s^2), one per moving joint:\n";
      for (std::size_t j = 0; j < imported.acceleration_max.size(); ++j) {
        out << "#   " << printable(imported.joint_names[j]) << ' ' << literal(imported.acceleration_max[j]) << '\n';
      }
    }
    text = out.str();
  } else {
    text = header_text(*options, imported);
  }
  std::fwrite(text.data(), 1, text.size(), stdout);
  return std::fflush(stdout) == 0 && std::ferror(stdout) == 0 ? 0 : kExitImportError;
}
