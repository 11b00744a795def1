#include "launch_ranks.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "dppo/distributed/world.h"

namespace dppo::cli {

namespace {

std::vector<pid_t> g_ranks;

// A signal sent to the launcher alone (kill PID) is passed on to every rank, once; one typed at
// the terminal already reached the ranks, which share the launcher's process group.
void forward_signal(int signal, siginfo_t* info, void*) {
  static bool forwarded = false;
  if (forwarded || info->si_code == SI_KERNEL) return;
  forwarded = true;
  for (const pid_t pid : g_ranks) kill(pid, signal);
}

// This process's command line without --nproc N / --nproc=N.
std::vector<std::string> own_arguments_without_nproc() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  for (size_t start = 0; start < all.size();) {
    const size_t end = all.find('\0', start);
    args.push_back(all.substr(start, end - start));
    start = end == std::string::npos ? all.size() : end + 1;
  }
  std::vector<std::string> kept;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--nproc") {
      ++i;
    } else if (args[i].rfind("--nproc=", 0) != 0) {
      kept.push_back(args[i]);
    }
  }
  return kept;
}

[[noreturn]] void exec_rank(const std::vector<std::string>& args, int rank, int nproc,
                            const std::string& addr, const std::string& port) {
  setenv("RANK", std::to_string(rank).c_str(), 1);
  setenv("LOCAL_RANK", std::to_string(rank).c_str(), 1);
  setenv("WORLD_SIZE", std::to_string(nproc).c_str(), 1);
  setenv("LOCAL_WORLD_SIZE", std::to_string(nproc).c_str(),
         1);  // threads = 0: a share of the cores
  setenv("MASTER_ADDR", addr.c_str(), 1);
  setenv("MASTER_PORT", port.c_str(), 1);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv("/proc/self/exe", argv.data());
  std::perror("dppo: cannot start a rank");
  _exit(127);
}

int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

int launch_local_ranks(int nproc) {
  if (std::getenv("RANK")) {
    throw std::invalid_argument("--nproc starts the ranks itself: do not set RANK with it");
  }
  const auto args = own_arguments_without_nproc();
  const char* addr_env = std::getenv("MASTER_ADDR");
  const char* port_env = std::getenv("MASTER_PORT");
  const std::string addr = addr_env ? addr_env : "127.0.0.1";
  const std::string port = port_env ? port_env : std::to_string(free_local_port());
  struct sigaction action {};
  action.sa_sigaction = forward_signal;
  action.sa_flags = SA_SIGINFO | SA_RESTART;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::fflush(stdout);
  for (int rank = 0; rank < nproc; ++rank) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("cannot start rank " + std::to_string(rank));
    if (pid == 0) exec_rank(args, rank, nproc, addr, port);
    g_ranks.push_back(pid);
    std::printf("rank %d: pid %d\n", rank, static_cast<int>(pid));
  }
  std::printf("%d ranks, rendezvous on %s:%s\n", nproc, addr.c_str(), port.c_str());
  std::fflush(stdout);
  int result = 0;
  for (int rank = 0; rank < nproc; ++rank) {
    int status = 0;
    while (waitpid(g_ranks[rank], &status, 0) < 0 && errno == EINTR) {
    }
    const int code = exit_code(status);
    if (code != 0 && (result == 0 || result == 130)) result = code;
  }
  return result;
}

}  // namespace dppo::cli
