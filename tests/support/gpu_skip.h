// SKIP_WITHOUT_GPU(): the first line of every GPU test; skips it with the reason where no usable CUDA
// device is present (CI, development machines without a GPU).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/backend/backend.h"

#define SKIP_WITHOUT_GPU()                                \
  do {                                                    \
    std::string sg_why;                                   \
    if (!::sg::cuda_available(&sg_why)) GTEST_SKIP() << sg_why; \
  } while (0)
