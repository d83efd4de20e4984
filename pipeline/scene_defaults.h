// Filling in what a scene file leaves out: a view and some light.
//
// Most test scenes carry neither a camera nor a KHR_lights_punctual light.
// The defaults depend only on the scene bounds, so renders of the same file
// are framed and lit the same way every time.
#pragma once

#include "pipeline/scene.h"

namespace sl {

/// Vertical field of view of the default camera, degrees.
inline constexpr float kDefaultFovYDegrees = 45.0f;
/// Direction the default sun's light travels (before normalisation): from
/// above, slanted so that vertical walls are neither fully lit nor grazed.
inline constexpr glm::vec3 kDefaultSunDirection{-0.4f, -1.0f, -0.3f};

/// If the scene has no camera: adds one, source "default", looking at the
/// centre of the bounds from up, right and in front (+Z is the front of a
/// glTF asset, §3.4), far enough that the bounding sphere fills the 45 degree
/// vertical field of view, with near and far planes bracketing the sphere.
/// If it has no light: adds a directional "sun" and a point light above the
/// scene. Each addition is noted in scene.log. Bounds must be up to date.
void addDefaultViewAndLights(Scene& scene);

}  // namespace sl
