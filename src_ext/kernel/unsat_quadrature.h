/* LIGGGHTS-Unsat -- quadrature.
 *  - integrate_de: tanh-sinh (double exponential) quadrature, Takahasi &
 *    Mori (1974), Publ. RIMS Kyoto Univ. 9, 721-741; used by
 *    unsat_region_volume.h, whose slice areas have square-root kinks at the
 *    ends of every piece, where the rule's points crowd;
 *  - integrate_gk: adaptive Gauss-Kronrod (7-15), nodes and weights of
 *    Piessens et al., QUADPACK (1983), routine qk15; the unit tests'
 *    independent checks. */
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

/** Tanh-sinh quadrature of f over [a, b] to an absolute tolerance:
 *  x = c + h tanh(pi/2 sinh t), t = k s for |t| <= 3.5, the step s halved
 *  (reusing the points) until two estimates differ by at most tol; the
 *  error of the last is then far below tol (it falls doubly exponentially
 *  with the level).  Points near an end are placed by their distance from
 *  it, 2 h / (exp(2u) + 1), so that none is rounded onto the end. */
template <class F>
double integrate_de(const F &f, double a, double b, double tol) {
  if (!(b > a)) return 0.0;
  const double c = 0.5 * (a + b), h = 0.5 * (b - a), hpi = 1.5707963267948966;
  const double tmax = 3.5;
  // the sum over t = k s of w(t) (f(x(t)) + f(x(-t))), w = h pi/2 cosh t / cosh^2(pi/2 sinh t)
  auto pair = [&](double t) {
    const double u = hpi * std::sinh(t), e = std::exp(2.0 * u);
    const double delta = 2.0 * h / (e + 1.0);                // distance of x(t) from b, and of x(-t) from a
    const double ch = std::cosh(u);
    const double w = h * hpi * std::cosh(t) / (ch * ch);
    return w * (f(b - delta) + f(a + delta));
  };
  double s = 1.0;
  double sum = h * hpi * f(c);  // t = 0
  for (double t = s; t <= tmax; t += s) sum += pair(t);
  double prev = s * sum;
  for (int level = 1; level <= 10; ++level) {
    s *= 0.5;
    for (double t = s; t <= tmax; t += 2.0 * s) sum += pair(t);  // the new (odd) points
    const double est = s * sum;
    if (level >= 3 && std::fabs(est - prev) <= tol) return est;
    prev = est;
  }
  return prev;
}

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_QUADRATURE_H
