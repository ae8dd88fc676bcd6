#pragma once
// Steady segments of a filmed bench test (`fgc find-segments`): the frame
// ranges where the foot tag stands still relative to the body tags, assigned
// in order to the cases of an experiment as (unloaded, loaded) pairs. This
// fills the `video:` blocks a user would otherwise type in by hand.
//
// A frame is "still" when the foot tag's centre (minus the first body tag's
// centre, which removes camera shake) moved less than still_px since the
// previous frame in which the foot was seen; a segment is a maximal run of
// still frames of at least min_frames, shortened by trim_frames at both ends
// (settling, the hand leaving the picture). Frames without the foot tag end a
// segment.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fgc/calib/experiment.h"
#include "fgc/util/status.h"
#include "fgc/vision/apriltag_tracker.h"

namespace fgc::calib {

struct SegmentOptions {
  int foot_tag_id = -1;           // required
  std::vector<int> body_tag_ids;  // optional: the first one is the pixel reference
  double still_px = 0.3;          // max frame-to-frame motion of a still foot [px]
  int min_frames = 3;             // shortest segment kept (after trimming) [frames]
  int trim_frames = 1;            // dropped at both ends of every still run [frames]
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct Segment {
  FrameRange frames;
  Eigen::Vector2d mean_px = Eigen::Vector2d::Zero();  // foot centre (minus body reference)
  double max_step_px = 0;                             // largest frame-to-frame motion inside
};

struct SegmentSummary {
  std::vector<Segment> segments;
  int frames = 0;            // frames in the tracks
  int frames_with_foot = 0;  // ... in which the foot tag (and the reference) was seen
  std::string BriefReport() const;
};

util::Expected<SegmentSummary> FindSteadySegments(const std::vector<vision::TagObservation>& tracks,
                                                  const SegmentOptions& options);

// Sets every bench case's video block (in file order) from consecutive
// segment pairs: case i gets segments 2i (unloaded) and 2i+1 (loaded). The
// number of segments must be exactly twice the number of bench cases; the
// error otherwise lists the segments found, so the film (or still_px,
// min_frames) can be checked.
util::Status AssignSegments(const SegmentSummary& summary, const std::string& tracks_path,
                            Experiment* experiment);

// The segments as CSV (`fgc find-segments --segments-csv`): header "segment,role,case,
// first_frame,last_frame,frames,mean_x_px,mean_y_px,max_step_px", one row per segment; role
// unloaded/loaded alternating, case = the name of bench case i/2 of `experiment` ("-" past
// the last), whether or not the count matches (the table shows why it does not).
std::string SegmentsCsv(const SegmentSummary& summary, const Experiment& experiment);

}  // namespace fgc::calib
