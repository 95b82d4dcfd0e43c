// Internal: the hand-vectorised evaluation of CrossEntropyObjective (x86
// AVX2+FMA and AVX-512 variants chosen at run time, see mlp_kernel.cpp).
//
// The kernels vectorise across rows: each vector holds one column of
// `lanes` consecutive rows. The objective packs its inputs and targets into
// that layout once, at construction (pack_rows), so an evaluation streams
// them in order with whole-vector loads, and no lane is spent on padding
// hidden units or outputs.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "midimotion/learn/mlp.h"

namespace midimotion::learn::detail {

struct KernelArgs {
  // Packed (pack_rows): row-vector v holds rows v*lanes .. v*lanes+lanes-1;
  // its column c is the `lanes` doubles at (v * cols + c) * lanes.
  const double* x = nullptr;  // cols = nin
  const double* t = nullptr;  // cols = nout
  Eigen::Index rows = 0;      // real rows; the last row-vector may be partial
  int nin = 0, nh = 0, nout = 0;
  const double* w = nullptr;  // packed weights (Network::pack layout)
  double* grad = nullptr;     // packed layout, zeroed by the caller; may be null
};

// Returns the summed cross-entropy over all rows and outputs (not divided by
// rows) and adds the summed gradient into args.grad. Rows past args.rows in
// the last row-vector (zero in pack_rows' layout) are masked out.
using KernelFn = double (*)(const KernelArgs& args);

struct Kernel {
  KernelFn fn = nullptr;  // null: use the portable Eigen path
  int lanes = 0;          // rows per vector of the layout fn expects
};

// The fastest kernel this CPU runs for the shape (hidden units up to 16,
// outputs up to 4), or one with fn == nullptr. The environment variable
// MIDIMOTION_KERNEL=avx2 or =portable caps the choice.
Kernel select_kernel(int nin, int nh, int nout);

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
#define MIDIMOTION_X86_KERNELS 1
// Hidden-unit counts with a compiled kernel (each count is its own
// instantiation, so that the accumulators are registers).
constexpr int kMaxHidden = 16;
// Each instruction set's lanes and its kernel for the shape, or nullptr.
namespace avx2 {
constexpr int kW = 4;
KernelFn pick(int nh, int nout);
}  // namespace avx2
namespace avx512 {
constexpr int kW = 8;
KernelFn pick(int nh, int nout);
}  // namespace avx512
#endif

// `count` 64-byte aligned doubles, zero-initialised (AlignedDoubles is
// declared in mlp.h, which holds them).
AlignedDoubles allocate_aligned(std::size_t count);

// Copies a row-major rows x cols matrix into the row-vector layout with
// `lanes` rows per vector; the padding rows of the last vector are zero.
// Returns ceil(rows / lanes) * lanes * cols doubles.
AlignedDoubles pack_rows(const double* src, Eigen::Index rows, int cols, int lanes);

}  // namespace midimotion::learn::detail
