// No heap traffic in the step loop, proven by interposing the malloc family: its own
// executable, since the interposer replaces malloc for the whole program (and cannot run
// beside AddressSanitizer's, so sanitizer builds leave this test out).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/simulation.h"
#include "tstune/io/config.h"

// ---------------------------------------------------------------------------------------
// Heap accounting: the executable's malloc family interposes glibc's (operator new and
// Eigen call them), counting calls while g_counting is set.
extern "C" {
void* __libc_malloc(size_t size);
void __libc_free(void* pointer);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
std::atomic<long> g_frees{0};
inline void CountAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t size) {
  CountAllocation();
  return __libc_malloc(size);
}
void free(void* pointer) {
  if (pointer != nullptr && g_counting.load(std::memory_order_relaxed)) {
    g_frees.fetch_add(1, std::memory_order_relaxed);
  }
  __libc_free(pointer);
}
void* calloc(size_t count, size_t size) {
  CountAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  CountAllocation();
  return __libc_realloc(pointer, size);
}
// Aligned operator new (and Eigen on some configurations) come through these.
int posix_memalign(void** out, size_t alignment, size_t size) {
  CountAllocation();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr && size != 0 ? 12 /* ENOMEM */ : 0;
}
void* aligned_alloc(size_t alignment, size_t size) {
  CountAllocation();
  return __libc_memalign(alignment, size);
}
}  // extern "C"

namespace tstune {
namespace {

Config PaperConfig(const std::vector<std::string>& overrides = {}) {
  return LoadConfig(TSTUNE_SOURCE_DIR "/configs/paper.json", "", overrides, nullptr);
}

// ---------------------------------------------------------------------------------------
// No heap traffic once a run is set up.

template <int N>
void ExpectNoHeapInAdvance(const Config& config, const char* label) {
  SimulationT<N> simulation(config.arm, config.controller, config.scenario);
  ASSERT_TRUE(simulation.Advance(100));  // warm-up
  g_allocations = 0;
  g_frees = 0;
  g_counting = true;
  const bool running = simulation.Advance(20000);
  g_counting = false;
  EXPECT_TRUE(running) << label;
  EXPECT_EQ(simulation.steps_taken(), 20100) << label;
  EXPECT_EQ(g_allocations.load(), 0) << label << ": allocations in Advance";
  EXPECT_EQ(g_frees.load(), 0) << label << ": frees in Advance";
}

TEST(Simulation, CountingMallocSeesAllocations) {
  // The interposer must actually see allocations, or the tests below prove nothing.
  g_allocations = 0;
  g_counting = true;
  {
    Eigen::VectorXd v = Eigen::VectorXd::Ones(1000);
    std::vector<int> w(100);
    EXPECT_GT(v.sum() + w.size(), 0.0);
  }
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 2);
}

TEST(Simulation, AdvanceDoesNotAllocateIdeal) {
  const Config config = PaperConfig();
  ExpectNoHeapInAdvance<2>(config, "fixed-size, ideal");
  ExpectNoHeapInAdvance<Eigen::Dynamic>(config, "dynamic-size, ideal");
}

TEST(Simulation, AdvanceDoesNotAllocateSampledWithNoiseAndTorqueLimit) {
  const Config config = PaperConfig({"scenario.mode=sampled", "scenario.sensor_noise.position_std=1e-5",
                                     "scenario.sensor_noise.velocity_std=1e-4", "scenario.torque_limit=30"});
  ASSERT_TRUE(config.scenario.noise.enabled());
  ASSERT_EQ(config.scenario.torque_limit.size(), 2);
  ExpectNoHeapInAdvance<2>(config, "fixed-size, sampled");
  ExpectNoHeapInAdvance<Eigen::Dynamic>(config, "dynamic-size, sampled");
}

}  // namespace
}  // namespace tstune
