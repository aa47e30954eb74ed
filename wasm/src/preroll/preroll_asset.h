// The pre-roll as a core Asset, for the OBJ and GLB exporters.
#pragma once
#include <string>

#include "../core/asset.h"
#include "preroll_job.h"

namespace rigless::preroll {

// One shape X (#V by 3) on the job's triangles F (#F by 3) as a mesh named `name`.
Mesh preroll_mesh(const Vertices& X, const Faces& F, const std::string& name);

// The whole sequence (frames 0..N): frame 0 as the mesh, frame f = 1..N as morph target f-1
// "frame_%04d" (deltas from frame 0), and one clip `name` at `fps` with N+1 frames whose morph
// weights are one-hot (frame f: target f-1 at 1, frame 0: all 0), so a glTF viewer plays it.
Status preroll_sequence_asset(const PrerollJob& job, PrerollMethod method, const std::string& name, float fps,
                              Asset& out);

}  // namespace rigless::preroll
