/* LIGGGHTS-Unsat -- adaptive Gauss-Kronrod (7-15) quadrature.
 * Used by unsat_region_volume.h and by the unit tests' independent checks.
 * Nodes and weights: Piessens et al., QUADPACK (1983), routine qk15. */
#ifndef LIGGGHTS_UNSAT_QUADRATURE_H
#define LIGGGHTS_UNSAT_QUADRATURE_H

#include <cmath>

namespace unsat {

/** One 7-15 Gauss-Kronrod rule on [a, b]; err = |Kronrod - Gauss|. */
template <class F>
double gk15(const F &f, double a, double b, double &err) {
  static const double xgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                0.207784955007898467600689403773245, 0.0};
  static const double wgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
  static const double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                               0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
  const double c = 0.5 * (a + b), h = 0.5 * (b - a), fc = f(c);
  double rk = fc * wgk[7], rg = fc * wg[3];
  for (int j = 0; j < 7; ++j) {
    const double x = h * xgk[j], s = f(c - x) + f(c + x);
    rk += wgk[j] * s;
    if (j % 2 == 1) rg += wg[j / 2] * s;
  }
  err = std::fabs((rk - rg) * h);
  return rk * h;
}

/** Adaptive bisection to an absolute tolerance; the depth cap (2^16
 *  intervals at most) keeps rounding noise from forcing endless splitting. */
template <class F>
double integrate_gk(const F &f, double a, double b, double tol, int depth = 0) {
  double err;
  const double v = gk15(f, a, b, err);
  if (err <= tol || depth >= 16) return v;
  const double m = 0.5 * (a + b);
  return integrate_gk(f, a, m, 0.5 * tol, depth + 1) + integrate_gk(f, m, b, 0.5 * tol, depth + 1);
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_QUADRATURE_H
