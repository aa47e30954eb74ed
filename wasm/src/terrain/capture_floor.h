// The floor the clip was captured on (§4.1, "Capture floor"): real mocap floors are neither at
// y = 0 nor level, so the clip's own floor is fitted as a plane through the contact samples of
// the foot points, and each point's clearance over it is what the adaptation keeps.
#pragma once
#include <vector>

#include "../core/clip.h"
#include "../core/skeleton.h"
#include "../core/status.h"
#include "motion.h"
#include "params.h"

namespace rigless {

// The first frame to analyse: 1 when frame 0 is an added T-pose (CMU MotionBuilder releases),
// detected as a pose jump from frame 0 to 1 far above the clip's usual per-frame change.
int first_analysed_frame(const ClipMotion& motion, int root_joint);

// y = slope_x * (x - pivot_x) + slope_z * (z - pivot_z) + offset (model space). The pivot is the
// middle of the contacts, so the floor moves with the clip: a clip placed far from the model
// origin keeps its floor under its feet (a tilt pivoted on the origin would lift it there).
struct CaptureFloor {
  float slope_x = 0.0f, slope_z = 0.0f, offset = 0.0f;
  float pivot_x = 0.0f, pivot_z = 0.0f;
  FloorLevel level = FloorLevel::file;  // where offset came from
  float lowest_contact = 0.0f;          // m: the lowest foot point's contact level over the file's floor
  float height(const Vec3& p) const { return slope_x * (p.x() - pivot_x) + slope_z * (p.z() - pivot_z) + offset; }
  Vec3 normal() const { return Vec3(-slope_x, 1.0f, -slope_z).normalized(); }
};

// tracks  #P foot point tracks (#frames positions each); frames before `first` are ignored.
// Samples slower than speed_threshold (m/s) are the candidates; a robust least-squares fit of
// one plane with a height per point (the clearance) keeps, over 4 rounds, the samples within
// `band` metres above the current fit, about the mean of the candidates (x, z). The floor's
// level there is the file's own (offset 0), the
// lowest point's contacts (its clearance 0) or `height`, as `level` says; every clearance is a
// point's contact level over it (negative where a point's contacts sit below the floor).
// Fails when a point has no slow sample.
Status fit_capture_floor(const std::vector<std::vector<Vec3>>& tracks, int first, float fps, float speed_threshold,
                         FloorLevel level, float height, CaptureFloor& out_floor, std::vector<float>& out_clearance);

}  // namespace rigless
