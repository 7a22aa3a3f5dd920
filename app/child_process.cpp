#include "child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <system_error>
#include <utility>

#include "meniscus/io/atomic_file.hpp"

extern char** environ;

namespace meniscus {

pid_t spawn_self(const std::vector<std::string>& arguments, const std::filesystem::path& log,
                 bool append_log) {
  // Opened here rather than by the child, so that a log that cannot be written is reported with
  // its path before anything starts. O_CLOEXEC keeps it out of the other children.
  const int fd = ::open(log.c_str(),
                        O_WRONLY | O_CREAT | (append_log ? O_APPEND : O_TRUNC) | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(log, std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  std::vector<char*> argv;
  std::string program = "meniscus";
  argv.push_back(program.data());
  std::vector<std::string> args = arguments;  // posix_spawn takes char* const*
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fd);
  if (error != 0) throw IoError("/proc/self/exe", std::strerror(error), "start");
  return pid;
}

ChildExit wait_for_child() {
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, 0)) < 0 && errno == EINTR) {
  }
  if (pid < 0) throw std::system_error(errno, std::generic_category(), "waitpid");
  ChildExit e;
  e.pid = pid;
  e.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return e;
}

void run_children(std::size_t count, int jobs,
                  const std::function<ChildJob(std::size_t index)>& make_job,
                  const std::function<void(std::size_t index)>& on_start,
                  const std::function<void(std::size_t index, int exit_code, double seconds,
                                           std::size_t finished)>& on_finish) {
  using Clock = std::chrono::steady_clock;
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;  // pid -> index, start
  std::size_t next = 0, done = 0;
  const auto finish_one = [&]() {
    const ChildExit e = wait_for_child();
    const auto it = running.find(e.pid);
    if (it == running.end()) return;
    const std::size_t index = it->second.first;
    const double seconds = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    running.erase(it);
    ++done;
    on_finish(index, e.exit_code, seconds, done);
  };
  try {
    while (done < count) {
      while (next < count && running.size() < static_cast<std::size_t>(jobs)) {
        const ChildJob job = make_job(next);
        const std::filesystem::path dir = job.log.parent_path();
        if (!dir.empty()) {
          std::error_code ec;
          std::filesystem::create_directories(dir, ec);
          if (ec) throw IoError(dir, ec.message(), "create");
        }
        const Clock::time_point start = Clock::now();
        running[spawn_self(job.arguments, job.log, job.append_log)] = {next, start};
        if (on_start) on_start(next);
        ++next;
      }
      finish_one();
    }
  } catch (...) {
    while (!running.empty()) finish_one();  // no orphans left running on the way out
    throw;
  }
}

}  // namespace meniscus
