#include "midimotion/learn/mlp.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>
#include <thread>

#include "midimotion/core/error.h"
#include "mlp_kernel.h"

namespace midimotion::learn {

namespace {

using ArrayBlock = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstMatMap = Eigen::Map<const core::RowMatrix>;
using MatMap = Eigen::Map<core::RowMatrix>;

// Rows per block: the block's inputs (rows x 41 doubles) and activations
// stay in the L1/L2 cache between the forward and the backward pass, so the
// inputs are read from memory once per evaluation.
constexpr Eigen::Index kBlockRows = 256;

// tanh through one vectorised exp: 1 - 2 / (exp(2a) + 1); exact at the
// saturated ends (exp overflow gives 1, underflow -1).
template <class In, class Out>
void tanh_block(const In& a, Out& z) {
  z = 1.0 - 2.0 / ((2.0 * a).exp() + 1.0);
}

// Entropy of a target value, t ln t + (1 - t) ln (1 - t) negated (0 at 0 and 1).
double entropy(double t) {
  double h = 0.0;
  if (t > 0.0) h -= t * std::log(t);
  if (t < 1.0) h -= (1.0 - t) * std::log1p(-t);
  return h;
}

}  // namespace

Network::Network(int inputs, int hidden, int outputs) {
  if (inputs < 1) core::throw_invalid_argument("inputs", "a network needs at least one input");
  if (hidden < 1) core::throw_invalid_argument("hidden_units", "a network needs at least one hidden unit");
  if (outputs < 1) core::throw_invalid_argument("outputs", "a network needs at least one output");
  w1 = core::RowMatrix::Zero(inputs, hidden);
  b1 = core::Vector::Zero(hidden);
  w2 = core::RowMatrix::Zero(hidden, outputs);
  b2 = core::Vector::Zero(outputs);
}

Eigen::Index Network::weight_count() const {
  return w1.size() + b1.size() + w2.size() + b2.size();
}

core::Vector Network::pack() const {
  core::Vector w(weight_count());
  Eigen::Index k = 0;
  std::copy(w1.data(), w1.data() + w1.size(), w.data() + k);
  k += w1.size();
  std::copy(b1.data(), b1.data() + b1.size(), w.data() + k);
  k += b1.size();
  std::copy(w2.data(), w2.data() + w2.size(), w.data() + k);
  k += w2.size();
  std::copy(b2.data(), b2.data() + b2.size(), w.data() + k);
  return w;
}

void Network::unpack(const core::Vector& w) {
  if (w.size() != weight_count())
    core::throw_invalid_argument(
        "weights", "expected " + std::to_string(weight_count()) + " weights, got " + std::to_string(w.size()));
  Eigen::Index k = 0;
  std::copy(w.data() + k, w.data() + k + w1.size(), w1.data());
  k += w1.size();
  std::copy(w.data() + k, w.data() + k + b1.size(), b1.data());
  k += b1.size();
  std::copy(w.data() + k, w.data() + k + w2.size(), w2.data());
  k += w2.size();
  std::copy(w.data() + k, w.data() + k + b2.size(), b2.data());
}

void Network::initialise(core::Rng& rng) {
  const double s1 = 1.0 / std::sqrt(static_cast<double>(inputs()) + 1.0);
  const double s2 = 1.0 / std::sqrt(static_cast<double>(hidden()) + 1.0);
  for (Eigen::Index i = 0; i < w1.size(); ++i) w1.data()[i] = rng.normal(0.0, s1);
  for (Eigen::Index i = 0; i < b1.size(); ++i) b1[i] = rng.normal(0.0, s1);
  for (Eigen::Index i = 0; i < w2.size(); ++i) w2.data()[i] = rng.normal(0.0, s2);
  for (Eigen::Index i = 0; i < b2.size(); ++i) b2[i] = rng.normal(0.0, s2);
}

core::RowMatrix Network::evaluate(const core::RowMatrix& x) const {
  if (x.cols() != inputs())
    core::throw_invalid_argument(
        "inputs", "expected " + std::to_string(inputs()) + " input columns, got " + std::to_string(x.cols()));
  core::RowMatrix a = x * w1;
  a.rowwise() += b1.transpose();
  ArrayBlock z;
  tanh_block(a.array(), z);
  core::RowMatrix b = z.matrix() * w2;
  b.rowwise() += b2.transpose();
  return (1.0 / (1.0 + (-b.array()).exp())).matrix();
}

CrossEntropyObjective::CrossEntropyObjective(int inputs, int hidden, int outputs,
                                             const core::RowMatrix& x, const core::RowMatrix& t,
                                             double weight_decay)
    : shape_(inputs, hidden, outputs), x_(x), t_(t), weight_decay_(weight_decay) {
  if (x.cols() != inputs)
    core::throw_invalid_argument(
        "inputs", "expected " + std::to_string(inputs) + " input columns, got " + std::to_string(x.cols()));
  if (t.cols() != outputs)
    core::throw_invalid_argument(
        "targets", "expected " + std::to_string(outputs) + " target columns, got " + std::to_string(t.cols()));
  if (x.rows() != t.rows())
    core::throw_invalid_argument(
        "targets", "inputs have " + std::to_string(x.rows()) + " rows but targets " + std::to_string(t.rows()));
  if (x.rows() == 0) core::throw_invalid_argument("inputs", "the training set is empty");
  if (!x.allFinite()) core::throw_invalid_argument("inputs", "inputs must be finite");
  if (!(t.array() >= 0.0).all() || !(t.array() <= 1.0).all())
    core::throw_invalid_argument("targets", "targets must lie in [0, 1]");
  if (!(weight_decay >= 0.0) || !std::isfinite(weight_decay))
    core::throw_invalid_argument("weight_decay", "must be a finite number >= 0");
  double h = 0.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) h += entropy(t.data()[i]);
  target_entropy_ = h / static_cast<double>(x.rows());
  const detail::Kernel kernel = detail::select_kernel(inputs, hidden, outputs);
  if (kernel.fn != nullptr) {
    kernel_ = reinterpret_cast<void*>(kernel.fn);
    lanes_ = kernel.lanes;
    packed_x_ = detail::pack_rows(x.data(), x.rows(), inputs, lanes_);
    packed_t_ = detail::pack_rows(t.data(), t.rows(), outputs, lanes_);
  }
  two_threads_ = std::thread::hardware_concurrency() > 1;
}

