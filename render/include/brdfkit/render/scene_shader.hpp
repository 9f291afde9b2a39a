// The scene's shaders, generated after analysing the scene: only the light types present, shadow
// code only for lights that cast shadows, environment code only with an environment, and only the
// materials objects use (each with only the terms it uses). The "full" shader is what a generic
// renderer ships instead: 4 point and 4 directional light slots with uniform counts, shadow code
// for every slot, the environment always compiled in, and every material of the scene.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "brdfkit/render/scene.hpp"

namespace brdfkit::render {

inline constexpr int kFullPointSlots = 4;
inline constexpr int kFullDirectionalSlots = 4;

struct SceneShaderOptions {
  bool full = false;
  /// Per scene material key: the material to emit instead (the result of pruning).
  std::map<std::string, Material> overrides;
};

struct SceneShader {
  std::string vertex, fragment;                ///< GLSL 330 core
  std::string shadow_vertex, shadow_fragment;  ///< the light-space depth pass
  bool full = false;
  std::vector<std::string> materials;  ///< material keys, in the order of bk_material
  std::vector<Material> emitted;       ///< what was emitted for each
  std::vector<int> light_slot;         ///< per scene light: its index among lights of its type
  std::vector<int> shadow_slot;        ///< per scene light: its shadow map, or -1
  int shadow_maps = 0;
  bool environment = false;
  std::vector<std::string> skipped;  ///< what the analysis left out, in words
};

/// Throws std::invalid_argument when the full shader's slots cannot hold the scene's lights.
SceneShader generate_scene_shader(const Scene& s, const SceneShaderOptions& o = {});

}  // namespace brdfkit::render
