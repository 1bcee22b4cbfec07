#pragma once
// Files of the `trajectory` kind: an SVG of q(t), qdot(t), tau(t) with the bounds (the original motion
// and, when a scaling k is known, the scaled one side by side) and a CSV of the samples.
#include <optional>
#include <string>

#include "robosolve/problems/trajectory/evaluate.hpp"
#include "robosolve/problems/trajectory/scaling.hpp"

namespace robosolve::trajectory {

/// `prismatic`: per joint, whether it is a P joint (its q in m, tau in N; an R joint's in rad, N m); `motion`
/// names the drawn motion in the panel titles ("given motion", "minimum-time motion").
std::string plotSvg(const MotionEvaluator& ev, const std::optional<Bounds>& bounds, std::optional<double> k,
                    const std::string& title, const std::vector<bool>& prismatic, const std::string& motion = "given motion");

/// t, q_i, qdot_i, qddot_i, tau_i per row (200 samples per segment, one-sided at the ends); with k also
/// the scaled motion's t', qdot, qddot and tau columns.
std::string samplesCsv(const MotionEvaluator& ev, std::optional<double> k);

}  // namespace robosolve::trajectory
