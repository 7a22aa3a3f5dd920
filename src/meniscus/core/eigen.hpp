#pragma once
// Every Eigen include of the project goes through this header. GCC 12 draws false
// -Wmaybe-uninitialized and -Warray-bounds warnings from Eigen's AVX-512 kernels once they are
// inlined into small fixed-size solves (-march=native): the warnings are placed in GCC's
// avx512fintrin.h, and a pragma covers them only if that header is first read inside it, so the
// first Eigen include of each unit must be this one. Clang (the fuzz and thread-sanitizer
// builds) does not know the first name and would warn about the pragma: GCC's only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#else
#include <Eigen/Dense>
#endif
