#include "common/blas_threads.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

namespace mdvae {
namespace {

TEST(BlasThreads, SetsOpenBlasThreadCount) {
  torch::mm(torch::ones({2, 2}), torch::ones({2, 2}));  // LibTorch (and its BLAS) loaded and used
  using GetThreads = int (*)();
  const auto get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (get == nullptr) {
    EXPECT_FALSE(SetBlasThreads(1));
    GTEST_SKIP() << "this LibTorch does not use OpenBLAS; nothing to set";
  }
  const int before = get();
  ASSERT_TRUE(SetBlasThreads(1));
  EXPECT_EQ(get(), 1);
  EXPECT_FALSE(SetBlasThreads(0));  // refused: left at 1
  EXPECT_EQ(get(), 1);
  SetBlasThreads(before);
  EXPECT_EQ(get(), before);
}

}  // namespace
}  // namespace mdvae
