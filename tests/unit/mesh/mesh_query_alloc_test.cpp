// Checks that a warmed-up contact query does not allocate: this file replaces the global
// operator new of the mesh test executable with a counting one.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/mesh_query.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace grancal::mesh {
namespace {

TEST(MeshQueryAllocation, SteadyStateQueriesDoNotAllocate) {
  DrumSpec s;
  s.diameter = 0.048;
  s.depth = 0.025;
  const TriangleMesh drum = TriangleMesh::from_soup(make_drum(s, false).shell);
  const MeshQuery query(drum, 0.002);
  ContactBuffer out;
  const Vec3 centres[] = {{0.0, 0.012, -0.0235}, {0.0, 0.0, 0.0235}, {0.0, -0.0124, 0.0}, {0.0, 0.0, 0.0}};
  for (const Vec3& c : centres) query.find_contacts(c, 0.0012, out);  // warm-up
  query.find_contacts({0.0, 0.0125, 0.0}, 0.003, out);                 // disc centre fan: most hits
  const long before = g_allocations.load();
  std::size_t contacts = 0;
  for (int pass = 0; pass < 100; ++pass)
    for (const Vec3& c : centres) {
      query.find_contacts(c, 0.0012, out);
      contacts += out.size();
    }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // x = 0 is a corner of the 72-gon (concave seen from inside): the rim sphere touches two
  // side facets and the back disc, the side sphere two facets, the front one the disc's
  // centre vertex (a fan of 72 triangles), the centre one nothing.
  EXPECT_EQ(contacts, 100u * (3 + 2 + 1 + 0));
}

}  // namespace
}  // namespace grancal::mesh
