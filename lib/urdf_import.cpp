// URDF import of include/concerto/io/urdf_import.hpp: urdfdom parses the model, the path from
// the tip up to the base becomes the chain, yaml-cpp reads the accelerations. Not RT.
#include "concerto/io/urdf_import.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <memory>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include "concerto/kinematics/joint_axis.hpp"
#include "error_text.hpp"
#include "text_file.hpp"

namespace concerto::io {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

UrdfChainResult failure(UrdfStatus status, const std::string& source, int line, const std::string& reason) {
  UrdfChainResult r;
  r.status = status;
  r.error = line > 0 ? concat(source, ":", std::to_string(line), ": ", reason) : concat(source, ": ", reason);
  return r;
}

// The whole of a regular file under a size cap, or the failure (status and message).
struct FileText {
  UrdfStatus status = UrdfStatus::kOk;
  std::string text;
  std::string reason;
};

FileText read_whole_file(const std::filesystem::path& path, std::int64_t max_bytes) {
  FileText out;
  TextFile file(path, TextCaps{max_bytes, max_bytes});
  switch (file.failure()) {
    case OpenFailure::kNone: break;
    case OpenFailure::kNotFound:
      out.status = UrdfStatus::kFileNotFound;
      out.reason = file.reason();
      return out;
    case OpenFailure::kTooLarge:
    case OpenFailure::kDirectory:
    case OpenFailure::kNotRegular:
    case OpenFailure::kUnreadable:
      out.status = UrdfStatus::kFileUnreadable;
      out.reason = file.reason();
      return out;
  }
  out.text.assign(std::istreambuf_iterator<char>(file.stream()), std::istreambuf_iterator<char>());
  if (file.stream().bad()) {
    out.status = UrdfStatus::kFileUnreadable;
    out.reason = "reading the file failed";
  } else if (static_cast<std::int64_t>(out.text.size()) > max_bytes) {  // it grew after the check
    out.status = UrdfStatus::kFileUnreadable;
    out.reason = concat("the file passes the reader's cap of ", std::to_string(max_bytes), " bytes");
  }
  return out;
}

// urdfdom reports why a model does not parse through console_bridge only; this collects
// those messages (errors and warnings) while parseURDF runs, so the import's message can
// carry them instead of leaving them on stderr.
class ParserMessages final : public console_bridge::OutputHandler {
 public:
  ParserMessages() { console_bridge::useOutputHandler(this); }
  ~ParserMessages() override { console_bridge::restorePreviousOutputHandler(); }
  ParserMessages(const ParserMessages&) = delete;
  ParserMessages& operator=(const ParserMessages&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  [[nodiscard]] const std::string& text() const noexcept { return text_; }

 private:
  std::string text_;
};

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

// One joint of the path as a chain segment, or the reason it cannot be one.
struct SegmentOutcome {
  UrdfStatus status = UrdfStatus::kOk;
  ChainSegment segment;
  bool continuous = false;
  bool has_velocity = true;
  std::string reason;
};

SegmentOutcome to_segment(const urdf::Joint& joint, LimitsWanted limits) {
  SegmentOutcome out;
  const auto refuse = [&](UrdfStatus status, std::string reason) {
    out.status = status;
    out.reason = std::move(reason);
    return out;
  };
  const std::string name = quoted_excerpt(joint.name);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS: out.segment.type = JointType::kRevolute; break;
    case urdf::Joint::PRISMATIC: out.segment.type = JointType::kPrismatic; break;
    case urdf::Joint::FIXED: out.segment.type = JointType::kFixed; break;
    default:
      return refuse(UrdfStatus::kUnsupportedJoint,
                    concat("joint ", name, " on the path is ", type_name(joint.type),
                           ": a serial chain holds revolute, continuous, prismatic and fixed joints only"));
  }
  if (joint.mimic && out.segment.type != JointType::kFixed) {
    return refuse(UrdfStatus::kUnsupportedJoint,
                  concat("joint ", name, " on the path mimics joint ", quoted_excerpt(joint.mimic->joint_name),
                         ": a serial chain's joints are independent (mimic joints are ignored off the path only)"));
  }
  const urdf::Pose& origin = joint.parent_to_joint_origin_transform;
  out.segment.xyz = {origin.position.x, origin.position.y, origin.position.z};
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  origin.rotation.getRPY(roll, pitch, yaw);
  // + 0.0 turns a -0 of getRPY into 0 (the same rotation), so tables and headers read plainly.
  out.segment.rpy = {roll + 0.0, pitch + 0.0, yaw + 0.0};
  for (const double v : {origin.position.x, origin.position.y, origin.position.z, roll, pitch, yaw}) {
    if (!std::isfinite(v)) return refuse(UrdfStatus::kBadJoint, concat("the origin of joint ", name, " is not finite"));
  }
  if (out.segment.type == JointType::kFixed) return out;

