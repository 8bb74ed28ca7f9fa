#pragma once
// A bracketed scalar root finder (bisection): slow but certain, for set-up quantities such as a
// grain's terminal velocity, never inside a per-grain loop.
#include <functional>

#include "core/types.hpp"

namespace sandflow::coupling {

/// The root of f in [a, b], where f(a) and f(b) differ in sign (RunError otherwise), located to
/// |b - a| <= tol (or to adjacent doubles).
real bracketed_root(const std::function<real(real)>& f, real a, real b, real tol);

}  // namespace sandflow::coupling
