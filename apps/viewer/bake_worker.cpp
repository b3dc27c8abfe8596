#include "bake_worker.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#include <atmolut/error.h>

namespace atmolut::viewer {

int BakeWorker::default_threads() {
  const int cores = int(std::thread::hardware_concurrency());
  return std::max(1, cores - 1);
}

BakeWorker::BakeWorker(int threads) : threads_(std::max(1, threads)), worker_([this] { run(); }) {}

BakeWorker::~BakeWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;  // the running bake's next progress report returns false
  }
  wake_.notify_one();
  worker_.join();
}

std::uint64_t BakeWorker::request(AtmosphereParams params) {
  std::uint64_t number = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = std::move(params);
    number = ++requested_;
    done_.reset();
    stage_.clear();
    fraction_ = 0.0;
  }
  wake_.notify_one();
  return number;
}

BakeWorker::Progress BakeWorker::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Progress{baking_ || pending_.has_value(), stage_, fraction_, requested_};
}

std::optional<BakeWorker::Result> BakeWorker::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Result> out = std::move(done_);
  done_.reset();
  return out;
}

int BakeWorker::cancelled_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cancelled_;
}

void BakeWorker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    const AtmosphereParams params = std::move(*pending_);
    pending_.reset();
    const std::uint64_t number = requested_;
    baking_ = true;
    lock.unlock();

    BakeOptions options;
    options.threads = threads_;
    // Called on this thread by the bake: records the stage, and stops it once a newer request
    // (or the destructor) came.
    options.progress = [this, number](std::string_view stage, double fraction) {
      std::lock_guard<std::mutex> guard(mutex_);
      if (stop_ || requested_ != number) return false;
      stage_ = stage;
      fraction_ = fraction;
      return true;
    };
    Result result;
    result.request = number;
    bool cancelled = false;
    const auto start = std::chrono::steady_clock::now();
    try {
      result.luts = std::make_unique<LutSet>(bake(params, options));
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const std::exception& e) {
      result.error = e.what();
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    lock.lock();
    baking_ = false;
    if (cancelled) ++cancelled_;
    // A bake that finished just as a newer request came is dropped: the newest request wins.
    if (!cancelled && requested_ == number) done_ = std::move(result);
  }
}

}  // namespace atmolut::viewer
