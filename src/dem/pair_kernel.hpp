#pragma once
// The grain-grain pass of the contact laws (contact.hpp) as an explicit-SIMD kernel (Highway) over
// the full neighbour list: each lane is one grain of a group, its neighbours' records loaded
// by index one slot at a time (whole and transposed, or gathered: pair_kernel.cpp), the law
// evaluated branch-free with masks and the force summed in a register. No grain receives from another lane, so there is no scatter; the pair's other
// grain evaluates the same law from its side, and because every operation of the law is odd
// under i <-> j in IEEE arithmetic (n, v, the spring and so F change sign exactly), the two
// forces are exact opposites: Newton's third law holds to the bit. Every lane performs the
// scalar law's operations in the scalar law's order (no fused multiply-add).
//
// The instruction set is chosen at run time among those compiled in: every one Highway can
// target on x86-64 (AVX-512, AVX2, SSE4, SSSE3, portable 128-bit emulation) that the build's
// own flags allow; see docs/dem.md, "Vectorised kernel".
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "dem/material.hpp"

namespace sandflow::dem {

/// What the pass reads and writes (lists in NeighbourList's sliced-ELL layout). rec: record_reals
/// per grain (grain_records.hpp: x, y, z, r, v, the mass or -1 for a fixed grain, w, 0); length: per
/// grain, padded to whole groups with zeros; group_length, group_start, nbr: the list; type:
/// material pair per slot (nullptr with one material, pair 0); k_n, k_t, friction,
/// tangential_damping, damping2 (model_damping_factor, 2 gamma for the linear laws): per
/// material pair; under Hertz-Mindlin k_n and k_t are 4/3 Y* and 8 G*, scaled in the kernel by
/// the contact radius a = sqrt(R* delta) (contact_coef). eta_n = damping2 sqrt(m_eff k_n)
/// comes from the two masses (m_eff = m_i against a fixed grain, which
/// is infinitely heavy), and a touching slot counts 1 pair against a fixed grain (listed once)
/// and 1/2 against a mobile one (listed from both sides): per slot only the neighbour, the
/// material pair and the spring are read. hist: the springs, component c of slot s at
/// hist[c * slots + s]; force: per grain, force and sum of n x F_t, component c of grain i at
/// force[c * stride + i - first] (stride: at least the grains of the groups of one call).
struct PairPass {
  const real* rec;
  const std::uint32_t* length;
  const std::uint32_t* group_length;
  const std::uint32_t* group_start;
  const std::uint32_t* nbr;
  const std::uint32_t* type;
  const real *k_n, *k_t, *friction, *tangential_damping, *damping2;
  // When every mobile grain of the list has the same mass: eta_n per material pair against a
  // mobile and against a fixed grain, as the kernel would derive it (else nullptr; always
  // under Hertz-Mindlin, whose eta_n depends on the overlap).
  const real *eta_mobile, *eta_fixed;
  // Rolling resistance per material pair (contact.hpp, rolling_torque): mu_r and eta_r, or
  // nullptr without it. With it hist holds 6 components per slot (theta_r at 3..5) and force 9
  // per grain (the rolling torque on the grain at 6..8).
  const real *rolling_friction, *rolling_damping;
  real* hist;
  std::uint8_t* row_springs;
  // Sleeping ([dem] sleep), else nullptr: per group, 1 to skip it (nothing of it written), and
  // each passed group's tally.
  const std::uint8_t* skip;
  real *group_contacts, *group_overlap;  // per row of a group (slot / lanes): 0 only if its springs are all 0
  std::size_t slots;
  real* force;
  std::size_t first;  // the grain whose sums start force
  std::size_t stride;
  std::size_t grains;
  real Lx, iLx, Lz, iLz;  // periodic lengths and their inverses (0 where not periodic)
  real dt;
  bool update;  // advance the springs by one step (and forget those of open contacts)
  ContactModel law;  // lammps_hooke_history_force, else contact_force (contact.hpp)
};

struct PairTally {
  real contacts = 0;       // pairs in contact (sum of the weights of touching slots)
  real worst_overlap = 0;  // largest overlap / (r_i + r_j)
};

/// Groups [g0, g1): each grain's force is the sum over its row, in row order, so it depends on
/// neither the thread count nor the instruction set.
PairTally pair_pass(const PairPass& a, std::size_t g0, std::size_t g1);

/// Lanes of a vector on the instruction set pair_pass runs on: the list's group width.
std::size_t pair_pass_lanes();

/// The instruction set pair_pass runs on (e.g. "AVX3_DL", "AVX3", "AVX2", "SSE4", "EMU128").
const char* pair_pass_target();

/// The instruction sets compiled in that this CPU supports, best first, and the choice of one
/// of them (by its position in that list; for tests and comparisons) or of the best (-1).
std::vector<std::string> pair_pass_targets();
void use_pair_pass_target(int index);

}  // namespace sandflow::dem
