#pragma once
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "atmolut/error.h"

namespace atmolut::detail {

template <class Body>
void parallel_for(int count, const BakeOptions& options, std::string_view stage, Body&& body) {
  const int threads = std::min(resolve_thread_count(options.threads), std::max(count, 1));
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](bool reporter) {
    int last_reported = 0;
    const int report_every = std::max(1, count / 100);
    while (!stop.load(std::memory_order_relaxed)) {
      const int i = next.fetch_add(1);
      if (i >= count) break;
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      const int d = done.fetch_add(1) + 1;
      if (reporter && options.progress && d - last_reported >= report_every) {
        last_reported = d;
        if (!options.progress(stage, static_cast<double>(d) / count)) stop = true;
      }
    }
  };
  if (options.progress && !options.progress(stage, 0.0)) throw Cancelled();
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (stop) throw Cancelled();
  if (options.progress && !options.progress(stage, 1.0)) throw Cancelled();
}

}  // namespace atmolut::detail
