#pragma once
// The scene and URDF input paths of the fuzz targets (fuzz/, issue 8), shared
// with the regression tests (tests/io/test_fuzz_regressions.cpp). Each function
// lets the expected errors escape: SceneError, RobotModelError, GeometryError,
// std::invalid_argument.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ctamp/io/scene.hpp"
#include "ctamp/robot/robot_model.hpp"

namespace ctamp::fuzz {

/// Writes `text` to `dir/name`, creating `dir`'s parents.
inline void write_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  std::filesystem::create_directories((dir / name).parent_path());
  std::ofstream(dir / name, std::ios::binary) << text;
}

/// A fresh directory under $TMPDIR (or /tmp), created once per process and
/// removed at exit; `fill` writes the files the fuzzed input may reference.
template <class Fill>
const std::string& temp_dir(const char* tag, Fill fill) {
  static const std::string dir = [&] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/ctamp-" + tag + "-XXXXXX";
    if (!mkdtemp(tmpl.data())) std::abort();
    fill(std::filesystem::path(tmpl));
    static const std::string to_remove = tmpl;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(to_remove, ec);
    });
    return tmpl;
  }();
  return dir;
}

/// A small URDF: a base, a revolute joint, a box link, a mimic joint and a
/// mesh referenced relative to the file.
inline const char* const kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base_link">
    <collision><geometry><box size="0.4 0.3 0.2"/></geometry></collision>
  </link>
  <link name="arm_link">
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="tool_link">
    <collision><geometry><mesh filename="box.obj" scale="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="finger_link"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="finger2_link"/>
  <joint name="arm_joint" type="revolute">
    <parent link="base_link"/><child link="arm_link"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" velocity="1.0" effort="10"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="arm_link"/><child link="tool_link"/><origin xyz="0 0 0.2"/>
  </joint>
  <joint name="finger_joint" type="prismatic">
    <parent link="tool_link"/><child link="finger_link"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="5"/>
  </joint>
  <joint name="finger2_joint" type="prismatic">
    <parent link="tool_link"/><child link="finger2_link"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="5"/>
    <mimic joint="finger_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
)";

/// A unit cube as Wavefront OBJ.
inline const char* const kBoxObj = R"(v -0.5 -0.5 -0.5
v 0.5 -0.5 -0.5
v 0.5 0.5 -0.5
v -0.5 0.5 -0.5
v -0.5 -0.5 0.5
v 0.5 -0.5 0.5
v 0.5 0.5 0.5
v -0.5 0.5 0.5
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
)";

inline const char* const kTinyDomain = R"((define (domain tiny)
  (:requirements :strips :typing)
  (:types location)
  (:predicates (robot-at ?l - location))
  (:action move :parameters (?from ?to - location)
    :precondition (robot-at ?from)
    :effect (and (not (robot-at ?from)) (robot-at ?to))))
)";

/// The folder fuzzed scenes resolve against: robot.urdf, box.obj, meshes/box.obj,
/// domain.pddl, pkg/ (a package folder holding tiny/meshes/box.obj).
inline const std::string& fixture_dir() {
  return temp_dir("fuzz", [](const std::filesystem::path& d) {
    write_file(d, "robot.urdf", kTinyUrdf);
    write_file(d, "box.obj", kBoxObj);
    write_file(d, "meshes/box.obj", kBoxObj);
    write_file(d, "pkg/tiny/meshes/box.obj", kBoxObj);
    write_file(d, "domain.pddl", kTinyDomain);
  });
}

/// fuzz_scene: read a scene resolved against fixture_dir().
inline io::Scene run_scene(const std::string& yaml) {
  return io::load_scene_string(yaml, fixture_dir(), "fuzz-scene.yaml");
}

/// fuzz_urdf: load a URDF (meshes resolve against fixture_dir(), package://
/// against its pkg/) and use what a model promises: limits, neutral, FK, bodies.
inline void run_urdf(const std::string& xml) {
  robot::UrdfOptions options;
  options.package_paths = {fixture_dir() + "/pkg"};
  auto model = robot::RobotModel::load_urdf_string(xml, fixture_dir(), options, "fuzz.urdf");
  const Eigen::VectorXd q = model->neutral();
  robot::KinematicsData kd = model->make_data();
  robot::forward_kinematics(*model, q, kd);
  (void)model->collision_bodies();
}

}  // namespace ctamp::fuzz
