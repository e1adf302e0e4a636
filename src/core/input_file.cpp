// Bounded reading of input files with POSIX calls: the type and size are known before anything is read, a
// FIFO is never opened for reading (which would block until a writer comes), and a file that grows while
// it is read is still cut off at the limit.
#include "laserseq/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>

#include "laserseq/core/error.hpp"

namespace laserseq {

namespace {

const char* type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw Error(file.string() + ": " + what);
}

std::string too_large(std::uint64_t size, std::uint64_t max_bytes, std::string_view kind) {
  return std::to_string(size) + " bytes, more than the limit for " + std::string(kind) + " files (" +
         std::to_string(max_bytes) + " bytes; raise laserseq::ReadLimits to read it)";
}

// Closes the descriptor on every path.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_input_file(const std::filesystem::path& file, std::uint64_t max_bytes, std::string_view kind) {
  const std::string what = std::string(kind) + " file";
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR) fail(file, "the " + what + " does not exist");
    fail(file, "cannot access the " + what + ": " + std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) fail(file, std::string("is ") + type_name(st.st_mode) + ", expected a " + what);
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    fail(file, "the " + what + " has " + too_large(static_cast<std::uint64_t>(st.st_size), max_bytes, kind));
  // O_NONBLOCK: should the path have become a FIFO since the stat, opening it does not wait for a writer.
  Descriptor d;
  d.fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (d.fd < 0) fail(file, "cannot open the " + what + " for reading: " + std::strerror(errno));
  if (::fstat(d.fd, &st) != 0) fail(file, "cannot access the " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(file, std::string("is ") + type_name(st.st_mode) + ", expected a " + what);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) fail(file, "the " + what + " has " + too_large(size, max_bytes, kind));
  std::string bytes;
  try {
    bytes.resize(static_cast<std::size_t>(size));
  } catch (const std::bad_alloc&) {
    fail(file, "not enough memory to read the " + what + " (" + std::to_string(size) + " bytes)");
  }
  std::size_t got = 0;
  for (;;) {
    if (got == bytes.size()) {
      // The file may have grown since fstat: read on, up to the limit.
      if (bytes.size() >= max_bytes) {
        char probe = 0;
        const ssize_t r = ::read(d.fd, &probe, 1);
        if (r > 0) fail(file, "the " + what + " grew while it was read to more than " + std::to_string(max_bytes) +
                                  " bytes (the limit for " + std::string(kind) + " files)");
        if (r < 0 && errno == EINTR) continue;
        break;
      }
      const std::size_t grow = std::min<std::uint64_t>(max_bytes, bytes.size() + 65536);
      bytes.resize(grow);
    }
    const ssize_t r = ::read(d.fd, bytes.data() + got, bytes.size() - got);
    if (r < 0) {
      if (errno == EINTR) continue;
      fail(file, "cannot read the " + what + ": " + std::strerror(errno));
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  bytes.resize(got);
  return bytes;
}

}  // namespace laserseq
