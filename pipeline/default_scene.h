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
//
// Two more built-in scenes, for the shadow volumes (`builtin:NAME` on the
// command line):
//   "open-meshes"     open and non-manifold casters under a sun: a
//                     single-sided quad facing away from the light, a fan of
//                     three fins sharing one edge, an open box (no top,
//                     double-sided), over a 80 x 80 ground. Silhouette
//                     volumes are wrong here; the general method is not.
//   "nested-volumes"  a sun almost overhead and boxes whose volumes nest
//                     (a pillar under a slab), overlap (two offset slabs),
//                     and hold the camera: its default eye stands under two
//                     stacked canopies, inside both of their volumes.
//
// And one for the reflections:
//   "mirrors"         the default scene with a mirror tile on the floor in
//                     front of the objects and a mirror wall behind them
//                     (glTF mirror material: metallic 1, roughness 0), which
//                     see each other, and a box standing through the wall's
//                     plane ("box_through_wall").
//   "mirror-room"     a closed room (x, z in [-5, 5], y in [0, 4]) of six
//                     coloured walls facing inwards, a mirror tile on its
//                     floor, a pillar standing in it, a lamp under the
//                     ceiling: where a parallax-corrected cube map with the
//                     room as its box is right but for the pillar.
//
// And one for the benchmarks (issue 8, tools/peer):
//   "boxes"           a field of 144 x 145 closed boxes (8 welded corners,
//                     12 triangles each) of varied sizes, each turned a
//                     little about +Y, on a closed ground slab: 250,572
//                     triangles, one mesh per row of boxes; a sun at an
//                     angle and a camera looking over the field. The sizes
//                     and turns come from a fixed integer hash: the same
//                     scene on every platform.
//   "boxes:N"         the same field with about N triangles (a near-square
//                     grid of boxes, N in [24, 16,000,000]), the camera moved
//                     back as the field grows: for sweeps of cost against
//                     triangle count (tools/scaling_study.sh).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/scene.h"

namespace sl {

Scene makeDefaultScene();
Scene makeOpenMeshScene();
Scene makeNestedVolumesScene();
Scene makeMirrorScene();
Scene makeMirrorRoomScene();
Scene makeBoxFieldScene();
Scene makeBoxFieldScene(int columns, int rows);
inline constexpr int64_t kMinBoxFieldTriangles = 24, kMaxBoxFieldTriangles = 16'000'000;

// "default", "open-meshes", "nested-volumes", "mirrors", "mirror-room", "boxes".
std::vector<std::string> builtinSceneNames();
// The built-in scene of that name (or "boxes:N"); nullopt for an unknown name.
std::optional<Scene> makeBuiltinScene(std::string_view name);

}  // namespace sl
