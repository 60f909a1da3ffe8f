// Minimisation of a convex function of one variable on [0, 1] (golden-section search).
#pragma once

namespace snake::geometry {

/// Returns a minimiser t* in [0, 1] of the convex f: `iterations` golden-section steps (the
/// bracket shrinks by 0.618 a step: 80 steps -> 2e-17), then the ends are compared too (the search
/// never evaluates them). Deterministic; on a flat part it returns one point of it.
template <class F>
double minimize_convex_unit(F f, int iterations = 80) {
  constexpr double kInvPhi = 0.6180339887498949;  // (sqrt(5) - 1) / 2
  double lo = 0.0, hi = 1.0;
  double t1 = hi - kInvPhi * (hi - lo), t2 = lo + kInvPhi * (hi - lo);
  double f1 = f(t1), f2 = f(t2);
  for (int it = 0; it < iterations; ++it) {
    if (f1 <= f2) {
      hi = t2;
      t2 = t1;
      f2 = f1;
      t1 = hi - kInvPhi * (hi - lo);
      f1 = f(t1);
    } else {
      lo = t1;
      t1 = t2;
      f1 = f2;
      t2 = lo + kInvPhi * (hi - lo);
      f2 = f(t2);
    }
  }
  double t = 0.5 * (lo + hi), ft = f(t);
  const double f0 = f(0.0), fe = f(1.0);
  if (f0 < ft) {
    t = 0.0;
    ft = f0;
  }
  if (fe < ft) t = 1.0;
  return t;
}

}  // namespace snake::geometry
