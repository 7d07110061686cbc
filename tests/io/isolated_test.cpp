// Running a reader in a child process (io/isolated.h): its answer comes back whole, its
// Loftsman errors come back with their types and locations, and a crash, a CPU-time or wall-time
// overrun or a silent exit becomes one IoError naming the file.

#include "loftsman/io/isolated.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "loftsman/core/errors.h"

namespace loftsman {
namespace {

TEST(Isolated, TheAnswerComesBackWhole) {
  std::string big(3'000'000, 'x');  // larger than a pipe's buffer
  big[12345] = '\0';
  EXPECT_EQ(run_isolated([&] { return big; }, "f"), big);
  EXPECT_EQ(run_isolated([] { return std::string(); }, "f"), "");
}

TEST(Isolated, ErrorsKeepTheirTypesAndLocations) {
  try {
    run_isolated([]() -> std::string { throw IoError({"a.igs", 7, "/x"}, "bad entity"); }, "f");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.where().file, "a.igs");
    EXPECT_EQ(e.where().line, 7);
    EXPECT_EQ(e.where().json_pointer, "/x");
    EXPECT_EQ(e.reason(), "bad entity");
  }
  EXPECT_THROW(run_isolated([]() -> std::string { throw InvalidModel("m"); }, "f"), InvalidModel);
  EXPECT_THROW(run_isolated([]() -> std::string { throw TopologyError("t"); }, "f"), TopologyError);
  try {
    run_isolated([]() -> std::string { throw 42; }, "f.step");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.where().file, "f.step");
    EXPECT_NE(e.reason().find("not a standard one"), std::string::npos) << e.reason();
  }
}

TEST(Isolated, ACrashIsAnErrorNamingTheFile) {
  try {
    run_isolated(
        []() -> std::string {
          ::raise(SIGSEGV);
          return "unreached";
        },
        "crash.igs");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.where().file, "crash.igs");
    // 11 (SIGSEGV), or 6 where a sanitizer catches it and aborts
    EXPECT_NE(e.reason().find("the reader crashed on it (signal "), std::string::npos)
        << e.reason();
  }
}

TEST(Isolated, TimeLimitsStopTheChild) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    run_isolated(
        []() -> std::string {
          for (;;) ::pause();
        },
        "slow.step", {.cpu_seconds = 60, .wall_seconds = 1, .memory_gib = 8});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(e.reason().find("took longer than 1 s"), std::string::npos) << e.reason();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  try {
    run_isolated(
        []() -> std::string {
          volatile unsigned long x = 0;
          for (;;) x = x + 1;
        },
        "busy.step", {.cpu_seconds = 1, .wall_seconds = 60, .memory_gib = 8});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(e.reason().find("more than 1 s of CPU time"), std::string::npos) << e.reason();
  }
}

TEST(Isolated, AnExitWithoutAnAnswerIsAnError) {
  try {
    run_isolated([]() -> std::string { ::_exit(3); }, "gone.stl");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(e.reason().find("without an answer (exit status 3)"), std::string::npos)
        << e.reason();
  }
}

}  // namespace
}  // namespace loftsman
