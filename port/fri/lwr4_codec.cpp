#include "fri/lwr4_codec.hpp"

#include "fri/little_endian.hpp"

namespace concerto::fri::lwr4 {
namespace {

// The byte layout of both datagrams, written once: walk() visits every field at its
// offset (../shared/fri/WIRE.md section 2) with a loading or a storing visitor.
constexpr std::size_t kKrlRealOffset = 8;      // f32[16]
constexpr std::size_t kKrlIntegerOffset = 72;  // i32[16]
constexpr std::size_t kKrlBooleanOffset = 136; // u16, then a u16 fill at 138

class Loader {
 public:
  explicit Loader(const std::uint8_t* data) noexcept : data_(data) {}
  void u16(std::size_t offset, std::uint16_t& v) noexcept { v = load_u16(data_ + offset); }
  void u32(std::size_t offset, std::uint32_t& v) noexcept { v = load_u32(data_ + offset); }
  void f32(std::size_t offset, float& v) noexcept { v = load_f32(data_ + offset); }
  template <std::size_t N>
  void f32s(std::size_t offset, std::array<float, N>& v) noexcept {
    for (std::size_t i = 0; i < N; ++i) v[i] = load_f32(data_ + offset + 4 * i);
  }
  template <std::size_t N>
  void i32s(std::size_t offset, std::array<std::int32_t, N>& v) noexcept {
    for (std::size_t i = 0; i < N; ++i) v[i] = load_i32(data_ + offset + 4 * i);
  }
  template <typename Enum>
  void enumeration(std::size_t offset, Enum& v, std::uint16_t largest) noexcept {
    const std::uint16_t raw = load_u16(data_ + offset);
    if (raw > largest) bad_enum_ = true;
    v = static_cast<Enum>(raw);
  }
  void fill(std::size_t) noexcept {}
  [[nodiscard]] bool bad_enum() const noexcept { return bad_enum_; }

 private:
  const std::uint8_t* data_;
  bool bad_enum_ = false;
};

class Storer {
 public:
  explicit Storer(std::uint8_t* data) noexcept : data_(data) {}
  void u16(std::size_t offset, std::uint16_t v) noexcept { store_u16(data_ + offset, v); }
  void u32(std::size_t offset, std::uint32_t v) noexcept { store_u32(data_ + offset, v); }
  void f32(std::size_t offset, float v) noexcept { store_f32(data_ + offset, v); }
  template <std::size_t N>
  void f32s(std::size_t offset, const std::array<float, N>& v) noexcept {
    for (std::size_t i = 0; i < N; ++i) store_f32(data_ + offset + 4 * i, v[i]);
  }
  template <std::size_t N>
  void i32s(std::size_t offset, const std::array<std::int32_t, N>& v) noexcept {
    for (std::size_t i = 0; i < N; ++i) store_i32(data_ + offset + 4 * i, v[i]);
  }
  template <typename Enum>
  void enumeration(std::size_t offset, Enum v, std::uint16_t) noexcept {
    store_u16(data_ + offset, static_cast<std::uint16_t>(v));
  }
  void fill(std::size_t offset) noexcept { store_u16(data_ + offset, 0); }

