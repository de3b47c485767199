// Keyframe poses made in the bake, from the reduced mesh, as a model's manifest describes them
// in its "animation" section:
//   "deformers": applied in order to every vertex, each to the result of the ones before (so a
//     part comes before what carries it: the jaw before the head turn, the tail tip before the
//     tail). Each is a rotation about an axis through a pivot, or a scale about a centre, with
//     a weight per vertex: the product of its weight factors, each smoothstep(from, to, d) of a
//     signed distance d at the vertex's rest position, to a plane (point, normal), from a point,
//     or to the nearest of the named sculpt parts (each part's own shape, before blending).
//   "keys": a time (seconds, increasing) and a pose, an amount per deformer: degrees for a
//     rotation, the fraction of the full scale for a scale; a deformer a pose leaves out is at
//     0. The last key repeats the first, so the loop has no seam.
// A key moves a vertex with weights w through each deformer's map at amount * w,
// q -> c + L (q - c), L a rotation or a diagonal scale; with M the product of the L, the
// vertex's normal goes through M's inverse transpose and its tangent through M, both
// renormalised (tangent and normal stay orthogonal; handedness stays the base vertex's). The
// weights vary smoothly, so neighbouring vertices get neighbouring maps: the surface stretches
// where regions meet, it does not tear.
#pragma once
#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "mesh_format.hpp"
#include "sculpt.hpp"

namespace ew::bake {

struct WeightFactor {
  enum class Kind { Plane, Point, Parts };
  Kind kind = Kind::Plane;
  glm::dvec3 point{0.0}, normal{0.0, 1.0, 0.0};  // plane: a point on it and its unit normal; point: the point
  std::vector<Part> parts;                       // parts: every sculpt part of the named ones
  double from = 0.0, to = 1.0;                   // the weight is 0 at from, 1 at to (either way round)
};

struct Deformer {
  enum class Kind { Rotate, Scale };
  std::string name;
  Kind kind = Kind::Rotate;
  glm::dvec3 pivot{0.0};           // the rotation's pivot or the scale's centre
  glm::dvec3 axis{0.0, 1.0, 0.0};  // rotation: unit axis, positive degrees counter-clockwise seen from its tip
  glm::dvec3 scale{1.0};           // scale: the factors at amount 1
  std::vector<WeightFactor> weight;
};

struct AnimationKey {
  float time = 0.0f;
  std::vector<double> amounts;  // one per deformer
};

struct Animation {
  std::vector<Deformer> deformers;
  std::vector<AnimationKey> keys;
};

// `where` names the section in errors (e.g. "assets/models/raptor.json.animation"); they are
// std::runtime_error "WHERE.FIELD: what is wrong". `sculpt` is the model's recipe, needed only
// by factors that name parts (null for a scanned model).
Animation parseAnimation(const nlohmann::json& section, const std::string& where, const Sculpt* sculpt);

// 0..1 at the rest position p.
double deformerWeight(const Deformer& d, glm::dvec3 p);

// One keyframe per key, one KeyVertex per vertex of `mesh`. Throws "WHERE.keys[N]: ..." where a
// pose would turn the surface inside out (a weight ramping too steeply against its motion).
std::vector<Keyframe> poseKeyframes(const Animation& animation, const MeshData& mesh, const std::string& where);

}  // namespace ew::bake
