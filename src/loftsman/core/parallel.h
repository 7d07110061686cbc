#pragma once
/// \file parallel.h
/// A minimal parallel loop for embarrassingly parallel work over big arrays (each index written
/// by exactly one thread): the range is cut into one contiguous block per hardware thread.
/// Small ranges run on the calling thread. Exceptions from a block are rethrown on the caller.

#include <algorithm>
#include <cstddef>
#include <exception>
#include <future>
#include <thread>
#include <vector>

namespace loftsman {

/// Calls f(begin, end) on disjoint blocks covering [0, n).
template <class F>
void parallel_for(std::size_t n, F&& f, std::size_t min_block = 4096) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t blocks =
      std::min(hw, std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_block)));
  if (blocks <= 1) {
    f(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> threads;
  std::vector<std::exception_ptr> errors(blocks);
  const std::size_t step = (n + blocks - 1) / blocks;
  for (std::size_t b = 1; b < blocks; ++b)
    threads.emplace_back([&, b] {
      try {
        f(b * step, std::min(n, (b + 1) * step));
      } catch (...) {
        errors[b] = std::current_exception();
      }
    });
  try {
    f(std::size_t{0}, std::min(n, step));
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

/// Runs f on a second thread when the work (n items) is big enough to pay for one, as
/// parallel_for decides; otherwise f runs on the caller, in the returned future's get().
template <class F>
auto async_if_big(std::size_t n, F&& f, std::size_t min_items = 4096) {
  return std::async(n >= min_items ? std::launch::async : std::launch::deferred,
                    std::forward<F>(f));
}

}  // namespace loftsman
