#pragma once
/// \file families.hpp
/// The object set: the household families (boxes, cans, bottles, bowls, mugs, bananas, hammers, L-shapes, tori,
/// wedges, balls, sprays, screwdrivers), each drawing its sizes from a generator, and the list of objects with
/// their split, file format and gripper class (docs/objects.md).

#include "make_objects/mesh_primitives.hpp"

#include <functional>
#include <string>
#include <vector>

namespace make_objects {

/// The gripper class an object is meant to have: a top-down grasp in 15-70 mm, or too wide everywhere.
enum class Fit { fits, too_wide };

/// Everything an object's YAML needs besides its name, plus the mesh itself.
struct Built {
  Mesh mesh;
  double mass = 0.1;            ///< kg
  double friction = 0.6;        ///< Coulomb coefficient
  double rolling_friction = 0;  ///< Bullet rolling friction
  double spinning_friction = 0;
  double restitution = 0.05;
  Vector3d color{0.5, 0.5, 0.5};
  bool concave = false;     ///< convex_decomposition if true (and no parts), convex_hull otherwise
  std::vector<Mesh> parts;  ///< convex collision parts (collision: convex_parts) when not empty
};

/// One object of the set: where it goes, how it is written and what it is meant to be.
struct Spec {
  std::string family;
  std::string split;   ///< "train", "test" or "val"
  std::string format;  ///< assimp export id: obj, stl, ply
  Fit fit;
  std::function<Built(Rng&)> build;
};

/// A mug drawn from `rng`: a lathed cup with a swept handle (two shells), its collision parts the base, the wall
/// in sectors and the handle in runs. Not yet moved to the bottom centre.
Built make_mug(Rng& rng);

/// The object set in the order its objects are drawn (object i from seed_seq{seed_low32, seed_high32, i}), so
/// appending keeps every earlier object's shape.
std::vector<Spec> object_set();

}  // namespace make_objects