  out.segment.axis = {joint.axis.x, joint.axis.y, joint.axis.z};
  for (const double v : out.segment.axis) {
    if (!std::isfinite(v)) return refuse(UrdfStatus::kBadJoint, concat("the axis of joint ", name, " is not finite"));
  }
  // The rule ChainKinematics::configure applies, so an imported chain configures.
  Eigen::Vector3d unit;
  if (unit_joint_axis(out.segment.axis, unit) != JointAxisStatus::kOk) {
    return refuse(UrdfStatus::kBadJoint, concat("the axis of moving joint ", name, " is zero (length below ",
                                                shortest_text(kMinJointAxisLength), ")"));
  }
  out.continuous = joint.type == urdf::Joint::CONTINUOUS;
  const urdf::JointLimits* urdf_limits = joint.limits.get();
  if (out.continuous) {
    out.segment.lower = -kInf;  // no position limits, as the chain-table reader stores them
    out.segment.upper = kInf;
  } else {
    // urdfdom refuses a revolute or prismatic joint without <limit>; checked all the same.
    if (urdf_limits == nullptr) {
      return refuse(UrdfStatus::kBadJoint, concat(type_name(joint.type), " joint ", name, " has no <limit>"));
    }
    if (std::isnan(urdf_limits->lower) || std::isnan(urdf_limits->upper)) {
      return refuse(UrdfStatus::kBadJoint, concat("a position limit of joint ", name, " is NaN"));
    }
    if (urdf_limits->lower > urdf_limits->upper) {
      return refuse(UrdfStatus::kBadJoint,
                    concat("joint ", name, ": lower limit ", shortest_text(urdf_limits->lower),
                           " is above upper limit ", shortest_text(urdf_limits->upper)));
    }
    out.segment.lower = urdf_limits->lower;
    out.segment.upper = urdf_limits->upper;
  }
  if (urdf_limits == nullptr) {
    if (limits == LimitsWanted::kRequired) {
      return refuse(UrdfStatus::kMissingLimit,
                    concat("continuous joint ", name, " has no <limit velocity=...> and limits are required"));
    }
    out.has_velocity = false;
    out.segment.velocity = kInf;
    return out;
  }
  if (std::isnan(urdf_limits->velocity) || urdf_limits->velocity < 0.0) {
    return refuse(UrdfStatus::kBadJoint, concat("the velocity limit of joint ", name, " is ",
                                                shortest_text(urdf_limits->velocity), " (must be >= 0)"));
  }
  out.segment.velocity = urdf_limits->velocity;
  return out;
}

// One joint's acceleration as a ros2_control joint_limits.yaml gives it.
struct YamlAcceleration {
  bool has = false;      // has_acceleration_limits: true
  bool has_max = false;  // max_acceleration is present
  std::string max_text;  // as written
  int line = 0;          // 1-based line of the joint's entry
};

struct YamlLimits {
  UrdfStatus status = UrdfStatus::kOk;
  std::map<std::string, YamlAcceleration> joints;
  std::string error;
};

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

YamlLimits yaml_failure(UrdfStatus status, const std::string& source, int line, const std::string& reason) {
  YamlLimits r;
  r.status = status;
  r.error = line > 0 ? concat(source, ":", std::to_string(line), ": ", reason) : concat(source, ": ", reason);
  return r;
}

// The `joint_limits` map at the root, or under <node>: ros__parameters: (one level down);
// an undefined node when there is none (YAML::Node() would be a defined null).
YAML::Node find_joint_limits(const YAML::Node& root) {
  const YAML::Node none(YAML::NodeType::Undefined);
  if (!root.IsMap()) return none;
  if (root["joint_limits"]) return root["joint_limits"];
  for (const auto& entry : root) {
    if (!entry.second.IsMap()) continue;
    const YAML::Node params = entry.second["ros__parameters"];
    if (params && params.IsMap() && params["joint_limits"]) return params["joint_limits"];
  }
  return none;
}

YamlLimits read_joint_limits(const std::filesystem::path& path) {
  const std::string source = path.string();
  const FileText file = read_whole_file(path, kJointLimitsMaxBytes);
  if (file.status != UrdfStatus::kOk) return yaml_failure(file.status, source, 0, file.reason);
  YamlLimits out;
  try {
    const YAML::Node root = YAML::Load(file.text);
    const YAML::Node limits = find_joint_limits(root);
    if (!limits) {
      std::string found = root.IsMap() ? "an empty map" : root.IsScalar() ? "a scalar" : root.IsSequence() ? "a list" : "nothing";
      if (root.IsMap() && root.begin() != root.end()) {
        found = concat("top-level key ", quoted_excerpt(root.begin()->first.Scalar()));
      }
      return yaml_failure(UrdfStatus::kLimitsParseError, source, 1,
                          concat("not a ros2_control joint_limits file: no `joint_limits` map at the top or under "
                                 "<node>: ros__parameters: (found ",
                                 found, ")"));
    }
    if (!limits.IsMap()) {
      return yaml_failure(UrdfStatus::kLimitsParseError, source, line_of(limits),
                          "`joint_limits` is not a map of joint names");
    }
    for (const auto& entry : limits) {
      const std::string joint = entry.first.Scalar();
      const YAML::Node& fields = entry.second;
      if (!fields.IsMap()) {
        return yaml_failure(UrdfStatus::kLimitsParseError, source, line_of(entry.first),
                            concat("the limits of joint ", quoted_excerpt(joint), " are not a map"));
      }
      YamlAcceleration a;
      a.line = line_of(entry.first);
      if (const YAML::Node has = fields["has_acceleration_limits"]) {
        bool value = false;
        if (!YAML::convert<bool>::decode(has, value)) {
          return yaml_failure(UrdfStatus::kLimitsParseError, source, line_of(has),
                              concat("has_acceleration_limits of joint ", quoted_excerpt(joint),
                                     " is not true or false: ", quoted_excerpt(has.Scalar())));
        }
        a.has = value;
      }
      if (const YAML::Node max = fields["max_acceleration"]) {
        a.has_max = true;
        a.max_text = max.IsScalar() ? max.Scalar() : std::string("(not a scalar)");
        a.line = line_of(max);
      }
      out.joints[joint] = a;
    }
  } catch (const YAML::ParserException& e) {
    return yaml_failure(UrdfStatus::kLimitsParseError, source, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                        concat("does not parse as YAML: ", e.msg));
  } catch (const YAML::Exception& e) {
    return yaml_failure(UrdfStatus::kLimitsParseError, source, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                        concat("unexpected structure: ", e.msg));
  }
  return out;
}

// A yaml scalar as a number: the whole text, finite (YAML's .inf and .nan are refused too).
std::optional<double> yaml_number(const std::string& text) {
  double value = 0.0;
  if (!YAML::convert<double>::decode(YAML::Node(text), value)) return std::nullopt;
  return value;
}

// The accelerations of the moving joints (explicit values first, then the file), or the
// failure naming the joint; `result` holds the chain and the joint names.
UrdfChainResult fill_accelerations(UrdfChainResult result, const UrdfChainRequest& request, const std::string& source) {
  const std::size_t n = result.joint_names.size();
  std::vector<std::optional<double>> a(n);
  for (const auto& [joint, value] : request.acceleration_max) {
    const auto it = std::find(result.joint_names.begin(), result.joint_names.end(), joint);
    if (it == result.joint_names.end()) {
      return failure(UrdfStatus::kUnknownJoint, source, 0,
                     concat("an acceleration limit is given for ", quoted_excerpt(joint), ", which is not a moving joint "
                            "on the path from ", quoted_excerpt(request.base_link), " to ", quoted_excerpt(request.tip_link)));
    }
    if (!(value > 0.0) || !std::isfinite(value)) {
      return failure(UrdfStatus::kBadLimit, source, 0,
                     concat("the acceleration limit given for joint ", quoted_excerpt(joint), " is ", shortest_text(value),
                            " (must be positive and finite)"));
    }
    a[static_cast<std::size_t>(it - result.joint_names.begin())] = value;
  }
  YamlLimits yaml;
  const bool have_file = !request.joint_limits_file.empty();
  if (have_file) {
    yaml = read_joint_limits(request.joint_limits_file);
    if (yaml.status != UrdfStatus::kOk) {
      UrdfChainResult r;
      r.status = yaml.status;
      r.error = yaml.error;
      return r;
    }
  }
  const std::string yaml_source = request.joint_limits_file.string();
  for (std::size_t j = 0; j < n; ++j) {
    if (a[j]) continue;
    const std::string name = quoted_excerpt(result.joint_names[j]);
    const auto entry = yaml.joints.find(result.joint_names[j]);
    if (entry == yaml.joints.end() || !entry->second.has) {
      const std::string why = !have_file ? std::string("no joint_limits.yaml was given")
                              : entry == yaml.joints.end()
                                  ? concat("the joint is not in ", yaml_source)
                                  : concat("has_acceleration_limits is not true for it in ", yaml_source);
      return failure(UrdfStatus::kMissingLimit, source, 0,
                     concat("moving joint ", name, " has no acceleration limit (", why,
                            "; give one, or say limits are not wanted)"));
    }
    const YamlAcceleration& y = entry->second;
    if (!y.has_max) {
      return failure(UrdfStatus::kBadLimit, yaml_source, y.line,
                     concat("joint ", name, ": has_acceleration_limits is true but max_acceleration is missing"));
    }
    const std::optional<double> value = yaml_number(y.max_text);
    if (!value || !(*value > 0.0) || !std::isfinite(*value)) {
      return failure(UrdfStatus::kBadLimit, yaml_source, y.line,
                     concat("max_acceleration of joint ", name, " is ", quoted_excerpt(y.max_text),
                            " (must be a positive finite number)"));
    }
    a[j] = *value;
  }
  result.acceleration_max.clear();
  for (const std::optional<double>& v : a) result.acceleration_max.push_back(*v);
  return result;
}

}  // namespace

