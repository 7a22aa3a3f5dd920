#pragma once
// Exit codes of the meniscus program, documented in the README.
namespace meniscus {
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;    // anything unexpected
inline constexpr int kExitUsage = 2;      // bad command line
inline constexpr int kExitBadCase = 3;    // the case file (or a --set) is invalid
inline constexpr int kExitIo = 4;         // a file could not be written or read
inline constexpr int kExitNumerical = 5;  // the run stopped on a numerical failure
inline constexpr int kExitInterrupted = 6;  // stopped by SIGINT / SIGTERM, checkpoint written
inline constexpr int kExitBadCheckpoint = 7;  // --resume found no checkpoint that verifies
// A second SIGINT / SIGTERM ends the process at once with 128 + the signal number.
}  // namespace meniscus
