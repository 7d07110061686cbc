#include "loftsman/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <system_error>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

namespace fs = std::filesystem;

/// The largest file read_file reads (a 10^6-point model is about 200 MiB of JSON).
constexpr std::uint64_t kMaxReadBytes = 4ull << 30;

// `err` is an errno value, read by the caller before anything else can change it.
[[noreturn]] void fail(const fs::path& path, const std::string& what, int err) {
  throw IoError(FileLocation{path.string(), 0, ""},
                what + ": " + std::system_category().message(err));
}

// Closes on scope exit and removes the temporary unless it was renamed into place.
class TempFile {
 public:
  TempFile(int fd, fs::path path) : fd_(fd), path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  const fs::path& path() const { return path_; }
  /// close() reports deferred write errors (NFS, quotas), so its result matters.
  int close() {
    const int r = ::close(fd_);
    fd_ = -1;
    return r;
  }
  void commit() { committed_ = true; }

 private:
  int fd_;
  fs::path path_;
  bool committed_ = false;
};

// A name beside the target that no other writer (thread or process) picks at the same time;
// O_EXCL makes a collision with a stale file fail instead of clobbering it.
fs::path temp_name(const fs::path& target, unsigned attempt) {
  static std::atomic<unsigned> counter{0};
  std::string name(1, '.');
  name += target.filename().string();
  name += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++) + "." +
          std::to_string(attempt);
  fs::path p = target;
  p.replace_filename(name);
  return p;
}

// Temporaries of this target left by writers that were killed (kill -9 skips every cleanup):
// ".NAME.tmp.PID...." whose process is gone. A live writer's file is left alone.
void remove_stale_temporaries(const fs::path& target) {
  std::string prefix(1, '.');  // appended, not a + chain: GCC 12's -Wrestrict misfires on those
  prefix.append(target.filename().string()).append(".tmp.");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    if (dot == 0 || dot == std::string::npos) continue;
    const std::string pid_text = rest.substr(0, dot);
    if (pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid == ::getpid()) continue;  // this process's own writers, perhaps in other threads
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

}  // namespace

void write_file_atomic(const fs::path& path_in, std::string_view contents) {
  if (path_in.empty() || !path_in.has_filename())
    throw IoError(FileLocation{path_in.string(), 0, ""}, "not a file name");
  // Replace the file a symbolic link points to, not the link.
  fs::path path = path_in;
  std::error_code ec;
  // A dangling link too: its target is made, the link kept. Chains are followed a few steps.
  for (int hops = 0; hops < 8 && fs::is_symlink(fs::symlink_status(path, ec)); ++hops) {
    const fs::path target = fs::read_symlink(path, ec);
    if (ec) break;
    path = target.is_absolute() ? target : path.parent_path() / target;
  }
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  remove_stale_temporaries(path);

  int fd = -1;
  fs::path tmp;
  for (unsigned attempt = 0; fd < 0; ++attempt) {
    tmp = temp_name(path, attempt);
    // 0666 filtered by the umask, as for any new file; an existing file's mode is kept below.
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt > 100)) {
      const int err = errno;
      if (err == ENOENT)
        fail(path_in, "cannot write: the directory " + dir.string() + " does not exist", err);
      fail(path_in, "cannot create a temporary file in " + dir.string(), err);
    }
  }
  TempFile file(fd, tmp);

  // Keep an existing file's permissions (best effort: some file systems have none to keep).
  struct stat st {};
  const bool replacing = ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
  if (replacing) ::fchmod(file.fd(), st.st_mode & 07777);
  const std::string kept = replacing ? " (the previous contents are kept)" : "";

  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(file.fd(), p, left);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      fail(path_in, "cannot write" + kept, err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(file.fd()) != 0) {
    const int err = errno;
    fail(path_in, "cannot flush to disk" + kept, err);
  }
  if (file.close() != 0) {
    const int err = errno;
    fail(path_in, "cannot write" + kept, err);
  }
  if (::rename(file.path().c_str(), path.c_str()) != 0) {
    const int err = errno;
    fail(path_in, "cannot replace the file" + kept, err);
  }
  file.commit();

  // Make the rename itself durable. Some file systems cannot sync a directory; the data is in
  // place either way, so a failure here is not an error.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string read_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    fail(path, "cannot open", err);
  }
  // Only regular files, and none larger than the limit: a device such as /dev/zero, or a file of
  // gigabytes, would be read without end.
  struct stat st {};
  if (::fstat(fd, &st) == 0 && !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw IoError(FileLocation{path.string(), 0, ""},
                  S_ISDIR(st.st_mode) ? "is a directory, not a file"
                                      : "is not a regular file (a device, a pipe or a socket)");
  }
  if (static_cast<std::uint64_t>(st.st_size) > kMaxReadBytes) {
    ::close(fd);
    throw IoError(FileLocation{path.string(), 0, ""},
                  "is " + std::to_string(st.st_size / (1024 * 1024)) + " MiB, more than the " +
                      std::to_string(kMaxReadBytes / (1024 * 1024)) +
                      " MiB a model or data file may have");
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      ::close(fd);
      fail(path, "cannot read", err);
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

}  // namespace loftsman
