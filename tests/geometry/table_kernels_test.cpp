// Kernels as a template parameter: the exact kernels give identical tables (the construction's
// decisions are exact); the naive double kernel is measured against them.
#include <gtest/gtest.h>

#include <random>

#include "tviv/geometry/table_generation.hpp"

namespace tviv {
namespace {

template <class Kernel>
class ExactKernels : public ::testing::Test {};
using ExactKernelTypes = ::testing::Types<HullFilteredExactKernel, HullExactKernel>;
TYPED_TEST_SUITE(ExactKernels, ExactKernelTypes);

TYPED_TEST(ExactKernels, Cube3IntervalEntriesMatchTheFilteredKernel) {
  const Polytope c = make_cube(3);
  const EntryGenerator reference(c, TableType::interval, TableKernel::filtered_exact);
  for (std::uint64_t code = 0; code < 6561; code += 7)
    ASSERT_EQ(generate_entry<TypeParam>(c, TableType::interval, code), reference.generate(code))
        << "case " << code;
}

TYPED_TEST(ExactKernels, Cube4IntervalSampleMatchesTheFilteredKernel) {
  const Polytope c = make_cube(4);
  const EntryGenerator gen(c, TableType::interval, TypeParam::id);
  const EntryGenerator reference(c, TableType::interval, TableKernel::filtered_exact);
  std::mt19937_64 rng(11);
  for (int i = 0; i < 30; ++i) {
    const std::uint64_t code = rng() % gen.case_count();
    const TableEntry e = gen.generate(code);
    EXPECT_GT(e.simplex_count() + (code == 0), 0u);
    ASSERT_EQ(e, reference.generate(code)) << "case " << code;
  }
}

TYPED_TEST(ExactKernels, SimplexAndPrismTablesAgreeWithTheFilteredKernel) {
  for (const Polytope& p : {make_simplex(3), make_prism(make_simplex(2))}) {
    const EntryGenerator reference(p, TableType::interval, TableKernel::filtered_exact);
    for (std::uint64_t code = 0; code < reference.case_count(); code += 3)
      ASSERT_EQ(generate_entry<TypeParam>(p, TableType::interval, code), reference.generate(code));
  }
}

TYPED_TEST(ExactKernels, TablesAreTranslationInvariantNearIntMax) {
  // Offsets of 2^30 leave coordinate differences tiny and sums near INT_MAX: an exact kernel must
  // give the same combinatorial entries (the naive kernel crashes CGAL's triangulation at 2^26;
  // see bench/RESULTS.md).
  Polytope far = make_cube(3);
  for (auto& v : far.vertices)
    for (auto& x : v) x += 1 << 30;
  const EntryGenerator gen(far, TableType::interval, TypeParam::id);
  const EntryGenerator reference(make_cube(3), TableType::interval, TableKernel::filtered_exact);
  for (std::uint64_t code = 1; code < 6561; code += 97)
    ASSERT_EQ(gen.generate(code), reference.generate(code)) << "case " << code;
}

}  // namespace
}  // namespace tviv
