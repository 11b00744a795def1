#include <gtest/gtest.h>

#include "dppo/util/openblas.h"

int main(int argc, char** argv) {
  // the same BLAS kernels as the dppo program, so the tests check what users run
  dppo::ensure_openblas_coretype(argv);
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
