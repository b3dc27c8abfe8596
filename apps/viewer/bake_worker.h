#pragma once
// Bakes an atmosphere on one worker std::thread while the window keeps drawing, GL-free. The
// newest request wins: a request made while a bake runs cancels that bake (its progress
// callback returns false, bake throws Cancelled) and the worker starts the new one.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <atmolut/lut_set.h>

namespace atmolut::viewer {

class BakeWorker {
 public:
  // Each bake runs with BakeOptions::threads = threads (the bake's own pool, besides the worker).
  explicit BakeWorker(int threads = default_threads());
  ~BakeWorker();  // cancels the running bake and joins the worker
  BakeWorker(const BakeWorker&) = delete;
  BakeWorker& operator=(const BakeWorker&) = delete;

  // One core less than the machine has (at least 1): the window's thread keeps one.
  static int default_threads();
  int threads() const { return threads_; }

  // Queues `params` (bake validates them: invalid ones end as an error) and cancels an older
  // request, queued or baking. Returns the request's number (1, 2, ...).
  std::uint64_t request(AtmosphereParams params);

  struct Progress {
    bool busy = false;         // a request is queued or baking
    std::string stage;         // the bake's current stage ("" before the first report)
    double fraction = 0.0;     // of that stage, 0 to 1
    std::uint64_t request = 0; // the newest request's number
  };
  Progress progress() const;

  struct Result {
    std::uint64_t request = 0;
    std::unique_ptr<LutSet> luts;  // null when the bake failed
    std::string error;             // why it failed
    double seconds = 0.0;          // the bake's wall time
  };
  // The newest request's outcome, once, when it is done; nothing while it runs, or when a newer
  // request superseded it.
  std::optional<Result> take();

  // Bakes stopped by a newer request so far.
  int cancelled_count() const;

 private:
  void run();
  const int threads_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<AtmosphereParams> pending_;
  std::uint64_t requested_ = 0;  // the newest request's number
  bool baking_ = false, stop_ = false;
  std::string stage_;
  double fraction_ = 0.0;
  std::optional<Result> done_;
  int cancelled_ = 0;
  std::thread worker_;  // last: starts after the members it reads
};

}  // namespace atmolut::viewer
