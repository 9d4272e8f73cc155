// The protobuf wire format, by hand: a bounded reader over a byte range and a bounded
// writer into a caller buffer. Neither allocates nor throws; neither touches a byte
// outside its range. Used by the Sunrise FRI (iiwa) codec; knows nothing of its messages.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace concerto::fri {

// The wire types of a tag's low 3 bits. Groups (3, 4) are deprecated but may still be met
// as unknown fields, so the reader can skip them.
enum class WireType : std::uint8_t {
  kVarint = 0,
  kFixed64 = 1,
  kLengthDelimited = 2,
  kStartGroup = 3,
  kEndGroup = 4,
  kFixed32 = 5,
};

// Why a read failed. kBadWireType also covers a tag that is no valid (field, wire type)
// pair: field number 0, a tag wider than 32 bits, wire type 6 or 7, an unmatched end-group.
enum class WireStatus : std::uint8_t {
  kOk,
  kTruncated,        // the range ends inside a value
  kMalformedVarint,  // more than 10 bytes, or a 10th byte carrying bits past 64
  kOverlongLength,   // a length-delimited field whose length runs past the range
  kBadWireType,
  kNestingTooDeep,   // groups nested deeper than the skipper tracks
};

struct WireTag {
  std::uint32_t field_number = 0;
  WireType wire_type = WireType::kVarint;
};

// Reads one byte range front to back. A failed read leaves the position unspecified:
// the caller abandons the range.
class WireReader {
 public:
  constexpr WireReader() noexcept = default;
  constexpr WireReader(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}

  [[nodiscard]] constexpr bool at_end() const noexcept { return position_ >= size_; }
  [[nodiscard]] constexpr std::size_t remaining() const noexcept { return size_ - position_; }

  // Base-128, least significant group first; at most 10 bytes for 64 bits.
  constexpr WireStatus read_varint(std::uint64_t& value) noexcept {
    constexpr std::size_t kMaxVarintBytes = 10;
    value = 0;
    for (std::size_t i = 0; i < kMaxVarintBytes; ++i) {
      if (at_end()) return WireStatus::kTruncated;
      const std::uint8_t byte = data_[position_++];
      // The 10th byte holds bit 63 only; anything more overflows 64 bits.
      if (i == kMaxVarintBytes - 1 && byte > 1) return WireStatus::kMalformedVarint;
      value |= static_cast<std::uint64_t>(byte & 0x7Fu) << (7 * i);
      if ((byte & 0x80u) == 0) return WireStatus::kOk;
    }
    return WireStatus::kMalformedVarint;
  }

  constexpr WireStatus read_byte(std::uint8_t& byte) noexcept {
    if (at_end()) return WireStatus::kTruncated;
    byte = data_[position_++];
    return WireStatus::kOk;
  }

  constexpr WireStatus read_fixed32(std::uint32_t& value) noexcept {
    std::uint64_t wide = 0;
    const WireStatus status = read_little_endian(4, wide);
    value = static_cast<std::uint32_t>(wide);
    return status;
  }

  constexpr WireStatus read_fixed64(std::uint64_t& value) noexcept { return read_little_endian(8, value); }

  // An IEEE 754 binary64 sent as its 8 bytes, little-endian; assembled as an integer and
  // bit_cast, so neither host byte order nor alignment matters.
  constexpr WireStatus read_double(double& value) noexcept {
    std::uint64_t bits = 0;
    const WireStatus status = read_fixed64(bits);
    value = std::bit_cast<double>(bits);
    return status;
  }

  // A tag is a varint of (field_number << 3 | wire_type), at most 32 bits wide.
  constexpr WireStatus read_tag(WireTag& tag) noexcept {
    std::uint64_t raw = 0;
    if (const WireStatus status = read_varint(raw); status != WireStatus::kOk) return status;
    const std::uint64_t wire_type = raw & 0x7u;
    const std::uint64_t field_number = raw >> 3;
    if (raw > std::numeric_limits<std::uint32_t>::max() || field_number == 0 || wire_type > 5) {
      return WireStatus::kBadWireType;
    }
    tag.field_number = static_cast<std::uint32_t>(field_number);
    tag.wire_type = static_cast<WireType>(wire_type);
    return WireStatus::kOk;
  }

  // A length prefix, then that many bytes handed out as their own bounded range.
  constexpr WireStatus read_length_delimited(WireReader& contents) noexcept {
    std::uint64_t length = 0;
    if (const WireStatus status = read_varint(length); status != WireStatus::kOk) return status;
    if (length > remaining()) return WireStatus::kOverlongLength;
    contents = WireReader(data_ + position_, static_cast<std::size_t>(length));
    position_ += static_cast<std::size_t>(length);
    return WireStatus::kOk;
  }

  // Skips the value of a field whose tag was just read: what an unknown field needs.
  constexpr WireStatus skip_value(WireTag tag) noexcept {
    switch (tag.wire_type) {
      case WireType::kVarint: {
        std::uint64_t ignored = 0;
        return read_varint(ignored);
      }
      case WireType::kFixed64: return skip_bytes(8);
      case WireType::kFixed32: return skip_bytes(4);
      case WireType::kLengthDelimited: {
        WireReader ignored;
        return read_length_delimited(ignored);
      }
      case WireType::kStartGroup: return skip_group(tag.field_number);
      case WireType::kEndGroup: return WireStatus::kBadWireType;  // no group is open here
    }
    return WireStatus::kBadWireType;
  }

