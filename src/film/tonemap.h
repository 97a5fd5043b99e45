// Per-colour tone curves behind tonemap_to_rgba8() (film.h), exposed for tests. Each
// maps non-negative linear Rec. 709 scene values to display-linear values in [0, 1].
#pragma once

#include "glint/film.h"
#include "glint/math.h"

namespace glint {

// Khronos PBR Neutral (KhronosGroup/ToneMapping, PBR_Neutral/README.md, "PBR Neutral
// Specification").
vec3 tonemap_neutral(const vec3& c);
// Stephen Hill's fit of ACES RRT + ODT for sRGB (BakingLab, ACES.hlsl, 2016): input
// matrix, rational curve fit, output matrix, clamp.
vec3 tonemap_aces(const vec3& c);
// AgX base look: Benjamin Wrensch, "Minimal AgX Implementation" (iolite engine blog,
// 2023), a polynomial fit of Troy Sobotka's AgX sigmoid; display output decoded with
// gamma 2.2 as that write-up does.
vec3 tonemap_agx(const vec3& c);
// Clamp to [0, 1].
vec3 tonemap_clamp(const vec3& c);

vec3 apply_tone_mapper(ToneMapper mapper, const vec3& c);

}  // namespace glint
