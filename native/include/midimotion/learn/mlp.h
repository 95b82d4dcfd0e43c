// The feed-forward networks of SPEC 4 and their error function.
//
// A Network has one hidden layer of tanh units and logistic outputs:
//   y = logistic(tanh(x W1 + b1) W2 + b2)
// with x one row of inputs (1 x inputs), W1 inputs x hidden, W2 hidden x
// outputs. Its error over a data set is the cross-entropy of the logistic
// outputs against targets in [0, 1] (Bishop 1995, 6.9), measured relative
// to its minimum (the targets' own entropy) so that a perfect fit has error 0
// also for fractional targets, averaged over rows and summed over outputs,
// plus optional weight decay alpha/2 |w|^2 over the non-bias weights.
#pragma once

#include <functional>
#include <memory>

#include "midimotion/core/rng.h"
#include "midimotion/core/types.h"

namespace midimotion::learn {

struct Network {
  core::RowMatrix w1;  // inputs x hidden
  core::Vector b1;     // hidden
  core::RowMatrix w2;  // hidden x outputs
  core::Vector b2;     // outputs

  Network() = default;
  // All weights zero; inputs, hidden, outputs >= 1 (kInvalidArgument otherwise).
  Network(int inputs, int hidden, int outputs);

  int inputs() const { return static_cast<int>(w1.rows()); }
  int hidden() const { return static_cast<int>(w1.cols()); }
  int outputs() const { return static_cast<int>(w2.cols()); }
  // Number of weights and biases: (inputs + 1) hidden + (hidden + 1) outputs.
  Eigen::Index weight_count() const;

  // All weights as one vector in the order w1 (row by row), b1, w2 (row by
  // row), b2 -- the layout of the objective's weight vector.
  core::Vector pack() const;
  // The inverse of pack(); w must have weight_count() entries.
  void unpack(const core::Vector& w);

  // Seeded initial weights: each drawn from N(0, 1 / (fan_in + 1)).
  void initialise(core::Rng& rng);

  // Outputs in (0, 1), one row per row of x (x has inputs() columns).
  core::RowMatrix evaluate(const core::RowMatrix& x) const;
};

// A differentiable function of a weight vector: returns the value and, when
// grad is not null, writes the gradient there (resized as needed).
using Objective = std::function<double(const core::Vector& w, core::Vector* grad)>;

namespace detail {
// 64-byte aligned doubles (mlp_kernel.cpp).
struct AlignedFree {
  void operator()(double* p) const;
};
using AlignedDoubles = std::unique_ptr<double[], AlignedFree>;
}  // namespace detail

// The error of SPEC 4 of a network of the given shape over inputs x
// (rows x inputs) and targets t (rows x outputs, in [0, 1]), as a function of
// the packed weights. Holds references: x and t must outlive it. Where a
// vector kernel runs (see uses_vector_kernel) it also holds a copy of x and
// t in the kernel's row-vector layout, made once here. Evaluation works
// through the rows in cache-sized blocks and sums in a fixed order, so the
// result is the same bit for bit whatever else runs and whatever the thread
// count (on one kind of CPU).
class CrossEntropyObjective {
 public:
  // Throws kInvalidArgument on mismatched shapes, an empty data set, targets
  // outside [0, 1] or non-finite inputs, or a negative weight decay.
  CrossEntropyObjective(int inputs, int hidden, int outputs, const core::RowMatrix& x,
                        const core::RowMatrix& t, double weight_decay = 0.0);

  double operator()(const core::Vector& w, core::Vector* grad) const;
  Objective as_function() const;

  Eigen::Index weight_count() const { return shape_.weight_count(); }
  Eigen::Index rows() const { return x_.rows(); }
  // The mean over rows of the targets' entropy (summed over outputs): the
  // plain cross-entropy is error + this.
  double target_entropy() const { return target_entropy_; }

  // On x86 CPUs with AVX2+FMA or AVX-512 a hand-vectorised kernel is used
  // (chosen at construction); this forces the portable Eigen path instead,
  // e.g. to compare the two. Both agree to rounding.
  void use_portable_path(bool portable) { portable_ = portable; }
  bool uses_vector_kernel() const { return kernel_ != nullptr && !portable_; }
  // Rows per vector of the chosen kernel (8 for AVX-512, 4 for AVX2), 0 if none.
  int vector_lanes() const { return uses_vector_kernel() ? lanes_ : 0; }

  // Large data sets (>= kSplitRows rows) are evaluated as two fixed halves
  // whose sums are added in a fixed order, on two threads when this is on
  // (the default where the machine has more than one) or one after the other
  // when off: the result is the same bit for bit either way.
  static constexpr Eigen::Index kSplitRows = 16384;
  void use_two_threads(bool on) { two_threads_ = on; }

 private:
  double evaluate_portable(const core::Vector& w, core::Vector* grad) const;


  Network shape_;
  const core::RowMatrix& x_;
  const core::RowMatrix& t_;
  double weight_decay_;
  double target_entropy_ = 0.0;
  // The vector kernel (detail::KernelFn, or null), its rows per vector, and
  // the inputs and targets packed for it at construction.
  void* kernel_ = nullptr;
  int lanes_ = 0;
  detail::AlignedDoubles packed_x_, packed_t_;
  bool portable_ = false;
  bool two_threads_ = true;
};

// Compares an objective's analytic gradient with central differences
// (f(w + h e_i) - f(w - h e_i)) / 2h at w.
struct GradientCheck {
  double max_abs_error = 0.0;   // max_i |analytic_i - numeric_i|
  double max_rel_error = 0.0;   // max_i |a - n| / max(|a| + |n|, 1e-8)
  Eigen::Index worst_index = -1;
  core::Vector analytic, numeric;
};
GradientCheck check_gradient(const Objective& f, const core::Vector& w, double step = 1e-5);

}  // namespace midimotion::learn