 private:
  constexpr WireStatus read_little_endian(std::size_t byte_count, std::uint64_t& value) noexcept {
    value = 0;
    if (byte_count > remaining()) return WireStatus::kTruncated;
    for (std::size_t i = 0; i < byte_count; ++i) {
      value |= static_cast<std::uint64_t>(data_[position_ + i]) << (8 * i);
    }
    position_ += byte_count;
    return WireStatus::kOk;
  }

  constexpr WireStatus skip_bytes(std::size_t byte_count) noexcept {
    if (byte_count > remaining()) return WireStatus::kTruncated;
    position_ += byte_count;
    return WireStatus::kOk;
  }

  // Everything up to the end-group tag matching `field_number`, nested groups included.
  // Iterative with a fixed stack of open groups, so hostile nesting cannot exhaust the
  // call stack.
  constexpr WireStatus skip_group(std::uint32_t field_number) noexcept {
    constexpr std::size_t kMaxGroupDepth = 16;
    std::array<std::uint32_t, kMaxGroupDepth> open_groups{};
    std::size_t depth = 0;
    open_groups[depth++] = field_number;
    while (depth > 0) {
      WireTag tag;
      if (const WireStatus status = read_tag(tag); status != WireStatus::kOk) return status;
      if (tag.wire_type == WireType::kEndGroup) {
        if (tag.field_number != open_groups[depth - 1]) return WireStatus::kBadWireType;
        --depth;
      } else if (tag.wire_type == WireType::kStartGroup) {
        if (depth == kMaxGroupDepth) return WireStatus::kNestingTooDeep;
        open_groups[depth++] = tag.field_number;
      } else if (const WireStatus status = skip_value(tag); status != WireStatus::kOk) {
        return status;
      }
    }
    return WireStatus::kOk;
  }

  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t position_ = 0;
};

// Appends to a caller buffer of fixed capacity. Overflow is sticky: the first write that
// does not fit sets it, writes nothing, and every later write is refused too, so an
// encoder may write a whole message and check once. A writer made by size_only() stores
// nothing and only counts, which is how a sub-message's length prefix is known before
// its contents are written.
class WireWriter {
 public:
  constexpr WireWriter(std::uint8_t* out, std::size_t capacity) noexcept : out_(out), capacity_(capacity) {}

  [[nodiscard]] static constexpr WireWriter size_only() noexcept {
    return WireWriter(nullptr, std::numeric_limits<std::size_t>::max());
  }

  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  [[nodiscard]] constexpr bool overflowed() const noexcept { return overflowed_; }

  constexpr bool write_byte(std::uint8_t byte) noexcept {
    if (overflowed_ || size_ >= capacity_) {
      overflowed_ = true;
      return false;
    }
    if (out_ != nullptr) out_[size_] = byte;
    ++size_;
    return true;
  }

  constexpr bool write_varint(std::uint64_t value) noexcept {
    while (value >= 0x80u) {
      if (!write_byte(static_cast<std::uint8_t>((value & 0x7Fu) | 0x80u))) return false;
      value >>= 7;
    }
    return write_byte(static_cast<std::uint8_t>(value));
  }

  // int32 and enum values: a negative one is sign-extended to 64 bits (10 bytes), as
  // protobuf does, so that an int64 reader sees the same number.
  constexpr bool write_signed_varint(std::int32_t value) noexcept {
    return write_varint(static_cast<std::uint64_t>(static_cast<std::int64_t>(value)));
  }

  constexpr bool write_tag(std::uint32_t field_number, WireType wire_type) noexcept {
    return write_varint((static_cast<std::uint64_t>(field_number) << 3) | static_cast<std::uint64_t>(wire_type));
  }

  constexpr bool write_fixed32(std::uint32_t value) noexcept { return write_little_endian(4, value); }
  constexpr bool write_fixed64(std::uint64_t value) noexcept { return write_little_endian(8, value); }
  constexpr bool write_double(double value) noexcept { return write_fixed64(std::bit_cast<std::uint64_t>(value)); }

  // A length-delimited field of raw bytes (a protobuf string or bytes field).
  constexpr bool write_bytes_field(std::uint32_t field_number, const char* bytes, std::size_t length) noexcept {
    if (!write_tag(field_number, WireType::kLengthDelimited) || !write_varint(length)) return false;
    for (std::size_t i = 0; i < length; ++i) {
      if (!write_byte(static_cast<std::uint8_t>(bytes[i]))) return false;
    }
    return true;
  }

  // A sub-message: `write_contents(WireWriter&)` is called once on a counting writer for
  // the length prefix, then once on this writer. It must write the same bytes both times.
  template <typename WriteContents>
  constexpr bool write_message_field(std::uint32_t field_number, const WriteContents& write_contents) noexcept {
    WireWriter counter = size_only();
    write_contents(counter);
    if (!write_tag(field_number, WireType::kLengthDelimited) || !write_varint(counter.size())) return false;
    write_contents(*this);
    return !overflowed_;
  }

 private:
  constexpr bool write_little_endian(std::size_t byte_count, std::uint64_t value) noexcept {
    for (std::size_t i = 0; i < byte_count; ++i) {
      if (!write_byte(static_cast<std::uint8_t>(value >> (8 * i)))) return false;
    }
    return true;
  }

  std::uint8_t* out_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool overflowed_ = false;
};

}  // namespace concerto::fri
