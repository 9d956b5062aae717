// A minimal parallel-for over an index range on std::threads. The CPU reference path uses it
// for independent lines of an FFT and independent pixels; results never depend on the thread
// count because each index is computed by exactly one thread in a fixed order.
#pragma once

#include <cstddef>
#include <functional>

namespace nlos {

// Number of worker threads used by parallel_for (default: hardware concurrency).
void set_worker_threads(int n);
int worker_threads();

// Calls body(begin_index, end_index) on contiguous chunks that cover [0, n).
void parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body);

}  // namespace nlos
