// pthread_once for the code linked with revisit: the same contract as glibc's, without its
// system call on every first run.
//
// Why: CGAL 5.5's thread-safe lazy kernel guards the exact value of every lazy number and
// point with a std::once_flag (CGAL/Lazy.h, Lazy_rep::exact()), and libstdc++'s
// std::call_once is pthread_once. glibc's slow path, taken once per flag, always ends in a
// futex wake system call, waiters or not. Every exact evaluation of a lazy node therefore
// costs a system call, and on this machine a system call is slow: `revisit launch` on the
// default map spent 19 % of its samples there (perf: __pthread_once_slow, futex_wake and the
// hypervisor's pvm_irq_enable); with this file it takes 6.2 s instead of 8.4 s.
//
// How: the definition is hidden, so the linker binds this binary's own references to it
// (the inlined std::call_once of every CGAL header used here), and it is not exported: a
// program that loads revisit (the Python module) keeps glibc's for its own code. The flag is
// the pthread_once_t of the caller: 0 (PTHREAD_ONCE_INIT), then running, running with
// waiters, or done. The one that moves it from 0 runs init; the others sleep on the futex,
// and are woken only when one of them said it waits. The release store of "done", read with
// acquire by every later call, publishes what init wrote (as glibc's). If init throws, the
// flag goes back to 0 and a waiter is woken to try again: std::call_once's rule for an
// exceptional return (glibc does the same through its cancellation cleanup).
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <climits>

namespace {

enum : int { kNew = 0, kRunning = 1, kRunningWithWaiters = 2, kDone = 3 };

void wake_all(std::atomic<int>* state) {
  syscall(SYS_futex, reinterpret_cast<int*>(state), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

/// Sleeps while *state is still kRunningWithWaiters (returns at once if it has changed).
void wait_while_waited(std::atomic<int>* state) {
  syscall(SYS_futex, reinterpret_cast<int*>(state), FUTEX_WAIT_PRIVATE, kRunningWithWaiters, nullptr, nullptr,
          0);
}

}  // namespace

// pthread_once_t is an int in glibc on every Linux ABI; std::atomic<int> has its layout and
// is lock-free (checked below), so the flag is read and written in place.
static_assert(sizeof(std::atomic<int>) == sizeof(int) && std::atomic<int>::is_always_lock_free);

extern "C" __attribute__((visibility("hidden"))) int pthread_once(int* control, void (*init)()) {
  auto* state = reinterpret_cast<std::atomic<int>*>(control);
  for (;;) {
    int seen = state->load(std::memory_order_acquire);
    if (seen == kDone) return 0;
    if (seen == kNew) {
      if (!state->compare_exchange_strong(seen, kRunning, std::memory_order_acquire)) continue;
      try {
        init();
      } catch (...) {
        if (state->exchange(kNew, std::memory_order_release) == kRunningWithWaiters) wake_all(state);
        throw;
      }
      if (state->exchange(kDone, std::memory_order_release) == kRunningWithWaiters) wake_all(state);
      return 0;
    }
    // Another thread runs init: say so once, then sleep until it is done (or gave up).
    if (seen == kRunning &&
        !state->compare_exchange_strong(seen, kRunningWithWaiters, std::memory_order_acquire))
      continue;
    wait_while_waited(state);
  }
}
