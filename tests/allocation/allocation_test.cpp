// Heap allocations per control cycle after the warm-up: every allocation
// of this binary is counted (a replaced operator new, and malloc wrapped at
// link time for Eigen, which allocates with malloc) between the end of the
// loop's first cycle and the end of its last (RunOptions::on_cycle), so the
// warm-up, the calibration and the metrics are outside the count and every
// cycle after the first inside it, the sampled problems' among them. A binary
// of its own: the replaced operator new would otherwise hold for every unit
// test.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "harness/loop/closed_loop.h"
#include "harness/app/config.h"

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
// The nothrow forms too (std::stable_sort's buffer takes them): left to the
// runtime, or to ASan's interceptors, they would allocate with a different
// allocator than the replaced delete frees with.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  void* p = std::malloc(size ? size : 1);
  if (p) allocations.fetch_add(1, std::memory_order_relaxed);
  return p;
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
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

const std::string kDisturbance = std::string(MPC_SOURCE_DIR) + "/configs/disturbance.json";
const std::string kWall = std::string(MPC_SOURCE_DIR) + "/configs/circle-wall.json";

// Allocations in the cycles after the first of a closed loop of the
// disturbance scenario (or another), 0.3 s (300 cycles, 100 of them sampled
// for per_iteration_fit) with one push in it.
long allocationsAfterTheFirstCycle(const std::string& solver, int iterations,
                                   const std::string& config = kDisturbance) {
  const Config c =
      loadConfig(config, {"duration_s=0.3", "solver.name=" + solver,
                                "solver.budget.iterations=" + std::to_string(iterations),
                                R"(disturbance.pushes=[{"start_s": 0.1, "duration_s": 0.1,)"
                                R"( "force_n": [0, 30, 0]}])"});
  long first = -1, last = -1;
  RunOptions options;
  options.on_cycle = [&](const CycleRecord&) {
    last = allocations.load();
    if (first < 0) first = last;
  };
  const RunResult run = runClosedLoop(c, assemble(c), options);
  EXPECT_EQ(run.metrics["status"], "ok") << solver;
  EXPECT_EQ(run.cycles.size(), 300u) << solver;
  return last - first;
}

TEST(Allocation, AgdAllocatesNothingPerCycleAfterTheFirst) {
  EXPECT_EQ(allocationsAfterTheFirstCycle("agd", 8), 0);
}

TEST(Allocation, DdpAllocatesNothingPerCycleAfterTheFirst) {
  EXPECT_EQ(allocationsAfterTheFirstCycle("ddp", 2), 0);
}

// The constrained solvers on the wall, where the penalty is active.
TEST(Allocation, AgdAlAllocatesNothingPerCycleAfterTheFirst) {
  EXPECT_EQ(allocationsAfterTheFirstCycle("agd-al", 8, kWall), 0);
}

TEST(Allocation, DdpAlAllocatesNothingPerCycleAfterTheFirst) {
  EXPECT_EQ(allocationsAfterTheFirstCycle("ddp-al", 2, kWall), 0);
}

TEST(Allocation, GdAllocatesNothingPerCycleAfterTheFirst) {
  EXPECT_EQ(allocationsAfterTheFirstCycle("gd", 8), 0);
}

TEST(Allocation, NesterovAllocatesNothingPerCycleAfterTheFirst) {
  EXPECT_EQ(allocationsAfterTheFirstCycle("nesterov", 8), 0);
}

// Ipopt allocates inside its own solve (its NLP, its linear solver's
// factors), which the suite cannot change: not counted.

}  // namespace
}  // namespace mpc
