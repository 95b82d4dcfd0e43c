// The body of one vectorised kernel, included once per instruction set (by
// mlp_kernel_avx512.cpp and mlp_kernel_avx2.cpp) inside its own namespace
// and `#pragma GCC target` region.
// It expects the vector helpers V, kW (lanes), vset1, vzero, vload, vstore,
// vadd, vsub, vmul, vdiv, vfma (a*b+c), vmax, vmin, vabs, vneg, vround,
// vselect_ge (a >= 0 ? x : y), vselect_gt (a > b ? x : y) and vscale2
// (p 2^n for an integral-valued n, see vexp).
//
// Each vector holds kW rows (the layout of pack_rows), so every operation
// below works on kW rows at once and the hidden and output counts are
// compile-time constants: the accumulators live in registers. Rows go in
// blocks of kBlockVectors row-vectors; a block's inputs stay in the L1 cache
// between the forward pass and the input-weight gradient, so they are read
// from memory once per evaluation.

constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kLog2e = 1.44269504088896338700e+00;

// exp(x), |relative error| ~ 1 ulp: x = n ln2 + r with |r| <= ln2 / 2, and
// 2^n p(r) with p the degree-11 polynomial interpolating exp at the
// Chebyshev nodes of [-ln2/2, ln2/2] (|p / exp - 1| < 1.7e-17 there).
// x is clamped to [-700, 700] first (e^700 ~ 1e304), which keeps 2^n a
// normal double for vscale2(p, n) = p 2^n and huge arguments finite.
inline V vexp(V x) {
  // (min and max return their second operand when either is NaN: x goes
  // second so that a NaN stays NaN, as in the portable path.)
  x = vmax(vset1(-700.0), vmin(vset1(700.0), x));
  const V n = vround(vmul(x, vset1(kLog2e)));
  V r = vfma(n, vset1(-kLn2Hi), x);
  r = vfma(n, vset1(-kLn2Lo), r);
  // Estrin's scheme: a dependency chain of 5 instead of Horner's 12, so
  // that more of the work overlaps.
  const V r2 = vmul(r, r), r4 = vmul(r2, r2), r8 = vmul(r4, r4);
  const V p01 = vadd(r, vset1(1.0));
  const V p23 = vfma(r, vset1(0.1666666666666668), vset1(0.5000000000000019));
  const V p45 = vfma(r, vset1(0.008333333333319601), vset1(0.0416666666664881));
  const V p67 = vfma(r, vset1(0.00019841269890047113), vset1(0.0013888888952314775));
  const V p89 = vfma(r, vset1(2.755724091857897e-06), vset1(2.4801485482328494e-05));
  const V pab = vfma(r, vset1(2.5110037605963777e-08), vset1(2.763263963904103e-07));
  const V p03 = vfma(r2, p23, p01), p47 = vfma(r2, p67, p45), p8b = vfma(r2, pab, p89);
  const V p = vfma(r8, p8b, vfma(r4, p47, p03));
  return vscale2(p, n);
}

// log(1 + e) for e in [0, 1]: 2 atanh(s) with s = e / (2 + e), or, when
// 1 + e > sqrt(2), ln 2 + 2 atanh((e - 1) / (e + 3)); |s| <= 0.172.
inline V vlog1p_unit(V e) {
  const V big = vset1(0.41421356237309504880);
  const V s = vdiv(vselect_gt(e, big, vsub(e, vset1(1.0)), e),
                   vadd(e, vselect_gt(e, big, vset1(3.0), vset1(2.0))));
  const V add = vselect_gt(e, big, vset1(0.69314718055994530942), vzero());
  // atanh(s) / s = sum of s^2k / (2k + 1), k = 0..10, by Estrin's scheme.
  const V u = vmul(s, s), u2 = vmul(u, u), u4 = vmul(u2, u2), u8 = vmul(u4, u4);
  const V q01 = vfma(u, vset1(1.0 / 3.0), vset1(1.0));
  const V q23 = vfma(u, vset1(1.0 / 7.0), vset1(1.0 / 5.0));
  const V q45 = vfma(u, vset1(1.0 / 11.0), vset1(1.0 / 9.0));
  const V q67 = vfma(u, vset1(1.0 / 15.0), vset1(1.0 / 13.0));
  const V q89 = vfma(u, vset1(1.0 / 19.0), vset1(1.0 / 17.0));
  const V q03 = vfma(u2, q23, q01), q47 = vfma(u2, q67, q45), q8a = vfma(u2, vset1(1.0 / 21.0), q89);
  const V q07 = vfma(u4, q47, q03);
  const V p = vfma(u8, q8a, q07);
  return vfma(vmul(vset1(2.0), s), p, add);
}

// tanh(a) = 1 - 2 / (exp(2a) + 1)
inline V vtanh(V a) {
  return vsub(vset1(1.0), vdiv(vset1(2.0), vadd(vexp(vadd(a, a)), vset1(1.0))));
}

constexpr int kBlockVectors = 8;
// Inputs are prefetched this many row-vectors (two blocks) ahead: with the
// hardware prefetcher alone the kernel waits on memory at sizes past the
// caches (measured: about 15% slower at 130k rows).
constexpr int kPrefetchVectors = 16;

