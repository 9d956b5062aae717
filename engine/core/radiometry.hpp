// How returned intensity falls off with distance: 1/r^2 for retroreflective targets, 1/r^4
// for diffuse ones. The LCT weights each bin by s(t)^2 or s(t)^4 to undo it.
#pragma once

namespace nlos {

enum class Falloff { Retroreflective, Diffuse };

}  // namespace nlos
