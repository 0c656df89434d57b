#pragma once
// Work split into numbered chunks run on several threads. Each chunk's result
// must depend on the chunk number alone (its own random stream, its own
// output slots), so that the result is the same whatever the thread count.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace modyn::detail {

// Threads to use for `requested` (0: every core), never more than the chunks.
inline int threadCount(int requested, std::size_t chunks) {
  int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(n, 1);
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(n), std::max<std::size_t>(chunks, 1)));
}

// Runs work(chunk, worker) for every chunk in [0, chunks) on `threads`
// workers (worker in [0, threads): index per-thread state with it), chunks
// handed out in order. The calling thread reports progress(done, chunks)
// about ten times a second and once at the end. The first exception a chunk
// throws stops the handing out and is rethrown here.
template <class Work>
void runChunks(std::size_t chunks, int threads, Work&& work,
               const std::function<void(std::size_t, std::size_t)>& progress) {
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;  // guards error; the condition's
  std::condition_variable finished;
  int running = threads;
  auto worker = [&](int w) {
    for (;;) {
      const std::size_t c = next.fetch_add(1);
      if (c >= chunks || failed.load()) break;
      try {
        work(c, w);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
        break;
      }
      done.fetch_add(1);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    if (--running == 0) finished.notify_all();
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int w = 0; w < threads; ++w) pool.emplace_back(worker, w);
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return running == 0; }))
      if (progress) {
        lock.unlock();
        progress(done.load(), chunks);
        lock.lock();
      }
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(done.load(), chunks);
}

}  // namespace modyn::detail
