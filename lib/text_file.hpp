// The one way the readers in lib/ take text in: a regular file opened without blocking, and
// lines read from it (or from any stream) under a size cap and a line-length cap. Not RT.
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

namespace concerto::io {

// The caps of one text format, in bytes; each format's public header states its values
// and why. Both bound the work and the memory a reader spends on any input: a file above
// max_bytes is refused before it is read, a stream stops there, and a reader holds one
// line of at most max_line_bytes at a time.
struct TextCaps {
  std::int64_t max_bytes = 0;       // the whole file or stream, '\n's included
  std::int64_t max_line_bytes = 0;  // one line, not counting its '\n'
};

enum class OpenFailure : std::uint8_t {
  kNone,
  kNotFound,    // no file at the path
  kDirectory,   // the path is a directory
  kNotRegular,  // a FIFO, socket or device: never read (it may block, or never end)
  kTooLarge,    // a regular file above TextCaps::max_bytes
  kUnreadable,  // exists, but cannot be opened for reading
};

[[nodiscard]] const char* to_string(OpenFailure f) noexcept;

// A regular file opened for reading, or the reason it was not. The path is examined with
// stat() first, so a device or FIFO is never opened (opening one may block until a writer
// comes, or act: a tape rewinds, a watchdog arms); what is then opened, with O_NONBLOCK, is
// checked again with fstat(), so a path replaced by a FIFO in between cannot block either
// (O_NONBLOCK means nothing to a regular file). A read error sets the stream's badbit.
class TextFile {
 public:
  TextFile(const std::filesystem::path& path, const TextCaps& caps);
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;

  [[nodiscard]] OpenFailure failure() const noexcept { return failure_; }
  // Why it was not opened, for a message after the path: "no such file", "is a directory",
  // "is not a regular file (a FIFO)", "the file is N bytes, above the reader's cap of M
  // bytes", "cannot open the file for reading"; empty when opened.
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }
  // The file's text when failure() is kNone (an empty stream otherwise).
  [[nodiscard]] std::istream& stream() noexcept { return stream_; }

 private:
  // A read-only stream buffer over the descriptor, which it closes.
  class Descriptor : public std::streambuf {
   public:
    Descriptor() = default;
    Descriptor(const Descriptor&) = delete;
    Descriptor& operator=(const Descriptor&) = delete;
    ~Descriptor() override;
    void attach(int fd);

   protected:
    int_type underflow() override;

   private:
    int fd_ = -1;
    std::vector<char> data_;
  };

  void refuse(OpenFailure failure, std::string reason);

  Descriptor descriptor_;
  std::istream stream_{nullptr};
  OpenFailure failure_ = OpenFailure::kNone;
  std::string reason_;
};

enum class LineStatus : std::uint8_t {
  kLine,         // line() holds the next line
  kEnd,          // the text ended (after its last line)
  kLineTooLong,  // line_number() is longer than max_line_bytes
  kTooLarge,     // the text passes max_bytes at line_number()
  kReadError,    // the stream failed after line_number()
};

// The lines of a stream, each at most caps.max_line_bytes long, the stream at most
// caps.max_bytes: the first line or byte beyond a cap stops the reading with its status
// (later calls return the same). The one line buffer (max_line_bytes + 1) is allocated
// once; nothing else is, whatever the input.
class LineReader {
 public:
  LineReader(std::istream& in, const TextCaps& caps);

  [[nodiscard]] LineStatus next();
  // The line last read, without its '\n' (a '\r' before it is kept); valid until next().
  [[nodiscard]] std::string_view line() const noexcept { return {buffer_.data(), length_}; }
  // 1-based number of the line last read, or of the one that broke a cap; the count of
  // lines read at kEnd and kReadError.
  [[nodiscard]] int line_number() const noexcept { return line_number_; }
  [[nodiscard]] const TextCaps& caps() const noexcept { return caps_; }
  // Why the reading stopped, for a message after the position: "the line is longer than
  // the reader's cap of N bytes", "the text passes the reader's cap of N bytes at this
  // line", "read error after line N"; empty while lines are read.
  [[nodiscard]] std::string stop_reason() const;

 private:
  LineStatus stop(LineStatus status) noexcept { return stop_ = status; }

  std::istream& in_;
  TextCaps caps_;
  std::vector<char> buffer_;
  std::size_t length_ = 0;
  std::int64_t bytes_ = 0;
  int line_number_ = 0;
  LineStatus stop_ = LineStatus::kLine;
};

}  // namespace concerto::io
