// The body of one vectorised kernel, included once per instruction set by
// mlp_kernel.cpp inside its own namespace and `#pragma GCC target` region.
// It expects the vector helpers V, kW (lanes), vset1, vzero, vload, vstore,
// vadd, vsub, vmul, vdiv, vfma (a*b+c), vmax, vabs, vneg, vselect_ge
// (a >= 0 ? x : y), vselect_gt (a > b ? x : y) and vexp2i (2^n for an
// integral-valued double vector).
//
// Layout per evaluation: hidden units padded to G*kW lanes (zero weights in
// the pad, so their activations are tanh(0) = 0 and contribute nothing),
// outputs padded to kW lanes (masked out of the error and the gradient).
// Rows go in blocks of kBlock; within a block in groups of 4 so that 4*G
// accumulators hide the FMA latency. The inputs of a block stay in cache
// between the forward pass and the input-weight gradient.

constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kLog2e = 1.44269504088896338700e+00;

// exp(x), |relative error| ~ 1 ulp, for x clamped to [-700, 700].
inline V vexp(V x) {
  x = vmax(vmin(x, vset1(700.0)), vset1(-700.0));
  const V n = vround(vmul(x, vset1(kLog2e)));
  V r = vfma(n, vset1(-kLn2Hi), x);
  r = vfma(n, vset1(-kLn2Lo), r);
  // Taylor polynomial of degree 13 on |r| <= ln2 / 2 (truncation < 1e-17).
  V p = vset1(1.0 / 6227020800.0);
  p = vfma(p, r, vset1(1.0 / 479001600.0));
  p = vfma(p, r, vset1(1.0 / 39916800.0));
  p = vfma(p, r, vset1(1.0 / 3628800.0));
  p = vfma(p, r, vset1(1.0 / 362880.0));
  p = vfma(p, r, vset1(1.0 / 40320.0));
  p = vfma(p, r, vset1(1.0 / 5040.0));
  p = vfma(p, r, vset1(1.0 / 720.0));
  p = vfma(p, r, vset1(1.0 / 120.0));
  p = vfma(p, r, vset1(1.0 / 24.0));
  p = vfma(p, r, vset1(1.0 / 6.0));
  p = vfma(p, r, vset1(0.5));
  p = vfma(p, r, vset1(1.0));
  p = vfma(p, r, vset1(1.0));
  return vmul(p, vexp2i(n));
}

// log(1 + e) for e in [0, 1]: 2 atanh(s) with s = e / (2 + e), or, when
// 1 + e > sqrt(2), ln 2 + 2 atanh((e - 1) / (e + 3)); |s| <= 0.172.
inline V vlog1p_unit(V e) {
  const V big = vset1(0.41421356237309504880);
  const V s = vselect_gt(e, big, vdiv(vsub(e, vset1(1.0)), vadd(e, vset1(3.0))),
                         vdiv(e, vadd(e, vset1(2.0))));
  const V add = vselect_gt(e, big, vset1(0.69314718055994530942), vzero());
  const V s2 = vmul(s, s);
  V p = vset1(1.0 / 21.0);
  p = vfma(p, s2, vset1(1.0 / 19.0));
  p = vfma(p, s2, vset1(1.0 / 17.0));
  p = vfma(p, s2, vset1(1.0 / 15.0));
  p = vfma(p, s2, vset1(1.0 / 13.0));
  p = vfma(p, s2, vset1(1.0 / 11.0));
  p = vfma(p, s2, vset1(1.0 / 9.0));
  p = vfma(p, s2, vset1(1.0 / 7.0));
  p = vfma(p, s2, vset1(1.0 / 5.0));
  p = vfma(p, s2, vset1(1.0 / 3.0));
  p = vfma(p, s2, vset1(1.0));
  return vfma(vmul(vset1(2.0), s), p, add);
}

