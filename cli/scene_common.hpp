// Scene loading and headless GL for `brdfkit render` and `brdfkit glsl --scene`.
#pragma once

#include <memory>
#include <string>

#include "brdfkit/gl/context.hpp"
#include "brdfkit/render/scene.hpp"

namespace brdfkit::cli {

/// A scene file, or a built-in scene by name. Throws core::InputError / UsageError. The files a
/// scene names must be in its folder or the data directory unless allow_paths_outside.
render::Scene load_scene_arg(const std::string& arg, bool allow_paths_outside);

/// A GL 4.5 core context; throws std::runtime_error with the reason when there is none.
std::unique_ptr<gl::GlContext> make_gl_context();

}  // namespace brdfkit::cli
