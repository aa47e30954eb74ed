// Built-in content made by the project's own code (no copied data).
#pragma once
#include <string>
#include <vector>

#include "../core/asset.h"

namespace rigless {

// "walk": the mannequin (closed, skinned, A-pose rest, CMU-style skeleton with heel, ball and
// toe joints) with a walk clip of several steps at about 1.4 m/s.
// "mannequin": the same mesh and skeleton with a one-frame rest clip.
std::vector<std::string> sample_names();
Status make_sample(const std::string& name, Asset& out);

}  // namespace rigless
