// glibc gives blocks of more than a few MB back to the OS when they are freed (they are mmap'd,
// or trimmed off the top of the heap), so the learner's large temporaries, allocated and freed
// at every minibatch step, come back as fresh pages the kernel zeroes again: one legged_gym-sized
// PPO update took 3.5 M page faults and 31 s of system time in 47 s (bench/learner_bench.cc).
#pragma once

namespace dppo {

// Serves every block from the heap (none is mmap'd on its own) and never trims it, so freed
// memory is reused instead of returned. Leaves the allocator alone when the user set it
// (GLIBC_TUNABLES, MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_ or MALLOC_MMAP_MAX_ set).
void keep_freed_memory_for_reuse();

}  // namespace dppo
