#pragma once
// The tables behind the figures of `analyze bedforms`, in the paper's scales (t*, lengths in
// d_p, q*, E*), into RUN/analysis/ (docs/analysis.md lists them): space-time diagram,
// moving-frame profiles and displacement, moving-frame fields, load profiles, trajectories,
// Shields diagram and entrainment functions.
#include <filesystem>
#include <vector>

#include "analysis/bed_surface.hpp"
#include "analysis/bedform_analysis.hpp"
#include "analysis/bedforms.hpp"
#include "analysis/loads.hpp"
#include "analysis/moving_frame.hpp"

namespace sandflow::analysis {

/// `trajectories`: rows (set, id, t*, x / d_p unwrapped, y / d_p, u_p).
void write_figure_tables(const std::filesystem::path& out, const BedformSummary& s,
                         const BedSurfaceSeries& bed, const BedformGeometry& geo,
                         const FrameFields& fields, const LoadProfiles& lp,
                         const std::vector<std::vector<double>>& trajectories);

}  // namespace sandflow::analysis
