// The regular-file check, the descriptor stream buffer and the capped line reading of
// lib/text_file.hpp. Not RT.
#include "text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <utility>

#include "error_text.hpp"

namespace concerto::io {

namespace {

// Read in pieces of this size: the stream buffer's whole memory.
constexpr std::size_t kReadChunkBytes = 16384;

// What a non-regular file is, for the message.
const char* file_kind(mode_t mode) noexcept {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

}  // namespace

const char* to_string(OpenFailure f) noexcept {
  switch (f) {
    case OpenFailure::kNone: return "opened";
    case OpenFailure::kNotFound: return "no such file";
    case OpenFailure::kDirectory: return "is a directory";
    case OpenFailure::kNotRegular: return "is not a regular file";
    case OpenFailure::kTooLarge: return "the file is above the reader's cap";
    case OpenFailure::kUnreadable: return "cannot open the file for reading";
  }
  return "unknown";
}

TextFile::Descriptor::~Descriptor() {
  if (fd_ >= 0) ::close(fd_);
}

void TextFile::Descriptor::attach(int fd) {
  fd_ = fd;
  data_.resize(kReadChunkBytes);
}

TextFile::Descriptor::int_type TextFile::Descriptor::underflow() {
  if (gptr() != nullptr && gptr() < egptr()) return traits_type::to_int_type(*gptr());
  if (fd_ < 0) return traits_type::eof();
  for (;;) {
    const ssize_t n = ::read(fd_, data_.data(), data_.size());
    if (n > 0) {
      setg(data_.data(), data_.data(), data_.data() + n);
      return traits_type::to_int_type(*gptr());
    }
    if (n == 0) return traits_type::eof();
    // The way a stream buffer reports a failure: the istream catches it and sets badbit.
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "read");
  }
}

void TextFile::refuse(OpenFailure failure, std::string reason) {
  failure_ = failure;
  reason_ = std::move(reason);
}

namespace {

// Whether `st` is a regular file within the cap; the failure and its reason otherwise.
OpenFailure classify(const struct stat& st, const TextCaps& caps, std::string& reason) {
  if (S_ISDIR(st.st_mode)) {
    reason = to_string(OpenFailure::kDirectory);
    return OpenFailure::kDirectory;
  }
  if (!S_ISREG(st.st_mode)) {
    reason = concat("is not a regular file (", file_kind(st.st_mode), ")");
    return OpenFailure::kNotRegular;
  }
  if (static_cast<std::int64_t>(st.st_size) > caps.max_bytes) {
    reason = concat("the file is ", std::to_string(static_cast<std::int64_t>(st.st_size)),
                    " bytes, above the reader's cap of ", std::to_string(caps.max_bytes), " bytes");
    return OpenFailure::kTooLarge;
  }
  return OpenFailure::kNone;
}

// ENOTDIR: a path through a regular file ("file.chain/x") names nothing either.
OpenFailure open_failure(int error) noexcept {
  return error == ENOENT || error == ENOTDIR ? OpenFailure::kNotFound : OpenFailure::kUnreadable;
}

}  // namespace

TextFile::TextFile(const std::filesystem::path& path, const TextCaps& caps) {
  struct stat st {};
  std::string reason;
  if (::stat(path.c_str(), &st) != 0) {
    const OpenFailure f = open_failure(errno);
    refuse(f, to_string(f));
    return;
  }
  if (const OpenFailure f = classify(st, caps, reason); f != OpenFailure::kNone) {
    refuse(f, std::move(reason));
    return;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const OpenFailure f = open_failure(errno);
    refuse(f, to_string(f));
    return;
  }
  descriptor_.attach(fd);  // closed with the object from here on
  if (::fstat(fd, &st) != 0) {
    refuse(OpenFailure::kUnreadable, to_string(OpenFailure::kUnreadable));
    return;
  }
  if (const OpenFailure f = classify(st, caps, reason); f != OpenFailure::kNone) {
    refuse(f, std::move(reason));
    return;
  }
  stream_.rdbuf(&descriptor_);
}

LineReader::LineReader(std::istream& in, const TextCaps& caps)
    : in_(in), caps_(caps), buffer_(static_cast<std::size_t>(caps.max_line_bytes) + 1) {}

LineStatus LineReader::next() {
  if (stop_ != LineStatus::kLine) return stop_;
  length_ = 0;
  if (!in_) return stop(in_.bad() || !in_.eof() ? LineStatus::kReadError : LineStatus::kEnd);
  // Stores at most max_line_bytes characters: a longer line stops with failbit and no
  // '\n' extracted; gcount() counts the '\n' when one was.
  in_.getline(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  const std::streamsize got = in_.gcount();
  if (in_.bad()) return stop(LineStatus::kReadError);
  if (got == 0 && in_.eof()) return stop(LineStatus::kEnd);
  ++line_number_;
  if (in_.fail()) return stop(LineStatus::kLineTooLong);
  bytes_ += got;
  if (bytes_ > caps_.max_bytes) return stop(LineStatus::kTooLarge);
  length_ = static_cast<std::size_t>(got) - (in_.eof() ? 0 : 1);
  return LineStatus::kLine;
}

std::string LineReader::stop_reason() const {
  switch (stop_) {
    case LineStatus::kLine:
    case LineStatus::kEnd: return {};
    case LineStatus::kLineTooLong:
      return concat("the line is longer than the reader's cap of ", std::to_string(caps_.max_line_bytes), " bytes");
    case LineStatus::kTooLarge:
      return concat("the text passes the reader's cap of ", std::to_string(caps_.max_bytes), " bytes at this line");
    case LineStatus::kReadError: return concat("read error after line ", std::to_string(line_number_));
  }
  return {};
}

}  // namespace concerto::io
