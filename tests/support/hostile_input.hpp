// Inputs a file reader must survive (issue 15 B): a FIFO nobody writes to, a stream without
// end, a huge sparse file; shared by the QP and chain-table reader suites. Not RT.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <future>
#include <streambuf>
#include <string>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>

#include <gtest/gtest.h>

namespace concerto::test {

// A path in the test's temporary folder named after the running test, removed with the object.
class TemporaryPath {
 public:
  explicit TemporaryPath(const char* suffix) {
    std::string name = "concerto_";
    name += ::testing::UnitTest::GetInstance()->current_test_info()->name();
    name += suffix;
    path_ = std::filesystem::path(::testing::TempDir()) / name;
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  ~TemporaryPath() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

// A FIFO nobody writes to: opening it for reading without O_NONBLOCK blocks until a writer
// comes, reading it without end of file never returns.
class TemporaryFifo : public TemporaryPath {
 public:
  TemporaryFifo() : TemporaryPath(".fifo") { created_ = ::mkfifo(path().c_str(), 0600) == 0; }
  [[nodiscard]] bool created() const noexcept { return created_; }

  // Runs `read` on a thread and returns its result if it returns within `deadline`. If it
  // is still blocked then, a writer opens the FIFO and closes it (the reader then sees
  // end of file) so the thread can be joined and the test fails instead of hanging.
  template <class Read>
  [[nodiscard]] std::pair<bool, std::invoke_result_t<Read>> run_with_deadline(Read read,
                                                                              std::chrono::seconds deadline) const {
    std::packaged_task<std::invoke_result_t<Read>()> task(std::move(read));
    auto result = task.get_future();
    std::thread reader(std::move(task));
    const bool in_time = result.wait_for(deadline) == std::future_status::ready;
    while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      const int fd = ::open(path().c_str(), O_WRONLY | O_NONBLOCK);  // fails until the reader has it open
      if (fd >= 0) ::close(fd);
    }
    reader.join();
    return {in_time, result.get()};
  }

 private:
  bool created_ = false;
};

// A file of `size` zero bytes that takes no disk space (a hole), removed with the object.
class SparseFile : public TemporaryPath {
 public:
  explicit SparseFile(std::uintmax_t size) : TemporaryPath(".sparse") {
    { std::ofstream touch(path()); }
    std::error_code ec;
    std::filesystem::resize_file(path(), size, ec);
    created_ = !ec;
  }
  [[nodiscard]] bool created() const noexcept { return created_; }

 private:
  bool created_ = false;
};

// A stream buffer repeating `line` (which should end in '\n') for `limit` bytes, then
// ending: endless to a reader whose cap is below `limit`, while the limit keeps a reader
// without a cap from running forever (it then fails its test instead of hanging it).
class RepeatingText : public std::streambuf {
 public:
  RepeatingText(std::string line, std::uint64_t limit) : limit_(limit) {
    while (block_.size() < 65536) block_ += line;
  }

 protected:
  int_type underflow() override {
    if (gptr() != nullptr && gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (served_ >= limit_) return traits_type::eof();
    const std::uint64_t n = std::min<std::uint64_t>(block_.size(), limit_ - served_);
    served_ += n;
    char* begin = block_.data();
    setg(begin, begin, begin + n);
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string block_;
  std::uint64_t limit_;
  std::uint64_t served_ = 0;
};

}  // namespace concerto::test
