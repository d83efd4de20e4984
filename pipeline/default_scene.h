// The built-in scene, made in code: what `shadowlab render` draws without a file.
//
// Contents (world units are metres, +Y up):
//   "ground"      20 x 20 quad at y = 0, normal +Y, 2 triangles
//   "box_tall"    closed box 1.5 x 3 x 1.5 standing on the ground, 12 triangles
//   "box_cube"    closed 1 m cube on the ground, 12 triangles
//   "box_float"   closed box floating 2.5 m above the ground, 12 triangles
//   "sphere"      closed UV sphere, radius 1, 24 segments x 16 rings, 720 triangles
//   "open_box"    box without its top face (open, double-sided material), 10 triangles
// plus a camera ("default") looking at it from above and in front, a point
// light and a directional light. Every triangle is counter-clockwise seen from
// outside; closed meshes share vertex positions exactly along their edges.
#pragma once

#include "pipeline/scene.h"

namespace sl {

Scene makeDefaultScene();

}  // namespace sl
