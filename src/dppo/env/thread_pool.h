// A fixed pool of worker threads for data-parallel loops; the calling thread takes part.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dppo {

class ThreadPool {
 public:
  explicit ThreadPool(int num_threads);  // total threads including the caller; 0 = all cores
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls body(begin, end) on contiguous blocks that cover [0, n) and returns when all are done.
  // Threads take blocks as they become free (items can cost very different times, e.g. a robot
  // falling versus one standing); results are deterministic whenever body(i) depends only on i.
  void parallel_for(int n, const std::function<void(int, int)>& body);

 private:
  void work();
  void run_blocks();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(int, int)>* body_ = nullptr;
  int n_ = 0;
  int block_ = 1;
  std::atomic<int> next_{0};  // first index of the next block to take
  int pending_ = 0;
  long generation_ = 0;
  bool stopping_ = false;
};

}  // namespace dppo