const char* to_string(UrdfStatus status) noexcept {
  switch (status) {
    case UrdfStatus::kOk: return "ok";
    case UrdfStatus::kFileNotFound: return "no such file";
    case UrdfStatus::kFileUnreadable: return "the file cannot be read";
    case UrdfStatus::kParseError: return "the URDF does not parse";
    case UrdfStatus::kLinkNotFound: return "no such link";
    case UrdfStatus::kTipNotBelowBase: return "the tip is not below the base";
    case UrdfStatus::kTooManySegments: return "too many segments";
    case UrdfStatus::kTooManyJoints: return "too many joints";
    case UrdfStatus::kUnsupportedJoint: return "unsupported joint on the path";
    case UrdfStatus::kBadJoint: return "invalid joint on the path";
    case UrdfStatus::kNoMovingJoint: return "no moving joint";
    case UrdfStatus::kLimitsParseError: return "the joint limits file does not parse";
    case UrdfStatus::kBadLimit: return "invalid acceleration limit";
    case UrdfStatus::kMissingLimit: return "missing limit";
    case UrdfStatus::kUnknownJoint: return "no such joint on the path";
  }
  return "unknown";
}

UrdfChainResult parse_urdf_chain(const std::string& urdf, const UrdfChainRequest& request, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  std::string parser_text;
  {
    ParserMessages messages;
    model = urdf::parseURDF(urdf);
    parser_text = messages.text();
  }
  if (!model) {
    return failure(UrdfStatus::kParseError, source, 0,
                   concat("does not parse as a URDF", parser_text.empty() ? std::string() : concat(" (urdfdom: ", parser_text, ")")));
  }
  for (const std::string* link : {&request.base_link, &request.tip_link}) {
    if (!model->getLink(*link)) {
      return failure(UrdfStatus::kLinkNotFound, source, 0,
                     concat("no link ", quoted_excerpt(*link), " in robot ", quoted_excerpt(model->getName()),
                            link == &request.base_link ? " (the base)" : " (the tip)"));
    }
  }
  if (request.base_link == request.tip_link) {
    return failure(UrdfStatus::kTipNotBelowBase, source, 0,
                   concat("the tip ", quoted_excerpt(request.tip_link), " is the base: the chain would be empty"));
  }
  // From the tip up to the base: every link has one parent, so the path is unique; links
  // and joints elsewhere (branches such as a second finger) are never visited.
  std::vector<urdf::JointConstSharedPtr> path;
  urdf::LinkConstSharedPtr link = model->getLink(request.tip_link);
  std::string root_name;
  while (link && link->name != request.base_link) {
    root_name = link->name;
    if (!link->parent_joint) {
      link = nullptr;
      break;
    }
    path.push_back(link->parent_joint);
    link = link->getParent();
  }
  if (!link) {
    return failure(UrdfStatus::kTipNotBelowBase, source, 0,
                   concat("the tip ", quoted_excerpt(request.tip_link), " is not below the base ",
                          quoted_excerpt(request.base_link), " (going up from the tip ends at the root ",
                          quoted_excerpt(root_name), ")"));
  }
  std::reverse(path.begin(), path.end());
  if (static_cast<int>(path.size()) > kUrdfMaxSegments) {
    return failure(UrdfStatus::kTooManySegments, source, 0,
                   concat(std::to_string(path.size()), " joints on the path from ", quoted_excerpt(request.base_link),
                          " to ", quoted_excerpt(request.tip_link), ", more than the capacity of ",
                          std::to_string(kUrdfMaxSegments), " segments"));
  }

  UrdfChainResult result;
  result.robot_name = model->getName();
  SerialChain<kUrdfMaxSegments> chain;
  for (const urdf::JointConstSharedPtr& joint : path) {
    const SegmentOutcome s = to_segment(*joint, request.limits);
    if (s.status != UrdfStatus::kOk) return failure(s.status, source, 0, s.reason);
    if (s.segment.type != JointType::kFixed) {
      if (static_cast<int>(result.joint_names.size()) == request.max_joints) {
        return failure(UrdfStatus::kTooManyJoints, source, 0,
                       concat("more than ", std::to_string(request.max_joints), " moving joints on the path from ",
                              quoted_excerpt(request.base_link), " to ", quoted_excerpt(request.tip_link),
                              " (the capacity asked for); the first beyond it is ", quoted_excerpt(joint->name)));
      }
      result.joint_names.push_back(joint->name);
      result.continuous.push_back(s.continuous);
    }
    chain.segments[static_cast<std::size_t>(chain.segment_count++)] = s.segment;
    result.names.push_back(joint->name);
  }
  if (result.joint_names.empty()) {
    return failure(UrdfStatus::kNoMovingJoint, source, 0,
                   concat("no moving joint on the path from ", quoted_excerpt(request.base_link), " to ",
                          quoted_excerpt(request.tip_link), " (", std::to_string(chain.segment_count), " fixed joints)"));
  }
  result.chain = chain;
  if (request.limits == LimitsWanted::kNotWanted) return result;
  return fill_accelerations(std::move(result), request, source);
}

UrdfChainResult read_urdf_chain(const std::filesystem::path& path, const UrdfChainRequest& request) {
  const FileText file = read_whole_file(path, kUrdfMaxBytes);
  if (file.status != UrdfStatus::kOk) return failure(file.status, path.string(), 0, file.reason);
  return parse_urdf_chain(file.text, request, path.string());
}

}  // namespace concerto::io
