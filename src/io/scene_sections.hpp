#pragma once
// Internal to src/io: the scene's sections that live in files of their own.

#include "yaml_reader.hpp"

namespace ctamp::io {

/// The robot section (docs/scene-format.md#robot).
RobotSpec read_robot(const yaml::Reader& r, const YAML::Node& node);

}  // namespace ctamp::io
