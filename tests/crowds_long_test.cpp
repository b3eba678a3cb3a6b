// The antipodal swaps that take minutes: N = 64 and 256 at dt = 1e-4 (label `long`, run by
// `ctest --preset long`); the same swaps at dt = 1e-2 and the smaller ones are in crowds_test.cpp.
#include <gtest/gtest.h>

#include "crowd_support.hpp"

namespace ptnsb {
namespace {

class AntipodalSwapLong : public ::testing::TestWithParam<int> {};

TEST_P(AntipodalSwapLong, IsContactFreeAndFormsAtDtOneTenThousandth) {
  testing::expect_swap_forms_contact_free(testing::antipodal(GetParam(), 1e-4));
}

INSTANTIATE_TEST_SUITE_P(Crowds, AntipodalSwapLong, ::testing::Values(64, 256));

}  // namespace
}  // namespace ptnsb
