// Heap allocations per control cycle after the warm-up: every allocation
// of this binary is counted (a replaced operator new, and malloc wrapped at
// link time for Eigen, which allocates with malloc), over closed loops of two
// lengths. The warm-up, the sampled problems and the metrics are the same for
// both, so the difference is what the extra cycles allocated. A binary of its
// own: the replaced operator new would otherwise hold for every unit test.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <new>

#include "harness/closed_loop.h"
#include "harness/config.h"

namespace {

std::atomic<long> allocations{0};

void* counted(void* p) {
  if (!p) throw std::bad_alloc();
  allocations.fetch_add(1, std::memory_order_relaxed);
  return p;
}

}  // namespace

// Each replaced new allocates with malloc and each delete frees with free, a
// pair GCC cannot see through: it warns that free meets operator new's memory.
// Not inlined: inlined into nlohmann's and the standard library's code at -O3,
// GCC 12 reports false -Warray-bounds on the malloc'd blocks.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
[[gnu::noinline]] void* operator new(std::size_t size) {
  return counted(std::malloc(size ? size : 1));
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  return counted(std::malloc(size ? size : 1));
}
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t align) {
  const std::size_t a = static_cast<std::size_t>(align);
  return counted(std::aligned_alloc(a, (size + a - 1) / a * a));
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

// -Wl,--wrap=malloc (CMakeLists.txt) sends the suite's own malloc calls,
// Eigen's among them, here; the C++ runtime's and MuJoCo's go to malloc itself.
extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, size);
}
}

namespace mpc {
namespace {

const std::string kCircle = std::string(MPC_SOURCE_DIR) + "/configs/circle.json";

// Allocations of one closed loop of the circle (its config loaded beforehand).
long allocationsOfARun(const std::string& solver, int iterations, double duration_s) {
  const Config c = loadConfig(kCircle, {"duration_s=" + std::to_string(duration_s),
                                        "solver.name=" + solver,
                                        "solver.budget.iterations=" + std::to_string(iterations)});
  const long before = allocations.load();
  const RunResult run = runClosedLoop(c);
  const long count = allocations.load() - before;
  EXPECT_EQ(run.metrics["status"], "ok") << solver;
  return count;
}

// Per cycle, between runs of 300 and 600 cycles (each over 100, the problems
// sampled for per_iteration_fit). A first run takes what is allocated once
// per process.
double allocationsPerCycle(const std::string& solver, int iterations) {
  allocationsOfARun(solver, iterations, 0.3);
  const long shorter = allocationsOfARun(solver, iterations, 0.3);
  const long longer = allocationsOfARun(solver, iterations, 0.6);
  std::cout << solver << ": " << shorter << " allocations in 300 cycles, " << longer
            << " in 600\n";
  return static_cast<double>(longer - shorter) / 300;
}

// The goal is none (below one in 100 cycles: a vector the metrics grow by
// doubling allocates once more in the longer run). Measured: 2.05 per cycle
// for both solvers, so in what they share: each solve's SolveResult reserves
// its trace (BudgetTracker), and one more in the loop itself. Until both are
// gone the bound holds the count where it is, so that no new one comes in.
const double kPerCycle = 2.05 + 0.01;

TEST(Allocation, AgdAllocatesNoMorePerCycleAfterTheWarmUpThanMeasured) {
  EXPECT_LT(allocationsPerCycle("agd", 8), kPerCycle);
}

TEST(Allocation, DdpAllocatesNoMorePerCycleAfterTheWarmUpThanMeasured) {
  EXPECT_LT(allocationsPerCycle("ddp", 2), kPerCycle);
}

}  // namespace
}  // namespace mpc
