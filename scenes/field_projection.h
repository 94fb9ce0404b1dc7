#pragma once
// The renderer's matrices, built from the field's intrinsics (never from a field of view) so
// that a rendered point lands exactly where FieldIntrinsics::Project puts it.
#include <Eigen/Core>

#include "core/camera_model.h"
#include "core/signals.h"

namespace heli::scenes {

/// GL clip coordinates of points in camera axes (x right, y down, z along the optical axis),
/// through the pinhole part of the intrinsics (the lens's distortion is not a matrix: the
/// ground pass traces each pixel's ray, the light pass uses a view grid).
/// Pixel (u, v) of Project lands at window (u + 0.5, v + 0.5), the centre of window pixel
/// (u, v), and window row v is glReadPixels row v, so the read-back image is top row first
/// with no flip. That makes GL's y point down the image: front faces wind clockwise.
Eigen::Matrix4d ClipFromCamera(const FieldIntrinsics& k, double near_m, double far_m);

/// Rigid transform from a local frame (NED axes, origin at origin_ned) to camera axes.
/// Vertices are given relative to a nearby origin so that float precision on the GPU does not
/// depend on how far the camera is from the scenario's reference point.
Eigen::Matrix4d CameraFromLocal(const CameraPose& pose, const Eigen::Vector3d& origin_ned);

}  // namespace heli::scenes
