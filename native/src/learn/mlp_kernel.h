// Internal: the hand-vectorised evaluation of CrossEntropyObjective (x86
// AVX2+FMA and AVX-512 variants chosen at run time, see mlp_kernel.cpp).
#pragma once

#include <Eigen/Core>

namespace midimotion::learn::detail {

struct KernelArgs {
  const double* x = nullptr;  // rows x nin, row-major
  const double* t = nullptr;  // rows x nout, row-major
  Eigen::Index rows = 0;
  int nin = 0, nh = 0, nout = 0;
  const double* w = nullptr;  // packed weights (Network::pack layout)
  double* grad = nullptr;     // packed layout, zeroed by the caller; may be null
};

// Returns the summed cross-entropy over all rows and outputs (not divided by
// rows) and adds the summed gradient into args.grad.
using KernelFn = double (*)(const KernelArgs& args);

// The fastest kernel this CPU runs for the shape, or nullptr (then the
// portable Eigen path is used).
KernelFn select_kernel(int nin, int nh, int nout);

}  // namespace midimotion::learn::detail
