// Loops that take the OpenMP threads only when they are long enough to pay for it. A parallel
// region costs futex calls even under if(false), with a team of one: on this project's 2-core
// machine about 1.1 us a region for one thread and 2.9 for two (an empty region in a loop), more
// than a field update of a small group spends in several of its loops. So a short loop runs
// with no OpenMP construct at all.
#pragma once

#include <cstdint>

namespace sfe {

// Loops shorter than this (cells or particles, a few ns each) run on one thread.
constexpr std::int64_t parallelLoopFrom = 4096;

// f(i) for every i in [0, n): on the OpenMP threads when parallel, else in order on this thread.
template <class F> void forEachIndex(std::int64_t n, bool parallel, F f)
{
	if (parallel) {
#pragma omp parallel for schedule(static)
		for (std::int64_t i = 0; i < n; ++i) f(i);
	} else
		for (std::int64_t i = 0; i < n; ++i) f(i);
}

// The sum over i in [0, n) of f(i), a count: on the OpenMP threads when parallel.
template <class F> std::int64_t countOver(std::int64_t n, bool parallel, F f)
{
	std::int64_t total = 0;
	if (parallel) {
#pragma omp parallel for reduction(+ : total) schedule(static)
		for (std::int64_t i = 0; i < n; ++i) total += f(i);
	} else
		for (std::int64_t i = 0; i < n; ++i) total += f(i);
	return total;
}

} // namespace sfe