// Hidden activations tanh(x w1 + b1) of R row-vectors starting at x, while
// the inputs `next` (the same place kPrefetchVectors row-vectors on) are
// prefetched.
template <int NH, int R>
inline void forward_rows(const double* x, int nin, const double* w1, const double* b1, V* out,
                         const double* next) {
  V a[R][NH];
#pragma GCC unroll 16
  for (int j = 0; j < NH; ++j) {
    const V b = vset1(b1[j]);
#pragma GCC unroll 4
    for (int r = 0; r < R; ++r) a[r][j] = b;
  }
  for (int i = 0; i < nin; ++i) {
    V xv[R];
#pragma GCC unroll 4
    for (int r = 0; r < R; ++r) {
      xv[r] = vload(x + (r * nin + i) * kW);
      __builtin_prefetch(next + (r * nin + i) * kW, 0, 3);
    }
#pragma GCC unroll 16
    for (int j = 0; j < NH; ++j) {
      const V wv = vset1(w1[i * NH + j]);
#pragma GCC unroll 4
      for (int r = 0; r < R; ++r) a[r][j] = vfma(xv[r], wv, a[r][j]);
    }
  }
#pragma GCC unroll 4
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 16
    for (int j = 0; j < NH; ++j) out[r * NH + j] = vtanh(a[r][j]);
}

// g1[i][j] += sum over the block's rows of x[i] d1[j], for inputs i0..i0+G-1.
template <int NH, int G>
inline void add_input_gradient(const double* xb, int nin, int i0, int mv, const V* d1b, V* g1) {
  V acc[G][NH];
#pragma GCC unroll 4
  for (int a = 0; a < G; ++a)
#pragma GCC unroll 16
    for (int j = 0; j < NH; ++j) acc[a][j] = vzero();
  for (int v = 0; v < mv; ++v) {
    const double* xv = xb + (v * nin + i0) * kW;
    const V* d = d1b + v * NH;
#pragma GCC unroll 4
    for (int a = 0; a < G; ++a) {
      const V x = vload(xv + a * kW);
#pragma GCC unroll 16
      for (int j = 0; j < NH; ++j) acc[a][j] = vfma(x, d[j], acc[a][j]);
    }
  }
#pragma GCC unroll 4
  for (int a = 0; a < G; ++a)
#pragma GCC unroll 16
    for (int j = 0; j < NH; ++j) g1[(i0 + a) * NH + j] = vadd(g1[(i0 + a) * NH + j], acc[a][j]);
}

// Sum of the lanes of v, in lane order.
inline double lane_sum(V v) {
  alignas(64) double lanes[kW];
  vstore(lanes, v);
  double s = 0.0;
  for (int l = 0; l < kW; ++l) s += lanes[l];
  return s;
}

// Vector accumulators a loop may keep in registers, leaving room for its
// operands: AVX-512 has 32 vector registers, AVX2 16.
constexpr int kAccumulators = kW == 8 ? 24 : 12;

// The first of a > b > c whose product with n fits the budget, else 1.
constexpr int fit_accumulators(int n, int a, int b, int c) {
  return a * n <= kAccumulators ? a : b * n <= kAccumulators ? b : c * n <= kAccumulators ? c : 1;
}

