// FRI 1.0 (KRC, LWR4) datagrams: every field at the offset ../shared/fri/WIRE.md section 2
// documents, written here by the test's own byte writer from that table; exact sizes, ids
// and packetSize; round trips both ways; the force/torque and Jacobian reorder.

#include <bit>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "fri/lwr4_codec.hpp"

namespace concerto::fri::lwr4 {
namespace {

static_assert(std::endian::native == std::endian::little, "the test's writer stores host floats as little-endian");

void put_f32(std::vector<std::uint8_t>& b, std::size_t offset, float v) { std::memcpy(b.data() + offset, &v, 4); }
void put_u16(std::vector<std::uint8_t>& b, std::size_t offset, std::uint16_t v) { std::memcpy(b.data() + offset, &v, 2); }
void put_u32(std::vector<std::uint8_t>& b, std::size_t offset, std::uint32_t v) { std::memcpy(b.data() + offset, &v, 4); }

// The value the test stores in the k-th f32 of the field at `offset`: unique per slot, so a
// field read from a wrong offset shows.
float slot_value(std::size_t offset, std::size_t k) { return static_cast<float>(offset) + 0.25F * static_cast<float>(k); }

// The float fields of the measurement after the KRL block: offset and count (WIRE.md).
struct FloatField {
  std::size_t offset;
  std::size_t count;
};
constexpr FloatField kMeasurementFloats[] = {{140, 1}, {148, 1}, {152, 1}, {156, 1}, {160, 4},  {188, 7},
                                             {216, 7}, {244, 12}, {292, 7}, {320, 7}, {348, 12}, {396, 12},
                                             {444, 7}, {472, 7}, {500, 6}, {524, 42}, {692, 49}, {888, 7}};

std::vector<std::uint8_t> measurement_bytes() {
  std::vector<std::uint8_t> b(kMeasurementSize, 0);
  put_u16(b, 0, 1234);
  put_u16(b, 2, 999);
  put_u16(b, 4, kMeasurementSize);
  put_u16(b, 6, kMeasurementId);
  for (std::size_t k = 0; k < 16; ++k) put_f32(b, 8 + 4 * k, slot_value(8, k));
  for (std::size_t k = 0; k < 16; ++k) put_u32(b, 72 + 4 * k, static_cast<std::uint32_t>(-100 - static_cast<int>(k)));
  put_u16(b, 136, 0xa5a5);
  put_u16(b, 144, 2);  // CMD
  put_u16(b, 146, 3);  // PERFECT
  put_u32(b, 176, 77);
  put_u16(b, 180, 0x7f);
  put_u16(b, 182, 3);  // joint impedance
  put_u16(b, 184, 5);
  put_u16(b, 186, 6);
  for (const FloatField& f : kMeasurementFloats)
    for (std::size_t k = 0; k < f.count; ++k) put_f32(b, f.offset + 4 * k, slot_value(f.offset, k));
  return b;
}

template <std::size_t N>
void expect_slots(const std::array<float, N>& v, std::size_t offset) {
  for (std::size_t k = 0; k < N; ++k) EXPECT_EQ(v[k], slot_value(offset, k)) << "field at " << offset << ", element " << k;
}

TEST(FriLwr4Codec, MeasurementFieldsSitAtTheDocumentedOffsets) {
  const std::vector<std::uint8_t> b = measurement_bytes();
  Measurement m;
  ASSERT_EQ(decode_measurement(b.data(), b.size(), m), CodecStatus::kOk);
  EXPECT_EQ(m.header.send_sequence, 1234);
  EXPECT_EQ(m.header.reflected_sequence, 999);
  EXPECT_EQ(m.header.packet_size, kMeasurementSize);
  EXPECT_EQ(m.header.datagram_id, kMeasurementId);
  expect_slots(m.krl.real, 8);
  for (std::size_t k = 0; k < 16; ++k) EXPECT_EQ(m.krl.integer[k], -100 - static_cast<int>(k));
  EXPECT_EQ(m.krl.boolean, 0xa5a5);
  EXPECT_EQ(m.timestamp, slot_value(140, 0));
  EXPECT_EQ(m.state, State::kCommand);
  EXPECT_EQ(m.quality, Quality::kPerfect);
  EXPECT_EQ(m.desired_measurement_period, slot_value(148, 0));
  EXPECT_EQ(m.desired_command_period, slot_value(152, 0));
  EXPECT_EQ(m.safety_limits, slot_value(156, 0));
  EXPECT_EQ(m.statistics.answer_rate, slot_value(160, 0));
  EXPECT_EQ(m.statistics.latency, slot_value(160, 1));
  EXPECT_EQ(m.statistics.jitter, slot_value(160, 2));
  EXPECT_EQ(m.statistics.miss_rate, slot_value(160, 3));
  EXPECT_EQ(m.statistics.miss_counter, 77u);
  EXPECT_EQ(m.power, 0x7f);
  EXPECT_EQ(m.control, ControlStrategy::kJointImpedance);
  EXPECT_EQ(m.error, 5);
  EXPECT_EQ(m.warning, 6);
  expect_slots(m.temperature, 188);
  expect_slots(m.measured_joint_position, 216);
  expect_slots(m.measured_cartesian_pose, 244);
  expect_slots(m.commanded_joint_position, 292);
  expect_slots(m.commanded_joint_position_offset, 320);
  expect_slots(m.commanded_cartesian_pose, 348);
  expect_slots(m.commanded_cartesian_pose_offset, 396);
  expect_slots(m.measured_joint_torque, 444);
  expect_slots(m.estimated_external_joint_torque, 472);
  expect_slots(m.estimated_external_tcp_wrench, 500);
  expect_slots(m.jacobian, 524);
  expect_slots(m.mass_matrix, 692);
  expect_slots(m.gravity, 888);
  // And back, byte for byte.
  std::vector<std::uint8_t> out(kMeasurementSize, 0xee);
  ASSERT_EQ(encode_measurement(m, out.data(), out.size()), CodecStatus::kOk);
  EXPECT_EQ(out, b);
}

TEST(FriLwr4Codec, CommandFieldsSitAtTheDocumentedOffsets) {
  constexpr FloatField kCommandFloats[] = {{144, 7}, {172, 12}, {220, 7}, {248, 6},
                                           {272, 7}, {300, 7},  {328, 6}, {352, 6}};
  std::vector<std::uint8_t> b(kCommandSize, 0);
  put_u16(b, 0, 7);
  put_u16(b, 2, 1234);
  put_u16(b, 4, kCommandSize);
  put_u16(b, 6, kCommandId);
  put_u32(b, 140, command_flags::kJointPosition | command_flags::kJointTorque);
  for (const FloatField& f : kCommandFloats)
    for (std::size_t k = 0; k < f.count; ++k) put_f32(b, f.offset + 4 * k, slot_value(f.offset, k));
  Command c;
  ASSERT_EQ(decode_command(b.data(), b.size(), c), CodecStatus::kOk);
  EXPECT_EQ(c.header.send_sequence, 7);
  EXPECT_EQ(c.header.reflected_sequence, 1234);
  EXPECT_EQ(c.flags, 0x5u);
  expect_slots(c.joint_position, 144);
  expect_slots(c.cartesian_pose, 172);
  expect_slots(c.additional_joint_torque, 220);
  expect_slots(c.additional_tcp_wrench, 248);
  expect_slots(c.joint_stiffness, 272);
  expect_slots(c.joint_damping, 300);
  expect_slots(c.cartesian_stiffness, 328);
  expect_slots(c.cartesian_damping, 352);
  std::vector<std::uint8_t> out(kCommandSize, 0xee);
  ASSERT_EQ(encode_command(c, out.data(), out.size()), CodecStatus::kOk);
  EXPECT_EQ(out, b);
}

TEST(FriLwr4Codec, OnlyExactSizesIdsAndPacketSizesDecode) {
  std::vector<std::uint8_t> b = measurement_bytes();
  Measurement m;
  EXPECT_EQ(decode_measurement(b.data(), b.size() - 1, m), CodecStatus::kWrongSize);
  EXPECT_EQ(decode_measurement(nullptr, b.size(), m), CodecStatus::kWrongSize);
  std::vector<std::uint8_t> longer = b;
  longer.push_back(0);
  EXPECT_EQ(decode_measurement(longer.data(), longer.size(), m), CodecStatus::kWrongSize);
  std::vector<std::uint8_t> wrong_id = b;
  put_u16(wrong_id, 6, kCommandId);
  EXPECT_EQ(decode_measurement(wrong_id.data(), wrong_id.size(), m), CodecStatus::kWrongDatagramId);
  std::vector<std::uint8_t> wrong_packet_size = b;
  put_u16(wrong_packet_size, 4, kMeasurementSize - 4);
  EXPECT_EQ(decode_measurement(wrong_packet_size.data(), wrong_packet_size.size(), m), CodecStatus::kWrongPacketSize);
  for (const std::size_t offset : {std::size_t{144}, std::size_t{146}, std::size_t{182}}) {
    std::vector<std::uint8_t> bad_enum = b;
    put_u16(bad_enum, offset, 4);
    EXPECT_EQ(decode_measurement(bad_enum.data(), bad_enum.size(), m), CodecStatus::kBadEnumValue) << offset;
  }
  // A command is not a measurement, and the other way round.
  Command c;
  EXPECT_EQ(decode_command(b.data(), b.size(), c), CodecStatus::kWrongSize);
  std::vector<std::uint8_t> command(kCommandSize, 0);
  put_u16(command, 4, kCommandSize);
  put_u16(command, 6, kMeasurementId);
  EXPECT_EQ(decode_command(command.data(), command.size(), c), CodecStatus::kWrongDatagramId);
  std::uint8_t small[kCommandSize - 1];
  EXPECT_EQ(encode_command(c, small, sizeof small), CodecStatus::kBufferTooSmall);
  EXPECT_EQ(encode_measurement(m, small, sizeof small), CodecStatus::kBufferTooSmall);
}

TEST(FriLwr4Codec, RandomDatagramsRoundTripByteForByte) {
  std::mt19937_64 rng(41);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::uint8_t> b(kMeasurementSize);
    for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
    put_u16(b, 4, kMeasurementSize);
    put_u16(b, 6, kMeasurementId);
    put_u16(b, 138, 0);  // the fill the encoder writes as zero
    put_u16(b, 144, static_cast<std::uint16_t>(trial % 3));
    put_u16(b, 146, static_cast<std::uint16_t>(trial % 4));
    put_u16(b, 182, static_cast<std::uint16_t>((trial / 4) % 4));
    Measurement m;
    ASSERT_EQ(decode_measurement(b.data(), b.size(), m), CodecStatus::kOk);
    std::vector<std::uint8_t> out(kMeasurementSize);
    ASSERT_EQ(encode_measurement(m, out.data(), out.size()), CodecStatus::kOk);
    // Bytes compare equal even for NaN payloads: the codec moves bits, not values.
    EXPECT_EQ(out, b) << "trial " << trial;
  }
}

TEST(FriLwr4Codec, WrenchAndJacobianComeInXyzOrder) {
  const std::array<float, 6> wire = {1.0F, 2.0F, 3.0F, 30.0F, 20.0F, 10.0F};  // Fx Fy Fz Tz Ty Tx
  const Eigen::Matrix<double, 6, 1> w = tcp_wrench_in_xyz_order(wire);
  EXPECT_EQ(w[0], 1.0);
  EXPECT_EQ(w[1], 2.0);
  EXPECT_EQ(w[2], 3.0);
  EXPECT_EQ(w[3], 10.0);  // Tx
  EXPECT_EQ(w[4], 20.0);  // Ty
  EXPECT_EQ(w[5], 30.0);  // Tz
  EXPECT_EQ(tcp_wrench_to_wire_order(w), wire);
  std::array<float, 42> jacobian{};
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < kJoints; ++c) jacobian[static_cast<std::size_t>(r * kJoints + c)] = static_cast<float>(10 * r + c);
  const Eigen::Matrix<double, 6, kJoints> j = jacobian_in_xyz_order(jacobian);
  const int wire_row_of[6] = {0, 1, 2, 5, 4, 3};  // X Y Z RX RY RZ on the wire rows X Y Z RZ RY RX
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < kJoints; ++c) EXPECT_EQ(j(r, c), 10.0 * wire_row_of[r] + c) << r << ", " << c;
}

}  // namespace
}  // namespace concerto::fri::lwr4
