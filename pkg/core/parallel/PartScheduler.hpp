// The group's particles in parts: each OpenMP thread takes the next part and works on it, and one
// thread hands each finished part on, in part order. A part's state is read in one call and stays in
// cache until its forces are handed on.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <omp.h>
#include <thread>

namespace sfe {

// Particles per part: up to 512, so that handing a part over costs little, and down to 64, so that
// a small group still makes about four parts a thread and no thread waits idle.
inline std::int64_t partSizeFor(std::int64_t n) { return std::clamp<std::int64_t>(n / (4 * omp_get_max_threads()), 64, 512); }

// Runs check(first, last) over the particles [0, n) (the number of them that are gone; skipped when
// checked is false) and, when none is gone, work(first, last, local) on every part of partSize
// particles, then handOn(first, last) on each part once its work is done. Returns how many are gone;
// then no part is worked on, so nothing is handed on.
// - Thread 0 alone hands on, in part order, between parts of its own: it is the calling thread
//   (the one that may hold Python's GIL), and YADE's force_add is slower from two threads at once.
// - Each thread's Local is merged into total (Local::merge) at the end.
// - Both phases share one OpenMP region, and a single part runs without any: a region's fork and
//   join cost futex calls, more than a small group's whole step.
template <class Local, class Check, class Work, class HandOn>
std::int64_t inParts(std::int64_t n, std::int64_t partSize, bool checked, Check check, Local& total, Work work, HandOn handOn)
{
	const std::int64_t parts = n > 0 ? (n + partSize - 1) / partSize : 0;
	constexpr std::int64_t inlineParts = 16; // a small group's flags need no allocation
	std::array<std::atomic<bool>, inlineParts> inlineDone;
	const std::unique_ptr<std::atomic<bool>[]> heapDone(parts > inlineParts ? new std::atomic<bool>[parts] : nullptr);
	std::atomic<bool>* const done = parts > inlineParts ? heapDone.get() : inlineDone.data();
	for (std::int64_t k = 0; k < parts; ++k) done[k].store(false, std::memory_order_relaxed);
	std::atomic<std::int64_t> next {0}, missing {0};
	auto region = [&] {
		if (checked) {
			std::int64_t gone = 0;
#pragma omp for schedule(static) nowait
			for (std::int64_t part = 0; part < parts; ++part) gone += check(part * partSize, std::min(n, (part + 1) * partSize));
			missing.fetch_add(gone, std::memory_order_relaxed);
#pragma omp barrier
			if (missing.load(std::memory_order_relaxed)) return;
		}
		Local mine;
		const bool handsOn = omp_get_thread_num() == 0;
		std::int64_t handed = 0;
		auto handOnDone = [&] {
			for (; handed < parts && done[handed].load(std::memory_order_acquire); ++handed)
				handOn(handed * partSize, std::min(n, (handed + 1) * partSize));
		};
		for (std::int64_t part; (part = next.fetch_add(1, std::memory_order_relaxed)) < parts;) {
			work(part * partSize, std::min(n, (part + 1) * partSize), mine);
			done[part].store(true, std::memory_order_release);
			if (handsOn) handOnDone();
		}
		if (handsOn)
			for (handOnDone(); handed < parts; handOnDone()) std::this_thread::yield(); // the last parts of the others
#pragma omp critical(sfeInParts)
		total.merge(mine);
	};
	if (parts > 1) {
#pragma omp parallel
		region();
	} else
		region(); // outside a region the worksharing loop, the barrier and the critical section are those of one thread
	return missing.load();
}

} // namespace sfe