 private:
  std::uint8_t* data_;
};

template <typename Visitor, typename HeaderT, typename KrlT>
void walk_header_and_krl(Visitor& v, HeaderT& h, KrlT& krl) noexcept {
  v.u16(0, h.send_sequence);
  v.u16(2, h.reflected_sequence);
  v.u16(4, h.packet_size);
  v.u16(6, h.datagram_id);
  v.f32s(kKrlRealOffset, krl.real);
  v.i32s(kKrlIntegerOffset, krl.integer);
  v.u16(kKrlBooleanOffset, krl.boolean);
  v.fill(kKrlBooleanOffset + 2);
}

template <typename Visitor, typename M>
void walk_measurement(Visitor& v, M& m) noexcept {
  walk_header_and_krl(v, m.header, m.krl);
  v.f32(140, m.timestamp);
  v.enumeration(144, m.state, static_cast<std::uint16_t>(State::kCommand));
  v.enumeration(146, m.quality, static_cast<std::uint16_t>(Quality::kPerfect));
  v.f32(148, m.desired_measurement_period);
  v.f32(152, m.desired_command_period);
  v.f32(156, m.safety_limits);
  v.f32(160, m.statistics.answer_rate);
  v.f32(164, m.statistics.latency);
  v.f32(168, m.statistics.jitter);
  v.f32(172, m.statistics.miss_rate);
  v.u32(176, m.statistics.miss_counter);
  v.u16(180, m.power);
  v.enumeration(182, m.control, static_cast<std::uint16_t>(ControlStrategy::kJointImpedance));
  v.u16(184, m.error);
  v.u16(186, m.warning);
  v.f32s(188, m.temperature);
  v.f32s(216, m.measured_joint_position);
  v.f32s(244, m.measured_cartesian_pose);
  v.f32s(292, m.commanded_joint_position);
  v.f32s(320, m.commanded_joint_position_offset);
  v.f32s(348, m.commanded_cartesian_pose);
  v.f32s(396, m.commanded_cartesian_pose_offset);
  v.f32s(444, m.measured_joint_torque);
  v.f32s(472, m.estimated_external_joint_torque);
  v.f32s(500, m.estimated_external_tcp_wrench);
  v.f32s(524, m.jacobian);
  v.f32s(692, m.mass_matrix);
  v.f32s(888, m.gravity);  // ends at 916
}

template <typename Visitor, typename C>
void walk_command(Visitor& v, C& c) noexcept {
  walk_header_and_krl(v, c.header, c.krl);
  v.u32(140, c.flags);
  v.f32s(144, c.joint_position);
  v.f32s(172, c.cartesian_pose);
  v.f32s(220, c.additional_joint_torque);
  v.f32s(248, c.additional_tcp_wrench);
  v.f32s(272, c.joint_stiffness);
  v.f32s(300, c.joint_damping);
  v.f32s(328, c.cartesian_stiffness);
  v.f32s(352, c.cartesian_damping);  // ends at 376
}

CodecStatus check_header(const std::uint8_t* data, std::size_t size, std::size_t expected_size,
                         std::uint16_t id) noexcept {
  if (data == nullptr || size != expected_size) return CodecStatus::kWrongSize;
  if (load_u16(data + 6) != id) return CodecStatus::kWrongDatagramId;
  if (load_u16(data + 4) != expected_size) return CodecStatus::kWrongPacketSize;
  return CodecStatus::kOk;
}

// The datagram's own packetSize and id, over whatever the header held.
void stamp_size_and_id(std::uint8_t* out, std::size_t size, std::uint16_t id) noexcept {
  store_u16(out + 4, static_cast<std::uint16_t>(size));
  store_u16(out + 6, id);
}

}  // namespace

const char* to_string(CodecStatus status) noexcept {
  switch (status) {
    case CodecStatus::kOk: return "ok";
    case CodecStatus::kWrongSize: return "wrong datagram size";
    case CodecStatus::kWrongDatagramId: return "wrong datagram id";
    case CodecStatus::kWrongPacketSize: return "packetSize field disagrees with the datagram size";
    case CodecStatus::kBadEnumValue: return "state, quality or control strategy out of range";
    case CodecStatus::kBufferTooSmall: return "output buffer too small";
  }
  return "unknown";
}

CodecStatus decode_measurement(const std::uint8_t* data, std::size_t size, Measurement& out) noexcept {
  if (const CodecStatus s = check_header(data, size, kMeasurementSize, kMeasurementId); s != CodecStatus::kOk) return s;
  Loader loader(data);
  walk_measurement(loader, out);
  return loader.bad_enum() ? CodecStatus::kBadEnumValue : CodecStatus::kOk;
}

CodecStatus decode_command(const std::uint8_t* data, std::size_t size, Command& out) noexcept {
  if (const CodecStatus s = check_header(data, size, kCommandSize, kCommandId); s != CodecStatus::kOk) return s;
  Loader loader(data);
  walk_command(loader, out);
  return CodecStatus::kOk;
}

CodecStatus encode_measurement(const Measurement& in, std::uint8_t* out, std::size_t capacity) noexcept {
  if (out == nullptr || capacity < kMeasurementSize) return CodecStatus::kBufferTooSmall;
  Storer storer(out);
  walk_measurement(storer, in);
  stamp_size_and_id(out, kMeasurementSize, kMeasurementId);
  return CodecStatus::kOk;
}

CodecStatus encode_command(const Command& in, std::uint8_t* out, std::size_t capacity) noexcept {
  if (out == nullptr || capacity < kCommandSize) return CodecStatus::kBufferTooSmall;
  Storer storer(out);
  walk_command(storer, in);
  stamp_size_and_id(out, kCommandSize, kCommandId);
  return CodecStatus::kOk;
}

Eigen::Matrix<double, 6, 1> tcp_wrench_in_xyz_order(const std::array<float, 6>& wire) noexcept {
  Eigen::Matrix<double, 6, 1> w;
  w << wire[0], wire[1], wire[2], wire[5], wire[4], wire[3];  // Tz Ty Tx -> Tx Ty Tz
  return w;
}

std::array<float, 6> tcp_wrench_to_wire_order(const Eigen::Matrix<double, 6, 1>& w) noexcept {
  return {static_cast<float>(w[0]), static_cast<float>(w[1]), static_cast<float>(w[2]),
          static_cast<float>(w[5]), static_cast<float>(w[4]), static_cast<float>(w[3])};
}

Eigen::Matrix<double, 6, kJoints> jacobian_in_xyz_order(const std::array<float, 42>& wire) noexcept {
  constexpr int kWireRow[6] = {0, 1, 2, 5, 4, 3};  // X Y Z RX RY RZ from X Y Z RZ RY RX
  Eigen::Matrix<double, 6, kJoints> j;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < kJoints; ++c) j(r, c) = wire[static_cast<std::size_t>(kWireRow[r] * kJoints + c)];
  return j;
}

}  // namespace concerto::fri::lwr4
