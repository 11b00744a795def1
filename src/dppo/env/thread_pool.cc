#include "dppo/env/thread_pool.h"

#include <algorithm>

#include "dppo/util/threads.h"

namespace dppo {

ThreadPool::ThreadPool(int num_threads) {
  const int count = resolve_threads(num_threads);
  for (int i = 1; i < count; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::run_blocks() {
  for (int begin = next_.fetch_add(block_); begin < n_; begin = next_.fetch_add(block_)) {
    (*body_)(begin, std::min(begin + block_, n_));
  }
}

void ThreadPool::parallel_for(int n, const std::function<void(int, int)>& body) {
  if (n <= 0) return;
  if (workers_.empty() || n < 2) {
    body(0, n);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    body_ = &body;
    n_ = n;
    block_ = std::max(1, n / (8 * size()));  // ~8 blocks per thread balance uneven items
    next_.store(0);
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  run_blocks();
  std::unique_lock lock(mutex_);
  finished_.wait(lock, [this] { return pending_ == 0; });
}

void ThreadPool::work() {
  long seen = 0;
  while (true) {
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    lock.unlock();
    run_blocks();
    lock.lock();
    if (--pending_ == 0) finished_.notify_one();
  }
}

}  // namespace dppo
