#pragma once
/// \file isolated.h
/// Running a reader of foreign files in a child process, so that a crash, a hang or a runaway
/// allocation inside a library not made for hostile input (OpenCASCADE's IGES, STEP and mesh
/// readers) ends the child, not the program: the parent turns it into an IoError naming the file
/// and what happened.
///
/// The child is a fork() of the caller: it runs `work` with limits on its CPU time and address
/// space and sends back the bytes `work` returns, or the Loftsman error it throws (type, location
/// and reason, rethrown as such in the parent). The parent waits at most `wall_seconds`, then
/// kills it. Call it from a single-threaded part of the program (a forked child has only the
/// calling thread; the readers it runs are single-threaded).

#include <functional>
#include <string>

namespace loftsman {

struct IsolationLimits {
  double cpu_seconds = 120;   ///< the child's CPU time (RLIMIT_CPU)
  double wall_seconds = 300;  ///< waited for in the parent before the child is killed
  double memory_gib = 8;      ///< the child's address space (RLIMIT_AS; not under ASan)
};

/// What work() returned in the child. \throw the child's loftsman::Error with its type (IoError
/// with its location, InvalidModel, InvalidInput, TopologyError, Error); IoError naming `file`
/// when the child was killed by a signal (a crash), ran out of time or memory, or ended without
/// an answer.
std::string run_isolated(const std::function<std::string()>& work, const std::string& file,
                         const IsolationLimits& limits = {});

}  // namespace loftsman