template <int NH, int NOUT>
double run(const KernelArgs& k) {
  // Row-vectors per step of the hidden layer (R * NH independent FMA
  // chains; each broadcast weight serves R vectors), and inputs per step of
  // the input-weight gradient (G * NH accumulators).
  constexpr int R = fit_accumulators(NH, 4, 2, 1);
  constexpr int G = fit_accumulators(NH, 4, 3, 2);
  const int nin = k.nin;
  const double* w1 = k.w;
  const double* b1 = w1 + nin * NH;
  const double* w2 = b1 + NH;
  const double* b2 = w2 + NH * NOUT;
  const bool want_grad = k.grad != nullptr;
  const Eigen::Index nv = (k.rows + kW - 1) / kW;
  const int tail = static_cast<int>(k.rows - (nv - 1) * kW);  // real rows of the last vector
  alignas(64) double tail_lanes[kW];
  for (int l = 0; l < kW; ++l) tail_lanes[l] = l < tail ? 1.0 : 0.0;
  const V tail_mask = vload(tail_lanes);
  const V one = vset1(1.0);

  // Per-lane sums of the input-weight gradient, nin * NH vectors.
  const AlignedDoubles g1_store = allocate_aligned(want_grad ? static_cast<std::size_t>(nin) * NH * kW : 0);
  V* g1 = reinterpret_cast<V*>(g1_store.get());
  V g2[NH * NOUT], gb1[NH], gb2[NOUT], loss[NOUT];
  for (int p = 0; p < NH * NOUT; ++p) g2[p] = vzero();
  for (int j = 0; j < NH; ++j) gb1[j] = vzero();
  for (int o = 0; o < NOUT; ++o) gb2[o] = loss[o] = vzero();
  V zb[kBlockVectors * NH], d1b[kBlockVectors * NH];

  for (Eigen::Index v0 = 0; v0 < nv; v0 += kBlockVectors) {
    const int mv = static_cast<int>(std::min<Eigen::Index>(kBlockVectors, nv - v0));
    const double* xb = k.x + v0 * nin * kW;
    const double* tb = k.t + v0 * NOUT * kW;
    // Hidden layer, R row-vectors at a time. The prefetch points at the
    // same rows kPrefetchVectors on while they are in the range, else at
    // this block (already in cache): no pointer past the data is formed.
    int v = 0;
    const double* ahead = v0 + kPrefetchVectors + mv <= nv ? xb + kPrefetchVectors * nin * kW : xb;
    for (; v + R <= mv; v += R)
      forward_rows<NH, R>(xb + v * nin * kW, nin, w1, b1, zb + v * NH, ahead + v * nin * kW);
    for (; v < mv; ++v) forward_rows<NH, 1>(xb + v * nin * kW, nin, w1, b1, zb + v * NH, ahead + v * nin * kW);

    // Outputs, error, output deltas, hidden deltas.
    for (v = 0; v < mv; ++v) {
      const V* z = zb + v * NH;
      const double* tv = tb + v * NOUT * kW;
      const bool partial = v0 + v == nv - 1 && tail < kW;
      V d2[NOUT] = {};
#pragma GCC unroll 4
      for (int o = 0; o < NOUT; ++o) {
        V b = vset1(b2[o]);
#pragma GCC unroll 16
        for (int j = 0; j < NH; ++j) b = vfma(z[j], vset1(w2[j * NOUT + o]), b);
        const V t = vload(tv + o * kW);
        const V e = vexp(vneg(vabs(b)));
        // softplus(b) - t b = -t ln y - (1 - t) ln(1 - y)
        V c = vsub(vadd(vmax(b, vzero()), vlog1p_unit(e)), vmul(t, b));
        if (partial) c = vmul(c, tail_mask);
        loss[o] = vadd(loss[o], c);
        if (want_grad) {
          // y = logistic(b) from e = exp(-|b|); dE/db = y - t.
          const V inv = vdiv(one, vadd(one, e));
          V d = vsub(vselect_ge(b, inv, vmul(e, inv)), t);
          if (partial) d = vmul(d, tail_mask);
          d2[o] = d;
        }
      }
      if (!want_grad) continue;
#pragma GCC unroll 4
      for (int o = 0; o < NOUT; ++o) gb2[o] = vadd(gb2[o], d2[o]);
#pragma GCC unroll 16
      for (int j = 0; j < NH; ++j) {
        V s = vzero();
#pragma GCC unroll 4
        for (int o = 0; o < NOUT; ++o) {
          g2[j * NOUT + o] = vfma(z[j], d2[o], g2[j * NOUT + o]);
          s = vfma(d2[o], vset1(w2[j * NOUT + o]), s);
        }
        const V d1 = vmul(s, vsub(one, vmul(z[j], z[j])));
        gb1[j] = vadd(gb1[j], d1);
        d1b[v * NH + j] = d1;
      }
    }
    if (!want_grad) continue;

    // Input-weight gradient from the block's inputs, still in cache.
    int i0 = 0;
    for (; i0 + G <= nin; i0 += G) add_input_gradient<NH, G>(xb, nin, i0, mv, d1b, g1);
    for (; i0 < nin; ++i0) add_input_gradient<NH, 1>(xb, nin, i0, mv, d1b, g1);
  }

  double total = 0.0;
  for (int o = 0; o < NOUT; ++o) total += lane_sum(loss[o]);
  if (want_grad) {
    double* gw1 = k.grad;
    double* gb1o = gw1 + nin * NH;
    double* gw2 = gb1o + NH;
    double* gb2o = gw2 + NH * NOUT;
    for (int p = 0; p < nin * NH; ++p) gw1[p] += lane_sum(g1[p]);
    for (int j = 0; j < NH; ++j) gb1o[j] += lane_sum(gb1[j]);
    for (int p = 0; p < NH * NOUT; ++p) gw2[p] += lane_sum(g2[p]);
    for (int o = 0; o < NOUT; ++o) gb2o[o] += lane_sum(gb2[o]);
  }
  return total;
}

template <int NH>
KernelFn pick_outputs(int nout) {
  switch (nout) {
    case 1: return &run<NH, 1>;
    case 2: return &run<NH, 2>;
    case 3: return &run<NH, 3>;
    case 4: return &run<NH, 4>;
    default: return nullptr;
  }
}

template <int... H>
KernelFn pick_hidden(int nh, int nout, std::integer_sequence<int, H...>) {
  KernelFn f = nullptr;
  ((nh == H + 1 ? (f = pick_outputs<H + 1>(nout), 0) : 0), ...);
  return f;
}

KernelFn pick(int nh, int nout) {
  if (nh < 1 || nh > kMaxHidden) return nullptr;
  return pick_hidden(nh, nout, std::make_integer_sequence<int, kMaxHidden>{});
}
