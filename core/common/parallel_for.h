#pragma once
// tbb::parallel_for with the loop's fork and join made visible to
// ThreadSanitizer (preset tsan). TBB hands the body to its workers and waits
// for them inside libtbb.so, which is not instrumented, so TSan sees neither
// edge and reports every write made before the loop and read in the body
// (or made in the body and read after it) as a race. Here the caller
// releases a fork token before the loop that each body call acquires first,
// and each body call releases a join token that the caller acquires after
// the loop: the ordering TBB guarantees, so races between two body calls
// are still reported. Without TSan it is tbb::parallel_for.

#include <tbb/parallel_for.h>

#if defined(__SANITIZE_THREAD__)
#define HGPT_TSAN_ANNOTATE 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define HGPT_TSAN_ANNOTATE 1
#endif
#endif

#ifdef HGPT_TSAN_ANNOTATE
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace hgpt {

// Calls body(i) for every i in [begin, end), in parallel (docs/conventions.md: TBB
// and determinism); the body must not depend on the order.
#ifdef HGPT_TSAN_ANNOTATE
// The tokens are globals, not locals of the call: a worker must reach the
// fork token before it reads anything the caller wrote after the release. The cost is that a body also sees as ordered what other
// threads did before their own ParallelFor calls.
inline char parallel_for_fork_token = 0;
inline char parallel_for_join_token = 0;
#endif

template <typename Index, typename Body>
void ParallelFor(Index begin, Index end, const Body& body) {
#ifdef HGPT_TSAN_ANNOTATE
  // The closure is made before the release: the workers read it.
  const auto annotated = [&](Index i) {
    __tsan_acquire(&parallel_for_fork_token);
    body(i);
    __tsan_release(&parallel_for_join_token);
  };
  __tsan_release(&parallel_for_fork_token);
  tbb::parallel_for(begin, end, annotated);
  __tsan_acquire(&parallel_for_join_token);
#else
  tbb::parallel_for(begin, end, body);
#endif
}

}  // namespace hgpt
