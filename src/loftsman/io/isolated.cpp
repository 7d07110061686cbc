#include "loftsman/io/isolated.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

// ASan reserves terabytes of address space for its shadow memory, so RLIMIT_AS cannot be used
// under it (the CPU and wall limits still hold).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressLimit = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressLimit = false;
#else
constexpr bool kAddressLimit = true;
#endif
#else
constexpr bool kAddressLimit = true;
#endif

void write_all(int fd, const std::string& s) {
  const char* p = s.data();
  std::size_t left = s.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the parent is gone; nothing to tell
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

// The child's answer: 'O' and the bytes, or 'E', a type letter and the error's fields.
[[noreturn]] void child(int fd, const std::function<std::string()>& work,
                        const IsolationLimits& limits) {
  // The reader's own messages (and a sanitizer's report of its crash) are not the user's: the
  // parent says what happened in one line.
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::close(null);
  }
  const auto cpu = static_cast<rlim_t>(std::ceil(limits.cpu_seconds));
  rlimit r{cpu, cpu + 2};  // SIGXCPU at the soft limit, SIGKILL at the hard one
  ::setrlimit(RLIMIT_CPU, &r);
  if (kAddressLimit) {
    const auto bytes = static_cast<rlim_t>(limits.memory_gib * 1024.0 * 1024.0 * 1024.0);
    rlimit m{bytes, bytes};
    ::setrlimit(RLIMIT_AS, &m);
  }
  std::string answer;
  const char sep = '\0';
  try {
    answer = "O" + work();
  } catch (const IoError& e) {
    answer = "EI";
    answer.append(e.where().file).append(1, sep);
    answer.append(std::to_string(e.where().line)).append(1, sep);
    answer.append(e.where().json_pointer).append(1, sep);
    answer.append(e.reason());
  } catch (const InvalidModel& e) {
    answer = std::string("EM") + e.what();
  } catch (const InvalidInput& e) {
    answer = std::string("EN") + e.what();
  } catch (const TopologyError& e) {
    answer = std::string("ET") + e.what();
  } catch (const Error& e) {
    answer = std::string("EG") + e.what();
  } catch (const std::bad_alloc&) {
    answer = "ESran out of memory (the limit is " + std::to_string(limits.memory_gib) + " GiB)";
  } catch (const std::exception& e) {
    answer = std::string("ES") + e.what();
  } catch (...) {
    answer = "ESan exception that is not a standard one (from OpenCASCADE)";
  }
  write_all(fd, answer);
  ::close(fd);
  ::_exit(0);  // no atexit handlers, no flushing of the parent's buffers twice
}

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(", ") + name : std::string());
}

}  // namespace

std::string run_isolated(const std::function<std::string()>& work, const std::string& file,
                         const IsolationLimits& limits) {
  int fds[2];
  if (::pipe(fds) != 0)
    throw IoError({file, 0, ""}, std::string("cannot start the reader: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw IoError({file, 0, ""}, std::string("cannot start the reader: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], work, limits);
  }
  ::close(fds[1]);

  // Read the answer until the child closes its end, or the wall limit passes.
  std::string answer;
  bool timed_out = false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(limits.wall_seconds);
  char buf[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw IoError({file, 0, ""}, "reading it took longer than " +
                                     std::to_string(static_cast<int>(limits.wall_seconds)) +
                                     " s and was stopped: the file is malformed or too large");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU || (sig == SIGKILL && answer.empty()))
      throw IoError({file, 0, ""}, "reading it used more than " +
                                       std::to_string(static_cast<int>(limits.cpu_seconds)) +
                                       " s of CPU time and was stopped: the file is malformed "
                                       "or too large");
    throw IoError({file, 0, ""}, "the reader crashed on it (" + signal_text(sig) +
                                     "): the file is malformed or damaged, so nothing was read");
  }
  if (answer.empty() || (answer[0] != 'O' && answer[0] != 'E') ||
      (answer[0] == 'E' && answer.size() < 2))
    throw IoError({file, 0, ""}, "the reader ended without an answer (exit status " +
                                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                     "): the file is malformed or damaged");
  if (answer[0] == 'O') return answer.substr(1);
  const std::string body = answer.substr(2);
  switch (answer[1]) {
    case 'I': {
      // file \0 line \0 pointer \0 reason
      const std::size_t a = body.find('\0'), b = body.find('\0', a + 1), c = body.find('\0', b + 1);
      if (c == std::string::npos) break;
      int line = 0;
      try {
        line = std::stoi(body.substr(a + 1, b - a - 1));
      } catch (const std::exception&) {
      }
      throw IoError({body.substr(0, a), line, body.substr(b + 1, c - b - 1)}, body.substr(c + 1));
    }
    case 'M':
      throw InvalidModel(body);
    case 'N':
      throw InvalidInput(body);
    case 'T':
      throw TopologyError(body);
    case 'G':
      throw Error(body);
    default:
      break;
  }
  throw IoError({file, 0, ""}, body);
}

}  // namespace loftsman
