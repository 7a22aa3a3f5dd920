#pragma once
// Child runs of this same program, for meniscus sweep.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace meniscus {

// Starts /proc/self/exe with `arguments` (argv[1..]), stdin from /dev/null, stdout and stderr
// into `log` (created or truncated). Returns the child's pid; IoError when the log cannot be
// opened or the program not started.
pid_t spawn_self(const std::vector<std::string>& arguments, const std::filesystem::path& log);

struct ChildExit {
  pid_t pid = -1;
  int exit_code = 0;  // 128 + the signal for a child killed by one, as shells report it
};

// Waits for any child to end (std::system_error when there is none).
ChildExit wait_for_child();

}  // namespace meniscus
