#pragma once
// Objects in the scene: flat rectangles at a height above the ground (a black square target on
// a car's roof, the roof itself, markings, a lifeboat's deck), fixed or moving on a trajectory
// (world/trajectory.h: a boat rides the scene's waves).
// Drawn by their own pass, tessellated and projected through the camera model on the CPU; what
// each one looks like in the image is truth for the simulation's metrics, never for vision.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/signals.h"
#include "world/sea_surface.h"
#include "world/trajectory.h"

namespace heli::scenes {

using world::ObjectPose;
using world::TrajectoryParams;

/// A flat rectangle, its length along its heading, at a height above the ground.
struct FlatObjectParams {
  std::string name{"target"};
  double length_m{1.0};
  double width_m{1.0};
  double height_m{0.0};   ///< of its surface above the ground (a car's roof: ~1.5 m)
  double albedo{0.04};    ///< a matt black square
  TrajectoryParams trajectory;

  template <class V>
  void Visit(V& v) {
    v("name", name); v("length_m", length_m); v("width_m", width_m); v("height_m", height_m);
    v("albedo", albedo); v("trajectory", trajectory);
  }
  std::vector<std::string> Validate() const;
};

/// A box standing on the ground (a car's body, a building, a mast's base): its length along its
/// heading; faces lit by the sun, drawn where they face the camera.
struct BoxObjectParams {
  std::string name{"box"};
  double length_m{4.3};
  double width_m{1.8};
  double height_m{1.4};
  double albedo{0.5};
  TrajectoryParams trajectory;

  template <class V>
  void Visit(V& v) {
    v("name", name); v("length_m", length_m); v("width_m", width_m); v("height_m", height_m);
    v("albedo", albedo); v("trajectory", trajectory);
  }
  std::vector<std::string> Validate() const;
};

/// A box's eight corners at t_s on `sea`: the four of its base (front left, front right, rear
/// right, rear left) and then the four of its top in the same order.
std::vector<Eigen::Vector3d> BoxCornersAt(const BoxObjectParams& box, const world::SeaSurface& sea, double t_s);

/// The object's pose at t_s on `sea`: its centre (down negative above the ground), heading, roll
/// and pitch (a boat's: rotated about its waterplane's centre, the object `height_m` above it).
ObjectPose PoseAt(const FlatObjectParams& object, const world::SeaSurface& sea, double t_s);

/// The rectangle's corners in NED at t_s (front left, front right, rear right, rear left).
std::vector<Eigen::Vector3d> CornersAt(const FlatObjectParams& object, const world::SeaSurface& sea, double t_s);

/// What the camera sees of an object: its corners' pixels and whether all are in the field.
struct VisibleObject {
  std::string name;
  std::vector<Eigen::Vector2d> corners_px;  ///< as CornersAt, through the lens; empty when behind the camera
  Eigen::Vector2d centre_px{0, 0};
  bool fully_in_view{false};
  bool partly_in_view{false};
};

/// The truth of every object's image at t_s seen from `pose` through `k`.
std::vector<VisibleObject> VisibleObjects(const std::vector<FlatObjectParams>& objects, const world::SeaSurface& sea,
                                          const FieldIntrinsics& k, const CameraPose& pose, double t_s);

/// The same for boxes: corners_px is the convex hull of the eight corners' pixels.
std::vector<VisibleObject> VisibleBoxes(const std::vector<BoxObjectParams>& boxes, const world::SeaSurface& sea,
                                        const FieldIntrinsics& k, const CameraPose& pose, double t_s);

}  // namespace heli::scenes
