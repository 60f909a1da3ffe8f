// Where one contact sits in the impulse vector Lambda of the prox problem (60).
#pragma once

namespace snake {

/// One contact's rows in Lambda and gamma: the normal at `row`, the two tangents after it.
struct ContactRows {
  int row = 0;      // first row
  int nrows = 1;    // 1 (normal only) or 3 (normal + 2 tangents)
  double mu = 0.0;  // friction coefficient [-]; with s1, s2 < 1 the larger one
  // Friction ellipse: semi-axes mu s1 lambda_N and mu s2 lambda_N along the two tangent rows
  // (1, 1: the disk of isotropic Coulomb friction).
  double s1 = 1.0, s2 = 1.0;
  // Scales (beyond the paper): the semi-axis toward +t1 is mu s1b lambda_N and the one toward
  // -t1 is mu s1 lambda_N (the union of two half-ellipses); s1b = s1 is the ellipse.
  double s1b = 1.0;
  double r_N = 2.0;  // prox parameter of the normal law
  double r_T = 0.5;  // prox parameter of the friction law
};

}  // namespace snake
