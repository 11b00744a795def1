// A fixed pool of worker threads for data-parallel loops; the calling thread takes part.
#pragma once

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
  // Calls body(begin, end) on contiguous chunks that cover [0, n), one chunk per thread, and
  // returns when all are done. The chunking depends only on n and size(): results are
  // deterministic whenever body(i) depends only on i.
  void parallel_for(int n, const std::function<void(int, int)>& body);

 private:
  void work(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(int, int)>* body_ = nullptr;
  int n_ = 0;
  int pending_ = 0;
  long generation_ = 0;
  bool stopping_ = false;
};

}  // namespace dppo
