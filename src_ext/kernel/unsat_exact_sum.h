/* LIGGGHTS-Unsat -- exact, order-independent summation of doubles.
 *
 * Water totals must not depend on the number of MPI ranks (DEVELOPERS.md).
 * Floating-point sums depend on the order of the terms, so totals are kept
 * in a fixed-point "superaccumulator": every double is split at its binary
 * exponent into 32-bit chunks that are added, as integers, into int64 limbs
 * covering binary exponents EMIN .. EMIN + 32 * NLIMB.  Integer addition is
 * exact and associative, so the limbs after an MPI sum are the same for any
 * decomposition, and so is the double they are converted to.
 *
 * Range: |x| in [2^-267, 2^317) (about 1e-80 .. 1e95) is represented
 * exactly; values outside it are not added and are counted in `lost`.
 * Each limb absorbs at least 2^30 additions before it could overflow.
 * No LIGGGHTS dependency; unit-tested in tests/kernel/test_exact_sum.cpp.
 */
#ifndef LIGGGHTS_UNSAT_EXACT_SUM_H
#define LIGGGHTS_UNSAT_EXACT_SUM_H

#include <cmath>
#include <cstdint>
#include <cstring>

namespace unsat {

class ExactSum {
 public:
  static constexpr int NLIMB = 20;       // 20 x 32 bits = 640 bits
  static constexpr int EMIN = -320;      // binary exponent of limb 0's lowest bit

  ExactSum() { clear(); }
  void clear() { std::memset(limb, 0, sizeof limb); lost = 0; }

  void add(double x) {
    // |x| = M 2^p with the integer mantissa M and the exponent p of its lsb,
    // read off the IEEE-754 binary64 fields (what frexp and ldexp give, at
    // a fraction of their cost: the sums run over every bond and ball)
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const int be = static_cast<int>((bits >> 52) & 0x7ff);  // biased exponent
    const uint64_t frac = bits & ((uint64_t(1) << 52) - 1);
    if (be == 0x7ff) { ++lost; return; }                    // inf, nan
    if (be == 0) {                                          // zero, subnormal (< 2^-1022: below the range)
      if (frac != 0) ++lost;
      return;
    }
    const uint64_t M = frac | (uint64_t(1) << 52);          // 53-bit integer mantissa
    const int shift = be - 1075 - EMIN;                      // bit position of M's lsb
    if (shift < 0 || shift + 53 > 32 * (NLIMB - 1)) { ++lost; return; }
    const int k = shift / 32, b = shift % 32;
    // M << b spans at most 53 + 31 = 84 bits: three 32-bit chunks
    const unsigned __int128 P = static_cast<unsigned __int128>(M) << b;
    const int64_t sgn = (bits >> 63) ? -1 : 1;
    limb[k] += sgn * static_cast<int64_t>(static_cast<uint64_t>(P) & 0xffffffffULL);
    if (k + 1 < NLIMB) limb[k + 1] += sgn * static_cast<int64_t>(static_cast<uint64_t>(P >> 32) & 0xffffffffULL);
    if (k + 2 < NLIMB) limb[k + 2] += sgn * static_cast<int64_t>(static_cast<uint64_t>(P >> 64) & 0xffffffffULL);
  }

  void add(const ExactSum &o) {
    for (int i = 0; i < NLIMB; ++i) limb[i] += o.limb[i];
    lost += o.lost;
  }

  /** Deterministic conversion: carries are propagated, then the limbs are
   *  summed from the top with compensated arithmetic. */
  double value() const {
    int64_t c[NLIMB];
    std::memcpy(c, limb, sizeof c);
    // propagate carries so that c[i] in [0, 2^32) for i < NLIMB-1
    for (int i = 0; i < NLIMB - 1; ++i) {
      const int64_t q = floordiv(c[i]);
      c[i] -= q * (int64_t(1) << 32);
      c[i + 1] += q;
    }
    double s = 0.0, comp = 0.0;
    for (int i = NLIMB - 1; i >= 0; --i) {
      const double t = std::ldexp(static_cast<double>(c[i]), EMIN + 32 * i);
      const double y = s + t;
      comp += (std::fabs(s) >= std::fabs(t)) ? (s - y) + t : (t - y) + s;  // Neumaier
      s = y;
    }
    return s + comp;
  }

  int64_t limb[NLIMB];
  int64_t lost;

 private:
  static int64_t floordiv(int64_t v) {  // floor(v / 2^32)
    return (v >= 0) ? (v >> 32) : -(((-v) + ((int64_t(1) << 32) - 1)) >> 32);
  }
};

}  // namespace unsat

#endif  // LIGGGHTS_UNSAT_EXACT_SUM_H
