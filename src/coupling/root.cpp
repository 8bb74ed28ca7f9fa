#include "coupling/root.hpp"

#include <cmath>

#include "core/error.hpp"

namespace sandflow::coupling {

real bracketed_root(const std::function<real(real)>& f, real a, real b, real tol) {
  real fa = f(a);
  const real fb = f(b);
  if (fa == 0) return a;
  if (fb == 0) return b;
  if ((fa < 0) == (fb < 0)) throw RunError("bracketed_root: f has the same sign at both ends");
  while (std::abs(b - a) > tol) {
    const real m = 0.5 * (a + b);
    if (m == a || m == b) break;  // adjacent doubles
    const real fm = f(m);
    if (fm == 0) return m;
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace sandflow::coupling
