// A minimal parallel-for over an index range on std::threads. The CPU reference path uses it
// for independent lines of an FFT and independent pixels; results never depend on the thread
// count because each index is computed by exactly one thread in a fixed order.
#pragma once

#include <cstddef>
#include <functional>

namespace nlos {

// Number of worker threads used by parallel_for (default: hardware concurrency). A request
// beyond kMaxWorkerThreads is the caller's to refuse: parallel_for starts one thread per worker
// (up to one per pixel), and thousands of them can exceed the system's thread limit.
constexpr int kMaxWorkerThreads = 1024;
void set_worker_threads(int n);
int worker_threads();

// Calls body(begin_index, end_index) on contiguous chunks that cover [0, n).
void parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body);

}  // namespace nlos
