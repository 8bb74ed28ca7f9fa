#pragma once
// Has the flow over the frozen bed developed, so that the grains can be released into it?
// Indicators, every fluid step: the bed shear velocity u*' = sqrt(|f_drive| H_b), from the
// driving force on the fluid column above the bed per unit bed area (the tau = -dp/dx H_b that
// `analyze bedforms` uses), and the plane rms of u', v', w' in the cell row nearest the
// reference height, 0.15 H_b above the bed top ly - H_b (the buffer-to-log layer of the paper's
// Re_tau 300-700, where developed wall turbulence has v' ~ u*: about 0.8-1.1 u* in channel DNS).
// Criterion, checked as each window of `window` seconds closes: the means of u*' and of v' over
// that window and the one before agree within `tolerance` (statistically steady: a laminarizing
// flow, the failure this guards against, loses v' faster than u*'), and the window's mean v' is
// at least `v_floor` u*' (turbulent, not a steady laminar flow). The stage's duration stays as a
// guard.
#include <string>

#include "core/types.hpp"
#include "fluid/flow_solver.hpp"
#include "core/archive.hpp"

namespace sandflow::cases {

struct FlowIndicators {
  real u_star = 0;                       // sqrt(|f_drive| H_b) [m/s]
  real u_rms = 0, v_rms = 0, w_rms = 0;  // plane rms at the reference row [m/s]
};

/// u*' = sqrt(|f_drive| h_b) of the flow's last step [m/s].
real bed_shear_velocity(const fluid::FlowSolver& flow, real h_b);
/// The cell row whose centre lies nearest y_bed + 0.15 h_b, y_bed = ly - h_b.
int reference_row(const grid::Grid& g, real h_b);
/// The indicators of the present flow (v' from the y faces on top of the row). Collective.
FlowIndicators flow_indicators(const fluid::FlowSolver& flow, real h_b, int row);

struct DevelopmentCriterion {
  real window = 0;         // [s], > 0
  real tolerance = 0.05;   // relative change of the window means of u*' and v'
  real v_floor = 0.3;      // least v' / u*'
};

class DevelopmentMonitor {
 public:
  DevelopmentMonitor() = default;
  explicit DevelopmentMonitor(DevelopmentCriterion c) : c_(c) {}
  /// A fluid step of dt that ended with the indicators `i`.
  void add(real dt, const FlowIndicators& i);
  /// The criterion holds for the last two windows.
  bool developed() const;
  /// It has held at some window so far (a stage run to its limit may fluctuate past it after).
  bool met() const { return met_ > 0; }
  int windows() const { return windows_; }
  /// Means over the last closed window (0 before the first).
  real u_star() const { return last_u_; }
  real v_ratio() const { return last_u_ > 0 ? last_v_ / last_u_ : 0.0; }
  /// Relative change of the window mean of u*', and of v', from the window before (1 before the
  /// second window).
  real change() const;
  real v_change() const;
  /// One line for the log: windows, u*', its change and v' / u*' against the criterion.
  std::string status() const;
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  DevelopmentCriterion c_;
  double acc_t_ = 0, acc_u_ = 0, acc_v_ = 0;  // the open window: time and time integrals
  double prev_u_ = 0, last_u_ = 0, prev_v_ = 0, last_v_ = 0;
  int windows_ = 0;
  int met_ = 0;  // the first window after which the criterion held (0: none yet)
};

}  // namespace sandflow::cases
