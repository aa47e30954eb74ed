#include "feet.h"

#include <algorithm>
#include <cctype>

#include "../core/fk.h"

namespace rigless {
namespace {

// Lower case, without a namespace prefix ("mixamorig:LeftFoot" -> "leftfoot").
std::string plain(const std::string& name) {
  std::string s = name.substr(name.rfind(':') == std::string::npos ? 0 : name.rfind(':') + 1);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
bool has(const std::string& s, const char* word) { return s.find(word) != std::string::npos; }
bool has_any(const std::string& s, std::initializer_list<const char*> words) {
  for (const char* w : words)
    if (has(s, w)) return true;
  return false;
}
// glTF sample rigs (CesiumMan, RiggedFigure): leg_joint_L_1 .. _5, the ankle is _3.
bool sample_leg_joint(const std::string& s, char index) {
  return s.size() == 13 && s.rfind("leg_joint_", 0) == 0 && (s[10] == 'l' || s[10] == 'r') && s[11] == '_' &&
         s[12] == index;
}

bool ankle_name(const std::string& s) {
  if (sample_leg_joint(s, '3')) return true;
  return has_any(s, {"foot", "ankle"}) && !has_any(s, {"toe", "heel", "ball", "end", "ik", "pole", "target", "ctrl"});
}
// Quadruped front feet are named as hands; accepted only near the floor.
bool front_foot_name(const std::string& s) {
  return has(s, "hand") && !has_any(s, {"finger", "thumb", "index", "middle", "ring", "pinky", "end", "ik"});
}

Leg make_leg(const Skeleton& sk, const std::vector<Mat4>& rest_model, int ankle, int heel, int ball, int toe) {
  Leg leg;
  leg.ankle = ankle;
  leg.knee = sk.parents[ankle];
  leg.upper = leg.knee >= 0 ? sk.parents[leg.knee] : -1;
  auto pos = [&](int j) { return Vec3(rest_model[j].block<3, 1>(0, 3)); };
  if (leg.upper >= 0) leg.length = (pos(leg.knee) - pos(leg.upper)).norm() + (pos(ankle) - pos(leg.knee)).norm();
  if (heel >= 0) {
    leg.points.push_back({sk.names[heel], FootRole::heel, heel, Vec3::Zero(), false});
  } else {
    // Under the ankle at the height of the lowest other foot joint in the rest pose (the ankle
    // itself when it has none): refined from the first contacts by the pipeline.
    float floor_y = pos(ankle).y();
    for (int j : {ball, toe})
      if (j >= 0) floor_y = std::min(floor_y, pos(j).y());
    const Vec3 heel_model(pos(ankle).x(), floor_y, pos(ankle).z());
    const Mat4 inv = rest_model[ankle].inverse();
    const Vec3 offset = (inv * heel_model.homogeneous()).head<3>();
    leg.points.push_back({sk.names[ankle] + " heel (derived)", FootRole::heel, ankle, offset, true});
  }
  if (ball >= 0) leg.points.push_back({sk.names[ball], FootRole::ball, ball, Vec3::Zero(), false});
  if (toe >= 0) leg.points.push_back({sk.names[toe], FootRole::toe, toe, Vec3::Zero(), false});
  return leg;
}

// 'l', 'r' or 0 from a lower-case name: Foot.L, foot_l, LeftFoot, l_foot.
char side_of(const std::string& s) {
  if (has(s, "left")) return 'l';
  if (has(s, "right")) return 'r';
  const size_t n = s.size();
  if (n >= 2 && (s[n - 2] == '.' || s[n - 2] == '_' || s[n - 2] == ' ') && (s[n - 1] == 'l' || s[n - 1] == 'r'))
    return s[n - 1];
  if (n >= 2 && (s[1] == '.' || s[1] == '_') && (s[0] == 'l' || s[0] == 'r')) return s[0];
  return 0;
}

// The lower leg of a detached foot: a same-side joint named as a lower leg that has a parent.
int detached_knee(const Skeleton& sk, const std::string& foot) {
  const char side = side_of(foot);
  if (!side) return -1;
  for (int j = 0; j < sk.joint_count(); ++j) {
    const std::string s = plain(sk.names[j]);
    if (side_of(s) != side || sk.parents[j] < 0) continue;
    if (has_any(s, {"lowerleg", "lower_leg", "shin", "calf", "knee"})) return j;
  }
  return -1;
}

int lowest_common_ancestor(const Skeleton& sk, int a, int b) {
  while (a != b) {
    if (a < 0 || b < 0) return -1;
    if (a > b) a = sk.parents[a];
    else b = sk.parents[b];
  }
  return a;
}

}  // namespace

Status map_feet(const Skeleton& sk, const std::vector<FootSpec>& given, FootMap& out) {
  out = FootMap{};
  std::vector<Mat4> rest_model;
  local_to_model(sk, sk.rest_local, rest_model);
  if (!given.empty()) {
    for (const FootSpec& f : given) {
      auto find = [&](const std::string& n, const char* role, int& j) -> Status {
        j = n.empty() ? -1 : sk.find(n);
        if (!n.empty() && j < 0) return Status::error(std::string("feet: no joint named '") + n + "' (" + role + ")");
        return Status::success();
      };
      int a, h, b, t;
      Status s = find(f.ankle, "ankle", a);
      if (s) s = find(f.heel, "heel", h);
      if (s) s = find(f.ball, "ball", b);
      if (s) s = find(f.toe, "toe", t);
      if (!s) return s;
      if (a < 0) return Status::error("feet: every foot needs an ankle joint");
      out.legs.push_back(make_leg(sk, rest_model, a, h, b, t));
    }
  } else {
    float lo = 1e30f, hi = -1e30f;
    for (const Mat4& m : rest_model) lo = std::min(lo, m(1, 3)), hi = std::max(hi, m(1, 3));
    for (int j = 0; j < sk.joint_count(); ++j) {
      const std::string s = plain(sk.names[j]);
      const bool low = rest_model[j](1, 3) < lo + 0.2f * (hi - lo);
      if (!(ankle_name(s) || (front_foot_name(s) && low))) continue;
      const int p = sk.parents[j];
      if (p >= 0 && (ankle_name(plain(sk.names[p])) || front_foot_name(plain(sk.names[p]))))
        continue;  // Foot02 under Foot01
      if (p < 0 || sk.parents[p] < 0) continue;  // no knee and upper leg above it
      int heel = -1, ball = -1, toe = -1;
      const std::vector<int> kids = sk.children(j);
      std::vector<int> rest;
      for (int c : kids) {
        const std::string cs = plain(sk.names[c]);
        if (has(cs, "heel")) heel = c;
        else rest.push_back(c);
      }
      for (int c : rest) {
        const std::string cs = plain(sk.names[c]);
        if (has_any(cs, {"toe", "ball", "foot", "end"}) || sample_leg_joint(cs, '4') || sample_leg_joint(cs, '5') ||
            rest.size() == 1) {
          ball = c;
          break;
        }
      }
      if (ball >= 0) {
        const std::vector<int> ball_kids = sk.children(ball);
        if (ball_kids.empty()) std::swap(ball, toe);  // a leaf under the ankle is the toe tip
        else toe = ball_kids.front();
      }
      out.legs.push_back(make_leg(sk, rest_model, j, heel, ball, toe));
    }
    // A "knee" that carries another foot too is no knee: such feet are detached controllers.
    std::vector<bool> shared(out.legs.size(), false);
    for (size_t i = 0; i < out.legs.size(); ++i)
      for (size_t o = 0; o < out.legs.size(); ++o) {
        const Leg &a = out.legs[i], &b = out.legs[o];
        if (o != i && (a.knee == b.knee || a.knee == b.upper || a.upper == b.knee)) shared[i] = true;
      }
    for (size_t i = 0; i < out.legs.size(); ++i) {
      Leg& l = out.legs[i];
      if (!shared[i]) continue;
      const int knee = detached_knee(sk, plain(sk.names[l.ankle]));
      if (knee < 0) continue;
      auto pos = [&](int j) { return Vec3(rest_model[j].block<3, 1>(0, 3)); };
      l.knee = knee;
      l.upper = sk.parents[knee];
      l.length = (pos(l.knee) - pos(l.upper)).norm() + (pos(l.ankle) - pos(l.knee)).norm();
      l.detached = true;
      l.shin_end_local = (rest_model[knee].inverse() * pos(l.ankle).homogeneous()).head<3>();
    }
  }
  if (out.legs.size() < 2)
    return Status::error("feet: found " + std::to_string(out.legs.size()) +
                         " foot (need 2 or more; name them with LeftFoot/RightFoot-style names or give them)");
  int hip = out.legs[0].upper;
  for (const Leg& l : out.legs) hip = lowest_common_ancestor(sk, hip, l.upper < 0 ? l.ankle : l.upper);
  for (const Leg& l : out.legs)
    if (hip < 0 || l.upper < 0 || l.upper <= hip || l.length <= 0.0f)
      return Status::error("feet: the leg of '" + sk.names[l.ankle] + "' has no upper leg and knee below the hips");
  out.hip = hip;
  for (const Leg& l : out.legs) {
    std::string d = "foot '" + sk.names[l.ankle] + "': ";
    for (const FootPoint& p : l.points) d += (p.derived ? "[" + p.name + "] " : p.name + " ");
    out.notes.push_back(d + "(leg " + std::to_string(l.length) + " m)");
    if (l.detached)
      out.notes.push_back("foot '" + sk.names[l.ankle] + "' is a controller of its own: leg " + sk.names[l.upper] +
                          " > " + sk.names[l.knee] + " follows it");
    if (l.points.front().derived)
      out.notes.push_back("foot '" + sk.names[l.ankle] + "' has no heel joint: heel point derived under the ankle");
  }
  return Status::success();
}

}  // namespace rigless
