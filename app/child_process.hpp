#pragma once
// Child runs of this same program, for meniscus sweep and meniscus validate-paper.
#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace meniscus {

// Starts /proc/self/exe with `arguments` (argv[1..]), stdin from /dev/null, stdout and stderr
// into `log` (created, then truncated or appended to). Returns the child's pid; IoError when the
// log cannot be opened or the program not started.
pid_t spawn_self(const std::vector<std::string>& arguments, const std::filesystem::path& log,
                 bool append_log = false);

struct ChildExit {
  pid_t pid = -1;
  int exit_code = 0;  // 128 + the signal for a child killed by one, as shells report it
};

// Waits for any child to end (std::system_error when there is none).
ChildExit wait_for_child();

// One child of run_children: its arguments (argv[1..]) and the log its output goes to.
struct ChildJob {
  std::vector<std::string> arguments;
  std::filesystem::path log;
  bool append_log = false;  // add to an existing log rather than start it again
};

// Runs `count` children of this program, at most `jobs` at a time, started in the order
// 0 .. count-1. For each, `make_job(i)` gives its arguments and log; the log's folder is created
// (IoError when it cannot be), the child started with spawn_self, then `on_start(i)` called (may
// be empty). As each ends, `on_finish(i, exit_code, seconds, finished)` is called, `finished`
// being how many have ended so far, this one included. Returns when all have ended. On an
// exception (from a callback, a folder, a start, a wait) every child still running is waited
// for, with its on_finish, before the exception goes on: no orphans are left running.
void run_children(std::size_t count, int jobs,
                  const std::function<ChildJob(std::size_t index)>& make_job,
                  const std::function<void(std::size_t index)>& on_start,
                  const std::function<void(std::size_t index, int exit_code, double seconds,
                                           std::size_t finished)>& on_finish);

}  // namespace meniscus
