// senca's parallel loops: oneTBB's parallel_for and task_arena::execute, through one header so
// that a ThreadSanitizer build can see their fork and join.
//
// Debian's oneTBB (libtbb.so) is not instrumented: a loop hands its body to the worker threads,
// and waits for them, inside that library, so ThreadSanitizer would see neither and would report
// every body's read of what the caller wrote before the loop, and the caller's read of what the
// bodies wrote, as races. In a ThreadSanitizer build (only there) each loop is annotated with
// the sanitizer's interface: the caller releases the loop's "fork" sync object before the loop,
// every body acquires "fork" as it starts and releases the loop's "join" object as it ends, and
// the caller acquires "join" after the loop. That is exactly what oneTBB guarantees and no more:
// the bodies get no order among themselves from it, so two bodies that touch one value without
// atomics or a lock are still reported. (The sync objects are on the heap, one pair per loop,
// so that no loop inherits another's order through a reused address.)
//
// Everywhere else the functions below are the plain oneTBB calls, inlined: no cost.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <utility>

#if defined(__SANITIZE_THREAD__)
#define SENCA_TSAN_ANNOTATIONS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SENCA_TSAN_ANNOTATIONS 1
#endif
#endif

#ifdef SENCA_TSAN_ANNOTATIONS
#include <sanitizer/tsan_interface.h>

#include <memory>
#endif

namespace senca::parallel {

// Whether this is a ThreadSanitizer build (scripts/test.sh's last step): the rasterizer's work
// items are smaller there (raster/frame.h), so that small scenes give every thread several.
#ifdef SENCA_TSAN_ANNOTATIONS
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif

#ifdef SENCA_TSAN_ANNOTATIONS
namespace detail {

// The two sync objects of one loop (only their addresses are used).
struct ForkJoin {
    char fork = 0, join = 0;
};

// Copies of a pointer that ThreadSanitizer does not see: not instrumented, and kept out of the
// code that is (GCC's noipa: not inlined, nor its load moved into the caller by IPA-SRA).
#if defined(__clang__)
#define SENCA_UNSEEN __attribute__((noinline, no_sanitize("thread")))
#else
#define SENCA_UNSEEN __attribute__((noipa, no_sanitize("thread")))
#endif
template <class T>
SENCA_UNSEEN T* unseen_load(T* const* from) {
    return *from;
}
template <class T>
SENCA_UNSEEN void unseen_store(T** to, T* value) {
    *to = value;
}
#undef SENCA_UNSEEN

// A loop's body as oneTBB copies it into its tasks: the caller's function and the loop's sync
// objects, by pointer. oneTBB makes and copies it on whichever thread splits the work, in task
// memory that its pool hands from thread to thread, and reads it on the thread that runs it:
// hand-overs inside libtbb.so that ThreadSanitizer does not see. So the two pointers are copied
// and read where it does not look (they are written once, before the loop, and never change);
// everything else a body reads is ordered by "fork".
template <class Function>
class Annotated {
public:
    Annotated(const Function& f, ForkJoin* sync) {
        unseen_store(&f_, &f);
        unseen_store(&sync_, sync);
    }
    Annotated(const Annotated& other) {
        unseen_store(&f_, unseen_load(&other.f_));
        unseen_store(&sync_, unseen_load(&other.sync_));
    }
    Annotated& operator=(const Annotated&) = delete;

    template <class... Args>
    decltype(auto) operator()(Args&&... args) const {
        ForkJoin* sync = unseen_load(&sync_);
        __tsan_acquire(&sync->fork);
        struct Join {  // also when the body throws (oneTBB hands the exception to the caller)
            ForkJoin* sync;
            ~Join() { __tsan_release(&sync->join); }
        } join{sync};
        return (*unseen_load(&f_))(std::forward<Args>(args)...);
    }

private:
    const Function* f_;
    ForkJoin* sync_;
};

// Runs loop(annotated body) between the caller's release of "fork" and its acquire of "join".
template <class Function, class Loop>
decltype(auto) fork_join(const Function& f, Loop&& loop) {
    const auto sync = std::make_unique<ForkJoin>();
    __tsan_release(&sync->fork);
    struct Join {  // also when the loop throws
        ForkJoin* sync;
        ~Join() { __tsan_acquire(&sync->join); }
    } join{sync.get()};
    return loop(Annotated<Function>(f, sync.get()));
}

}  // namespace detail
#endif

// tbb::parallel_for(range, body): body(subrange) for subranges that cover range, in parallel.
template <class Range, class Body>
inline void parallel_for(const Range& range, const Body& body) {
#ifdef SENCA_TSAN_ANNOTATIONS
    detail::fork_join(body, [&](const auto& annotated) { tbb::parallel_for(range, annotated); });
#else
    tbb::parallel_for(range, body);
#endif
}

// tbb::parallel_for(first, last, f): f(i) for every i in [first, last), in parallel.
template <class Index, class Function>
inline void parallel_for(Index first, Index last, const Function& f) {
#ifdef SENCA_TSAN_ANNOTATIONS
    detail::fork_join(f, [&](const auto& annotated) { tbb::parallel_for(first, last, annotated); });
#else
    tbb::parallel_for(first, last, f);
#endif
}

// tbb::parallel_for(first, last, step, f): f(i) for i = first, first + step, ... below last.
template <class Index, class Function>
inline void parallel_for(Index first, Index last, Index step, const Function& f) {
#ifdef SENCA_TSAN_ANNOTATIONS
    detail::fork_join(f, [&](const auto& annotated) { tbb::parallel_for(first, last, step, annotated); });
#else
    tbb::parallel_for(first, last, step, f);
#endif
}

// arena.execute(f): f inside the arena (on this thread, or on one of the arena's workers when
// the arena has no free slot for it), and its result.
template <class Function>
inline decltype(auto) execute(tbb::task_arena& arena, const Function& f) {
#ifdef SENCA_TSAN_ANNOTATIONS
    return detail::fork_join(f, [&](const auto& annotated) { return arena.execute(annotated); });
#else
    return arena.execute(f);
#endif
}

}  // namespace senca::parallel
