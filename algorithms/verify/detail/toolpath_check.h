#pragma once
// The phases of check_toolpath (toolpath_check.h), public so that each can be run and
// tested alone. Like the check itself it uses only the kernel and the toolpath value
// types: nothing of the planner. A library user calls check_toolpath; this interface
// follows the implementation and may change with it.
#include <cstddef>
#include <memory>
#include <vector>

#include <regionmill/verify/toolpath_check.h>

namespace regionmill::detail {

/// A tool position along the moves: where the check places the tool solid.
struct ToolPosition {
  Vec3 tip, axis;
  bool flat = false;
  double radius = 0;
  int pass = -1, point = -1;  ///< the move's first CL point
  double fraction = 0;        ///< how far along the move, 0..1
  /// Ball: the centre moves from tip + radius * axis to c1 (the capsule of one move
  /// piece); the holder rises from the first centre.
  Vec3 c1 = Vec3::Zero();
};

struct ToolpathCheck;  // toolpath_check.cpp
struct ToolpathCheckDeleter {
  void operator()(ToolpathCheck* c) const;
};

/// check_toolpath phase by phase, in this order (each needs the ones before it):
/// check_inputs, build_tool_moves, choose_sample_spacing, sample_scallop,
/// build_gouge_mesh, measure_gouge, decide_failures. What each finds is in result().
/// The model, toolpath and options are referenced and must outlive the phases.
class ToolpathCheckPhases {
 public:
  ToolpathCheckPhases(const Model& model, const ToolpathDescription& tp,
                      const ToolpathCheckOptions& o);

  /// Options, passes and faces validated, the limits derived into result(), the work
  /// bounded. @throws ArgumentError, LimitError as check_toolpath
  void check_inputs();
  /// The tool positions along every move (moves split so that no point of the tool
  /// between two positions is further than result().move_error from both), and the
  /// swept pieces between them.
  const std::vector<ToolPosition>& build_tool_moves();
  /// The spacing of the scallop samples: the step-over of the smallest tool on a plane
  /// over samples_per_stepover, coarsened to the sample budget.
  double choose_sample_spacing();
  /// Scallop at every sample (result(): sample counts and areas; the scallop statistics
  /// follow in decide_failures, once the failing samples are decided).
  void sample_scallop();
  /// What sample_scallop found: the largest scallop within h (-1: none), the count of
  /// samples within h and of the failing ones (uncovered or over h, to be decided).
  struct Sampled {
    double max_within = -1;
    std::size_t within = 0, failing = 0;
  };
  Sampled sampled() const;
  /// The check's own mesh of the surfaces the gouge depth is measured against; its
  /// triangle count.
  std::size_t build_gouge_mesh();
  /// The deepest the mesh enters each tool solid (the largest distance from a mesh point
  /// inside the solid to its boundary), per pass and in all (result()).
  void measure_gouge();
  /// The samples no tool can reach decided, then the failures tallied (result().passed).
  void decide_failures();

  const ToolpathCheckResult& result() const;

 private:
  std::unique_ptr<ToolpathCheck, ToolpathCheckDeleter> c_;
};

}  // namespace regionmill::detail