// tanh(a) = 1 - 2 / (exp(2a) + 1)
inline V vtanh(V a) {
  return vsub(vset1(1.0), vdiv(vset1(2.0), vadd(vexp(vadd(a, a)), vset1(1.0))));
}

constexpr int kBlock = 32;

template <int G>
double run(const KernelArgs& k) {
  constexpr int HP = G * kW;
  const int nin = k.nin, nh = k.nh, nout = k.nout;
  const double* w1 = k.w;
  const double* b1 = w1 + nin * nh;
  const double* w2 = b1 + nh;
  const double* b2 = w2 + nh * nout;
  const bool want_grad = k.grad != nullptr;

  // Padded copies of the weights (small: a few KB).
  std::vector<double> w1p(static_cast<std::size_t>(nin) * HP, 0.0), w2t(static_cast<std::size_t>(nout) * HP, 0.0),
      w2p(static_cast<std::size_t>(nh) * kW, 0.0), g1(want_grad ? static_cast<std::size_t>(nin) * HP : 0, 0.0),
      g2(want_grad ? static_cast<std::size_t>(nh) * kW : 0, 0.0);
  alignas(64) double b1p[HP] = {}, b2p[kW] = {}, maskp[kW] = {};
  for (int i = 0; i < nin; ++i)
    for (int j = 0; j < nh; ++j) w1p[i * HP + j] = w1[i * nh + j];
  for (int j = 0; j < nh; ++j) b1p[j] = b1[j];
  for (int j = 0; j < nh; ++j)
    for (int o = 0; o < nout; ++o) {
      w2p[j * kW + o] = w2[j * nout + o];
      w2t[o * HP + j] = w2[j * nout + o];
    }
  for (int o = 0; o < nout; ++o) {
    b2p[o] = b2[o];
    maskp[o] = 1.0;
  }
  const V mask = vload(maskp);
  const V one = vset1(1.0);

  alignas(64) double zb[kBlock * HP];
  alignas(64) double d1b[kBlock * HP];
  // Dense output buffers with room for the padded last vectors.
  alignas(64) double ob[kBlock * kW + 3 * kW];
  alignas(64) double tpad[kBlock * kW + 3 * kW];
  // lane_mask + c * kW: the first c lanes 1, the rest 0 (c = 0..kW).
  alignas(64) double lane_mask[(kW + 1) * kW];
  for (int c = 0; c <= kW; ++c)
    for (int l = 0; l < kW; ++l) lane_mask[c * kW + l] = l < c ? 1.0 : 0.0;
  V loss = vzero();
  V gb1[G];
  for (int g = 0; g < G; ++g) gb1[g] = vzero();
  V gb2 = vzero();

  for (Eigen::Index r0 = 0; r0 < k.rows; r0 += kBlock) {
    const int m = static_cast<int>(std::min<Eigen::Index>(kBlock, k.rows - r0));
    const double* xb = k.x + r0 * nin;
    const double* tb = k.t + r0 * nout;
    // Hidden activations, 4 rows at a time.
    int r = 0;
    // (Named accumulators, not an array: GCC keeps arrays of vectors on the
    // stack, which chains every FMA through a store and a load.)
    // Eight rows at a time: eight independent FMA chains cover the FMA
    // latency (4 cycles) at two FMAs per cycle.
    for (; r + 8 <= m; r += 8) {
      const double* x0 = xb + r * nin;
      for (int g = 0; g < G; ++g) {
        V a0 = vload(b1p + g * kW), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0;
        const double* wp = &w1p[g * kW];
        for (int i = 0; i < nin; ++i) {
          const V wv = vload(wp + i * HP);
          a0 = vfma(vset1(x0[i]), wv, a0);
          a1 = vfma(vset1(x0[nin + i]), wv, a1);
          a2 = vfma(vset1(x0[2 * nin + i]), wv, a2);
          a3 = vfma(vset1(x0[3 * nin + i]), wv, a3);
          a4 = vfma(vset1(x0[4 * nin + i]), wv, a4);
          a5 = vfma(vset1(x0[5 * nin + i]), wv, a5);
          a6 = vfma(vset1(x0[6 * nin + i]), wv, a6);
          a7 = vfma(vset1(x0[7 * nin + i]), wv, a7);
        }
        double* out = zb + r * HP + g * kW;
        vstore(out, a0);
        vstore(out + HP, a1);
        vstore(out + 2 * HP, a2);
        vstore(out + 3 * HP, a3);
        vstore(out + 4 * HP, a4);
        vstore(out + 5 * HP, a5);
        vstore(out + 6 * HP, a6);
        vstore(out + 7 * HP, a7);
      }
    }
    for (; r < m; ++r) {
      V acc[G];
      for (int g = 0; g < G; ++g) acc[g] = vload(b1p + g * kW);
      const double* x0 = xb + r * nin;
      for (int i = 0; i < nin; ++i) {
        const V xv = vset1(x0[i]);
        for (int g = 0; g < G; ++g) acc[g] = vfma(xv, vload(&w1p[i * HP + g * kW]), acc[g]);
      }
      for (int g = 0; g < G; ++g) vstore(zb + r * HP + g * kW, acc[g]);
    }
    {
      int p = 0;
      for (; p + 2 * kW <= m * HP; p += 2 * kW) {
        const V a0 = vtanh(vload(zb + p)), a1 = vtanh(vload(zb + p + kW));
        vstore(zb + p, a0);
        vstore(zb + p + kW, a1);
      }
      for (; p < m * HP; p += kW) vstore(zb + p, vtanh(vload(zb + p)));
    }

    // Output activations b (m x nout, dense: rows follow each other so that
    // the transcendental pass below fills whole vectors also for 1 output).
    for (r = 0; r < m; ++r) {
      const double* z = zb + r * HP;
      V b = vload(b2p);
      for (int j = 0; j < nh; ++j) b = vfma(vset1(z[j]), vload(&w2p[j * kW]), b);
      vstore(ob + r * nout, b);  // lanes past nout are overwritten by the next row
    }
    // Error and output deltas over the dense block, two vectors per step
    // for instruction-level parallelism; the last vector is padded.
    const int count = m * nout;
    for (int p = count; p < count + 2 * kW; ++p) ob[p] = 0.0;
    // Targets straight from the input; only the last (padded) step is copied.
    const int whole = count - count % (2 * kW);
    for (int p = whole; p < count; ++p) tpad[p] = tb[p];
    for (int p = count; p < count + 2 * kW; ++p) tpad[p] = 0.0;
    for (int p = 0; p < count; p += 2 * kW) {
      const V b0 = vload(ob + p), b1v = vload(ob + p + kW);
      const double* tp = p < whole ? tb + p : tpad + p;
      const V t0 = vload(tp), t1 = vload(tp + kW);
      const V e0 = vexp(vneg(vabs(b0))), e1 = vexp(vneg(vabs(b1v)));
      // softplus(b) - t b = -t ln y - (1 - t) ln(1 - y)
      V c0 = vsub(vadd(vmax(b0, vzero()), vlog1p_unit(e0)), vmul(t0, b0));
      V c1 = vsub(vadd(vmax(b1v, vzero()), vlog1p_unit(e1)), vmul(t1, b1v));
      if (p + 2 * kW > count) {  // mask the padding
        c0 = vmul(c0, vload(lane_mask + std::max(0, std::min(kW, count - p)) * kW));
        c1 = vmul(c1, vload(lane_mask + std::max(0, std::min(kW, count - p - kW)) * kW));
      }
      loss = vadd(loss, vadd(c0, c1));
      if (!want_grad) continue;
      const V i0 = vdiv(one, vadd(one, e0)), i1 = vdiv(one, vadd(one, e1));
      vstore(ob + p, vsub(vselect_ge(b0, i0, vmul(e0, i0)), t0));
      vstore(ob + p + kW, vsub(vselect_ge(b1v, i1, vmul(e1, i1)), t1));
    }
    if (!want_grad) continue;
    // Hidden deltas and the output-weight gradient, per row.
    for (r = 0; r < m; ++r) {
      const double* z = zb + r * HP;
      const double* d2s = ob + r * nout;
      const V d2 = vmul(vload(d2s), mask);
      gb2 = vadd(gb2, d2);
      for (int j = 0; j < nh; ++j) vstore(&g2[j * kW], vfma(vset1(z[j]), d2, vload(&g2[j * kW])));
      for (int g = 0; g < G; ++g) {
        V a = vzero();
        for (int o = 0; o < nout; ++o) a = vfma(vset1(d2s[o]), vload(&w2t[o * HP + g * kW]), a);
        const V zv = vload(z + g * kW);
        const V d1 = vmul(a, vsub(one, vmul(zv, zv)));
        vstore(d1b + r * HP + g * kW, d1);
        gb1[g] = vadd(gb1[g], d1);
      }
    }

    // Input-weight gradient: g1[i] += x[r][i] d1[r], 4 rows at a time.
    for (r = 0; r + 4 <= m; r += 4) {
      const double* x0 = xb + r * nin;
      const double* x1 = x0 + nin;
      const double* x2 = x1 + nin;
      const double* x3 = x2 + nin;
      for (int g = 0; g < G; ++g) {
        const V d0 = vload(d1b + r * HP + g * kW), d1 = vload(d1b + (r + 1) * HP + g * kW),
                d2 = vload(d1b + (r + 2) * HP + g * kW), d3 = vload(d1b + (r + 3) * HP + g * kW);
        double* gp = &g1[g * kW];
        for (int i = 0; i < nin; ++i) {
          // Two short chains instead of one of four.
          V a = vfma(vset1(x0[i]), d0, vload(gp + i * HP));
          V b = vmul(vset1(x1[i]), d1);
          a = vfma(vset1(x2[i]), d2, a);
          b = vfma(vset1(x3[i]), d3, b);
          vstore(gp + i * HP, vadd(a, b));
        }
      }
    }
    for (; r < m; ++r) {
      const double* x0 = xb + r * nin;
      for (int i = 0; i < nin; ++i) {
        double* gi = &g1[i * HP];
        const V xv = vset1(x0[i]);
        for (int g = 0; g < G; ++g)
          vstore(gi + g * kW, vfma(xv, vload(d1b + r * HP + g * kW), vload(gi + g * kW)));
      }
    }
  }

  alignas(64) double lanes[kW];
  vstore(lanes, loss);
  double total = 0.0;
  for (int l = 0; l < kW; ++l) total += lanes[l];
  if (want_grad) {
    double* gw1 = k.grad;
    double* gb1o = gw1 + nin * nh;
    double* gw2 = gb1o + nh;
    double* gb2o = gw2 + nh * nout;
    for (int i = 0; i < nin; ++i)
      for (int j = 0; j < nh; ++j) gw1[i * nh + j] += g1[i * HP + j];
    alignas(64) double hb[HP];
    for (int g = 0; g < G; ++g) vstore(hb + g * kW, gb1[g]);
    for (int j = 0; j < nh; ++j) gb1o[j] += hb[j];
    for (int j = 0; j < nh; ++j)
      for (int o = 0; o < nout; ++o) gw2[j * nout + o] += g2[j * kW + o];
    vstore(lanes, gb2);
    for (int o = 0; o < nout; ++o) gb2o[o] += lanes[o];
  }
  return total;
}

KernelFn pick(int nh, int nout) {
  if (nout > kW) return nullptr;
  switch ((nh + kW - 1) / kW) {
    case 1: return &run<1>;
    case 2: return &run<2>;
    case 3: return &run<3>;
    case 4: return &run<4>;
    default: return nullptr;
  }
}
