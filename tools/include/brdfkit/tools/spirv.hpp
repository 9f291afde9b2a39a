// Shader cost as SPIR-V instruction counts: the fragment shader compiled by glslangValidator
// (OpenGL SPIR-V, -G), and again after spirv-opt -O when spirv-tools is installed.
#pragma once

#include <string>

namespace brdfkit::tools {

struct SpirvCount {
  long instructions = -1;           ///< all instructions of the module (-1: not compiled)
  long function_instructions = -1;  ///< between OpFunction and OpFunctionEnd
  long optimized = -1;              ///< function instructions after spirv-opt -O (-1: no spirv-opt)
  std::string log;                  ///< the tools' output when something failed
};

SpirvCount count_spirv(const std::string& fragment_source);

}  // namespace brdfkit::tools
