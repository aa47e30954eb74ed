// Guessing the length unit of a file that has none (BVH, OBJ) from the size of the figure in it.
//
// Rule: of the candidate units (metres, decimetres, CMU units, inches, centimetres, millimetres),
// take the one that makes the figure closest to 1.5 m on a log scale (the joint height of an
// adult: the head's end site is below the crown, the toe joints above the floor; the CMU
// subjects measure 1.37-1.53 m). So a height in file units below 4.74 is read as metres (any
// plausible figure in metres, child or giant, is kept as it is: our own exports re-import
// unchanged), 4.74-20.0 as decimetres, 20.0-39.6 as CMU units (0.056444 m, the CMU
// MotionBuilder and 3ds Max BVH releases), 39.6-94.1 as inches, 94.1-474 as centimetres and
// above as millimetres.
#pragma once
#include <string>

namespace rigless {

struct LengthUnit {
  const char* name;        // "metres", "CMU units", ...
  float metres_per_unit;
};

// height: figure height in file units (> 0 and finite; otherwise metres is returned).
LengthUnit guess_length_unit(float height);

// "CMU units (0.056444 m/unit)"
std::string describe(const LengthUnit& unit);

// The printable form of a number with `digits` significant digits ("31.2").
std::string format_number(double value, int digits = 3);

}  // namespace rigless
