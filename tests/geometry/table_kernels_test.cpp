// Kernels as a template parameter: the two exact kernels (CGAL's filtered Epick_d and the lazy
// exact Epeck_d, different number types and code paths) must give identical tables, because the
// construction's decisions are exact. The naive double kernel is measured against them in
// bench/ (it is not exact, so no equality is expected of it).
#include <gtest/gtest.h>

#include <random>

#include "tviv/geometry/table_generation.hpp"

namespace tviv {
namespace {

// The filtered kernel (the default) against the exact one.
EntryGenerator filtered(const Polytope& p) {
  return EntryGenerator(p, TableType::interval, TableKernel::filtered_exact);
}
EntryGenerator exact(const Polytope& p) {
  return EntryGenerator(p, TableType::interval, TableKernel::exact);
}

TEST(ExactKernels, TheComparedGeneratorsUseDifferentKernels) {
  const Polytope c = make_cube(3);
  EXPECT_EQ(filtered(c).kernel(), TableKernel::filtered_exact);
  EXPECT_EQ(exact(c).kernel(), TableKernel::exact);
}

TEST(ExactKernels, Cube3IntervalEntriesFilteredEqualExact) {
  const Polytope c = make_cube(3);
  const EntryGenerator f = filtered(c), e = exact(c);
  for (std::uint64_t code = 0; code < 6561; code += 7) {
    const TableEntry a = f.generate(code);
    ASSERT_EQ(a, e.generate(code)) << "case " << code;
    // The template interface is the same generator.
    ASSERT_EQ(generate_entry<HullExactKernel>(c, TableType::interval, code), a) << "case " << code;
  }
}

TEST(ExactKernels, Cube4IntervalSampleFilteredEqualsExact) {
  const Polytope c = make_cube(4);
  const EntryGenerator f = filtered(c), e = exact(c);
  std::mt19937_64 rng(11);
  for (int i = 0; i < 30; ++i) {
    const std::uint64_t code = rng() % f.case_count();
    const TableEntry a = f.generate(code);
    EXPECT_GT(a.simplex_count() + (code == 0), 0u);
    ASSERT_EQ(a, e.generate(code)) << "case " << code;
  }
}

TEST(ExactKernels, SimplexAndPrismTablesFilteredEqualExact) {
  for (const Polytope& p : {make_simplex(3), make_prism(make_simplex(2))}) {
    const EntryGenerator f = filtered(p), e = exact(p);
    for (std::uint64_t code = 0; code < f.case_count(); code += 3)
      ASSERT_EQ(f.generate(code), e.generate(code)) << "case " << code;
  }
}

template <class Kernel>
class EachExactKernel : public ::testing::Test {};
using ExactKernelTypes = ::testing::Types<HullFilteredExactKernel, HullExactKernel>;
TYPED_TEST_SUITE(EachExactKernel, ExactKernelTypes);

TYPED_TEST(EachExactKernel, TablesAreTranslationInvariantNearIntMax) {
  // Offsets of 2^30 leave coordinate differences tiny and sums near INT_MAX: an exact kernel must
  // give the same combinatorial entries as the other exact kernel on the cube at the origin (the
  // naive kernel crashes CGAL's triangulation at 2^26; see bench/RESULTS.md).
  Polytope far = make_cube(3);
  for (auto& v : far.vertices)
    for (auto& x : v) x += 1 << 30;
  const EntryGenerator gen(far, TableType::interval, TypeParam::id);
  const EntryGenerator reference = TypeParam::id == TableKernel::exact ? filtered(make_cube(3))
                                                                       : exact(make_cube(3));
  for (std::uint64_t code = 1; code < 6561; code += 97)
    ASSERT_EQ(gen.generate(code), reference.generate(code)) << "case " << code;
}

}  // namespace
}  // namespace tviv