Objective CrossEntropyObjective::as_function() const {
  return [this](const core::Vector& w, core::Vector* grad) { return (*this)(w, grad); };
}

double CrossEntropyObjective::operator()(const core::Vector& w, core::Vector* grad) const {
  if (!uses_vector_kernel()) return evaluate_portable(w, grad);
  const Eigen::Index nin = shape_.inputs(), nh = shape_.hidden(), nout = shape_.outputs();
  if (w.size() != shape_.weight_count())
    core::throw_invalid_argument(
        "weights", "expected " + std::to_string(shape_.weight_count()) + " weights, got " + std::to_string(w.size()));
  if (grad) grad->setZero(shape_.weight_count());
  detail::KernelArgs args;
  args.x = packed_x_.get();
  args.t = packed_t_.get();
  args.rows = x_.rows();
  args.nin = static_cast<int>(nin);
  args.nh = static_cast<int>(nh);
  args.nout = static_cast<int>(nout);
  args.w = w.data();
  args.grad = grad ? grad->data() : nullptr;
  const auto kernel = reinterpret_cast<detail::KernelFn>(kernel_);
  double loss = 0.0;
  if (x_.rows() < kSplitRows) {
    loss = kernel(args);
  } else {
    // Two fixed halves (split at a multiple of 32 rows, so at a whole
    // row-vector), summed first half first: the same bits on one thread or two.
    const Eigen::Index half = (x_.rows() / 2) & ~Eigen::Index{31};
    detail::KernelArgs second = args;
    args.rows = half;
    second.rows = x_.rows() - half;
    second.x = args.x + half * nin;  // half / lanes row-vectors of nin * lanes
    second.t = args.t + half * nout;
    core::Vector grad_second;
    if (grad) {
      grad_second.setZero(shape_.weight_count());
      second.grad = grad_second.data();
    }
    double loss_first = 0.0, loss_second = 0.0;
    bool done = false;
    if (two_threads_) {
      try {
        std::thread worker([&] { loss_second = kernel(second); });
        loss_first = kernel(args);
        worker.join();
        done = true;
      } catch (const std::system_error&) {  // no thread to be had: run in turn
      }
    }
    if (!done) {
      if (grad) grad->setZero(shape_.weight_count());
      if (grad) grad_second.setZero(shape_.weight_count());
      loss_first = kernel(args);
      loss_second = kernel(second);
    }
    loss = loss_first + loss_second;
    if (grad) *grad += grad_second;
  }
  const double inv_n = 1.0 / static_cast<double>(x_.rows());
  double error = loss * inv_n - target_entropy_;
  if (grad) *grad *= inv_n;
  if (weight_decay_ > 0.0) {
    ConstMatMap w1(w.data(), nin, nh);
    ConstMatMap w2(w.data() + nin * nh + nh, nh, nout);
    error += 0.5 * weight_decay_ * (w1.squaredNorm() + w2.squaredNorm());
    if (grad) {
      MatMap gw1(grad->data(), nin, nh);
      MatMap gw2(grad->data() + nin * nh + nh, nh, nout);
      gw1 += weight_decay_ * w1;
      gw2 += weight_decay_ * w2;
    }
  }
  return error;
}

