// The knobs of one solve: the iteration cap that bounds its time, and the tolerances
// (all on rows normalized to unit length in the solver's scaled space).
#pragma once

namespace concerto::qp {

struct QpSettings {
  int max_iterations = 1000;          // working-set changes; the cap bounds the solve time
  double primal_tolerance = 1e-9;     // accepted violation of a row or bound, relative to
                                      // max(1, |its finite bounds|), in the problem's units
  double dual_tolerance = 1e-12;      // multiplier of the wrong sign still accepted as zero
  double pivot_tolerance = 1e-12;     // a working-set pivot below this (relative) is singular
  double proximal_weight = 1e-6;      // eps of the proximal iterations used when H is only
                                      // positive semidefinite, relative to max(1, max |H_jj|):
                                      // H + eps I, x pulled to the last x
  int max_proximal_iterations = 200;  // outer iterations of the proximal method
  // Stop when |x_k+1 - x_k|_inf <= this * max(1, |x|_inf). Not tighter: along the null
  // space of H the least-distance scaling amplifies rounding by 1/sqrt(eps), and the
  // iterates then alternate at about 1e-9 (seen on HS52).
  double proximal_tolerance = 1e-7;
};

}  // namespace concerto::qp
