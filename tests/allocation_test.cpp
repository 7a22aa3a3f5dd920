// The time loop allocates nothing once warmed up: global operator new is counted while steps run.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "meniscus/setup/rest_masses.hpp"
#include "meniscus/sim/simulation.hpp"
#include "test_support.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// Replaces the global allocation functions for this test binary; counting only when asked.
void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (std::getenv("MENISCUS_ABORT_ON_ALLOCATION")) std::abort();
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace meniscus {
namespace {

template <int Dim>
void expect_no_allocation_in_steps() {
  Case c = testing::water_case(Dim);
  c.discretization.reorder_every = 5;  // reordering is part of the time loop too
  c.surface.model = "zhang2010";       // and so are detection, Eq 2 and reconstruction,
  c.fluid.surface_tension = 2.5;       // Eq 7 with its momentum correction and energy budget
  // A drifting drop at rest density. Buffers grow (by a margin) only when the particles need
  // more cells or pairs than ever before, which a drop that keeps its size does not.
  auto store = testing::lattice_drop<Dim>(c.discretization.spacing, Dim == 2 ? 12.0 : 6.0, 1000.0, 0.0);
  set_rest_masses(store, c.smoothing_length(), c.fluid.density);
  for (std::size_t i = 0; i < store.size(); ++i) {
    store.velocity[i] = Vec<Dim>::Constant(0.5);
    store.velocity[i][0] += 300.0 * store.position[i][1];  // and some shear
  }
  Simulation<Dim> sim(c, std::move(store));
  for (int k = 0; k < 20; ++k) sim.step();  // warm-up: buffers reach their size
  (void)sim.diagnostics();
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 50; ++k) {
    sim.step();
    (void)sim.diagnostics();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "allocations in 50 steps";
}

TEST(Allocation, NoneInTheTimeLoop2D) { expect_no_allocation_in_steps<2>(); }
TEST(Allocation, NoneInTheTimeLoop3D) { expect_no_allocation_in_steps<3>(); }

}  // namespace
}  // namespace meniscus