double CrossEntropyObjective::evaluate_portable(const core::Vector& w, core::Vector* grad) const {
  const Eigen::Index nin = shape_.inputs(), nh = shape_.hidden(), nout = shape_.outputs();
  if (w.size() != shape_.weight_count())
    core::throw_invalid_argument(
        "weights", "expected " + std::to_string(shape_.weight_count()) + " weights, got " + std::to_string(w.size()));
  const double* p = w.data();
  ConstMatMap w1(p, nin, nh);
  Eigen::Map<const Eigen::RowVectorXd> b1(p + nin * nh, nh);
  ConstMatMap w2(p + nin * nh + nh, nh, nout);
  Eigen::Map<const Eigen::RowVectorXd> b2(p + nin * nh + nh + nh * nout, nout);

  const bool want_grad = grad != nullptr;
  if (want_grad) grad->setZero(shape_.weight_count());
  double* g = want_grad ? grad->data() : nullptr;
  MatMap gw1(g, want_grad ? nin : 0, want_grad ? nh : 0);
  Eigen::Map<Eigen::RowVectorXd> gb1(want_grad ? g + nin * nh : nullptr, want_grad ? nh : 0);
  MatMap gw2(want_grad ? g + nin * nh + nh : nullptr, want_grad ? nh : 0, want_grad ? nout : 0);
  Eigen::Map<Eigen::RowVectorXd> gb2(want_grad ? g + nin * nh + nh + nh * nout : nullptr,
                                     want_grad ? nout : 0);

  const Eigen::Index n = x_.rows();
  // Block buffers, allocated once per evaluation.
  core::RowMatrix a(kBlockRows, nh), z(kBlockRows, nh), b(kBlockRows, nout),
      d2(kBlockRows, nout), d1(kBlockRows, nh);
  ArrayBlock e(kBlockRows, nout);
  double loss = 0.0;
  for (Eigen::Index r0 = 0; r0 < n; r0 += kBlockRows) {
    const Eigen::Index m = std::min(kBlockRows, n - r0);
    auto xb = x_.middleRows(r0, m);
    auto tb = t_.middleRows(r0, m);
    auto ab = a.topRows(m);
    auto zb = z.topRows(m);
    auto bb = b.topRows(m);
    ab.noalias() = xb * w1;
    ab.rowwise() += b1;
    zb.array() = 1.0 - 2.0 / ((2.0 * ab.array()).exp() + 1.0);
    bb.noalias() = zb * w2;
    bb.rowwise() += b2;
    // Cross-entropy of logistic outputs from the activations b, stably:
    // -t ln y - (1 - t) ln(1 - y) = softplus(b) - t b.
    auto eb = e.topRows(m);
    eb = (-bb.array().abs()).exp();
    loss += (bb.array().max(0.0) + eb.log1p() - tb.array() * bb.array()).sum();
    if (want_grad) {
      auto d2b = d2.topRows(m);
      // y = logistic(b) from e = exp(-|b|); dE/db = y - t.
      d2b.array() = (bb.array() >= 0.0).select(1.0 / (1.0 + eb), eb / (1.0 + eb)) - tb.array();
      gw2.noalias() += zb.transpose() * d2b;
      gb2 += d2b.colwise().sum();
      auto d1b = d1.topRows(m);
      d1b.noalias() = d2b * w2.transpose();
      d1b.array() *= 1.0 - zb.array().square();
      gw1.noalias() += xb.transpose() * d1b;
      gb1 += d1b.colwise().sum();
    }
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  double error = loss * inv_n - target_entropy_;
  if (want_grad) *grad *= inv_n;
  if (weight_decay_ > 0.0) {
    error += 0.5 * weight_decay_ * (w1.squaredNorm() + w2.squaredNorm());
    if (want_grad) {
      gw1 += weight_decay_ * w1;
      gw2 += weight_decay_ * w2;
    }
  }
  return error;
}

GradientCheck check_gradient(const Objective& f, const core::Vector& w, double step) {
  GradientCheck out;
  f(w, &out.analytic);
  out.numeric.resize(w.size());
  core::Vector probe = w;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const double h = step * std::max(1.0, std::abs(w[i]));
    probe[i] = w[i] + h;
    const double fp = f(probe, nullptr);
    probe[i] = w[i] - h;
    const double fm = f(probe, nullptr);
    probe[i] = w[i];
    out.numeric[i] = (fp - fm) / (2.0 * h);
    const double abs_err = std::abs(out.analytic[i] - out.numeric[i]);
    const double rel_err =
        abs_err / std::max(std::abs(out.analytic[i]) + std::abs(out.numeric[i]), 1e-8);
    if (abs_err > out.max_abs_error) {
      out.max_abs_error = abs_err;
      out.worst_index = i;
    }
    out.max_rel_error = std::max(out.max_rel_error, rel_err);
  }
  return out;
}

}  // namespace midimotion::learn
