#pragma once
// Eigen for the calibration module. g++ 12 with AVX-512 (-march=native) reports a false
// -Wmaybe-uninitialized inside its own intrinsics header (the `__m256d __Y = __Y;` idiom of
// avx512fintrin.h) when Eigen's matrix kernels inline it; that one warning is silenced for
// the headers included here. Include this instead of <Eigen/Dense>.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
