cmake_minimum_required(VERSION 3.10)
project(reflection_classifier)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# The libraries' own calls to their own functions (the registration's field lookups, the
# run's passes over stored scans) may be inlined: nothing interposes them.
add_compile_options(-fno-semantic-interposition)
# Debian's PCL is built as C++14, where PCL_MAKE_ALIGNED_OPERATOR_NEW gives PointCloud its own
# operator new/delete (Eigen's aligned malloc/free); in C++17 Eigen leaves them out. Without
# this, a cloud made here with the global new is freed in the library with free(): an ODR
# violation AddressSanitizer reports as alloc-dealloc-mismatch.
add_definitions(-DEIGEN_HAS_CXX17_OVERALIGN=0)

# RC_SANITIZE (clang only; scripts/sanitize.sh builds it in a workspace of its own): everything
# with AddressSanitizer and UndefinedBehaviorSanitizer, float-cast-overflow included, each
# finding fatal, plus coverage for libFuzzer and the fuzz targets of fuzz/. The rviz panel, the
# benchmarks and the rostests are left out of that build.
option(RC_SANITIZE "ASan + UBSan build with the fuzz targets (clang)" OFF)
if(RC_SANITIZE)
  set(RC_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${RC_SANITIZER_FLAGS} -fsanitize=fuzzer-no-link)
  add_link_options(${RC_SANITIZER_FLAGS})
endif()

set(CATKIN_DEPS
  roscpp roslib nodelet pluginlib message_filters std_msgs std_srvs sensor_msgs geometry_msgs nav_msgs
  visualization_msgs tf2 tf2_ros tf2_geometry_msgs diagnostic_updater diagnostic_msgs
  dynamic_reconfigure pcl_conversions rosbag tf2_msgs message_generation)
find_package(catkin REQUIRED COMPONENTS ${CATKIN_DEPS})
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PCL REQUIRED COMPONENTS common sample_consensus registration kdtree search)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)
find_package(urdfdom REQUIRED)

add_message_files(FILES
  ClassifiedScan.msg ClassifiedHistory.msg ReflectiveSurface.msg ReflectiveSurfaceArray.msg)
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs)
generate_dynamic_reconfigure_options(cfg/PreFilter.cfg cfg/PostFilter.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES reflection_classifier_scip reflection_classifier_core reflection_classifier_io
    reflection_classifier_emulator reflection_classifier_evaluation reflection_classifier_ros
    reflection_classifier_nodelets
  CATKIN_DEPENDS roscpp nodelet sensor_msgs geometry_msgs std_msgs message_runtime
  DEPENDS EIGEN3)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# Layers (docs/DESIGN.md, section 1): scip and core know nothing of each other; io, emulator,
# evaluation, ros and the nodelets build on them.
# SCIP 2.0 codec, transport and the device client (the driver's side): ROS-free.
add_library(reflection_classifier_scip
  src/scip/codec.cpp src/scip/protocol.cpp src/scip/connection.cpp src/scip/serial.cpp
  src/scip/urg_client.cpp
  src/scip/step_selection.cpp src/scip/scan_clock.cpp
  src/scip/device.cpp)
target_link_libraries(reflection_classifier_scip Threads::Threads)

# The algorithms: ROS-free, Eigen and PCL only. Pre-filter, the post-filter's pieces, the TSD
# grid with registration and its occupancy map, the parameter tables, and the chain that
# composes them.
add_library(reflection_classifier_core
  src/core/labels.cpp src/core/beam_directions.cpp src/core/surface_geometry.cpp src/core/ransac_lines.cpp
  src/core/prefilter.cpp src/core/history.cpp src/core/point_cells.cpp
  src/core/nearest_points.cpp src/core/material.cpp src/core/intensity_noise.cpp
  src/core/law_fit.cpp
  src/core/surface_labelling.cpp src/core/reflected_points.cpp src/core/pass_by_trigger.cpp
  src/core/global_surface.cpp src/core/hole_crossings.cpp src/core/hole_surfaces.cpp
  src/core/mirror_backs.cpp
  src/core/postfilter.cpp src/core/postfilter_stage.cpp src/core/tsd_grid.cpp
  src/core/tsd_registration.cpp src/core/occupancy_map.cpp src/core/tsd_mapper.cpp src/core/scan_gap.cpp
  src/core/odometry_calibration.cpp src/core/unexplained_turn.cpp
  src/core/parameters.cpp src/core/chain.cpp src/core/surface_sharing.cpp
  src/core/mapper_scan_gate.cpp src/core/mapper_tracking.cpp
  src/core/navigation_scan.cpp src/core/scan_blocks.cpp
  src/core/planar_line_model.cpp)
target_include_directories(reflection_classifier_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(reflection_classifier_core ${PCL_LIBRARIES} Threads::Threads)

# Formats into and out of the core's types (ROS-free): map_server files (OpenCV, yaml-cpp),
# surface and parameter YAML, the laser mount from a URDF (urdfdom), a SCIP echo record as an
# EchoScan.
add_library(reflection_classifier_io
  src/io/map_files.cpp src/io/surface_file.cpp src/io/params_file.cpp src/io/laser_mount.cpp
  src/io/scip_scan.cpp)
target_include_directories(reflection_classifier_io SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(reflection_classifier_io reflection_classifier_core reflection_classifier_scip
  ${OpenCV_LIBS} yaml-cpp ${urdfdom_LIBRARIES})

# The SCIP emulator: world files, scanner physics, the SCIP server (ROS-free).
add_library(reflection_classifier_emulator
  src/emulator/world.cpp src/emulator/scanner_model.cpp src/emulator/emulator.cpp
  src/emulator/scene_generator.cpp src/emulator/device_profile.cpp src/emulator/pty_endpoint.cpp)
target_link_libraries(reflection_classifier_emulator reflection_classifier_scip yaml-cpp)

# Evaluation against an emulated world's truth: materials, overlaps, map scores (ROS-free).
add_library(reflection_classifier_evaluation src/evaluation/world_truth.cpp
  src/evaluation/label_scores.cpp src/evaluation/layer_image.cpp src/evaluation/surface_scores.cpp
  src/evaluation/sensor_statistics.cpp src/evaluation/statistics_report.cpp
  src/evaluation/statistics_plot.cpp
  src/evaluation/scene_evaluation.cpp src/evaluation/continuity_noise.cpp
  src/evaluation/map_coverage.cpp src/evaluation/confidence_calibration.cpp
  src/evaluation/emulated_drive.cpp src/evaluation/trajectory_error.cpp
  src/evaluation/navigation_truth.cpp src/evaluation/obstacle_grid.cpp)
target_link_libraries(reflection_classifier_evaluation reflection_classifier_emulator
  reflection_classifier_io reflection_classifier_core ${OpenCV_LIBS})

# ROS adapters (no nodelet): messages to and from the core's types, displays, parameters
# from the parameter server, wire checks.
add_library(reflection_classifier_ros
  src/ros/conversions.cpp src/ros/display.cpp src/ros/map_messages.cpp src/ros/wire_checks.cpp
  src/ros/parameters.cpp src/ros/history_msg.cpp)
target_link_libraries(reflection_classifier_ros reflection_classifier_core
  reflection_classifier_scip ${catkin_LIBRARIES})
add_dependencies(reflection_classifier_ros ${PROJECT_NAME}_generate_messages_cpp)

# The nodelet plugin (nodelets.xml): thin nodelets, topics, tf, diagnostics.
add_library(reflection_classifier_nodelets
  src/nodelets/scip_emulator_nodelet.cpp src/nodelets/urg_driver_nodelet.cpp
  src/nodelets/prefilter_nodelet.cpp src/nodelets/postfilter_nodelet.cpp
  src/nodelets/tsd_mapper_nodelet.cpp)
target_link_libraries(reflection_classifier_nodelets reflection_classifier_ros
  reflection_classifier_io reflection_classifier_core reflection_classifier_scip
  reflection_classifier_emulator ${catkin_LIBRARIES})
add_dependencies(reflection_classifier_nodelets
  ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

# rviz panel: built when Debian's librviz-dev is installed (the scripts install it).
if(NOT RC_SANITIZE)
  find_package(rviz QUIET)
endif()
if(rviz_FOUND)
  find_package(Qt5 REQUIRED COMPONENTS Widgets)
  add_library(reflection_classifier_rviz src/rviz/surfaces_panel.cpp src/rviz/surfaces_panel.h)
  set_target_properties(reflection_classifier_rviz PROPERTIES AUTOMOC ON)
  target_include_directories(reflection_classifier_rviz SYSTEM PRIVATE ${rviz_INCLUDE_DIRS})
  target_link_libraries(reflection_classifier_rviz reflection_classifier_core ${rviz_LIBRARIES} Qt5::Widgets
    ${catkin_LIBRARIES})
  add_dependencies(reflection_classifier_rviz ${PROJECT_NAME}_generate_messages_cpp)
  install(TARGETS reflection_classifier_rviz LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
else()
  message(STATUS "rviz not found: the Surfaces panel is not built")
endif()

foreach(pair scip_emulator:ScipEmulator urg_driver:UrgDriver prefilter:PreFilter postfilter:PostFilter tsd_mapper:TsdMapper)
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 node)
  list(GET parts 1 type)
  add_executable(${node} src/tools/nodelet_node.cpp)
  target_compile_definitions(${node} PRIVATE NODE_NAME="${node}"
    NODELET_TYPE="reflection_classifier/${type}")
  target_link_libraries(${node} ${catkin_LIBRARIES})
endforeach()

foreach(tool classify_bag emulate_bag)
  add_executable(${tool} src/tools/${tool}.cpp)
  add_dependencies(${tool} ${PROJECT_NAME}_generate_messages_cpp)
endforeach()
target_link_libraries(classify_bag reflection_classifier_ros reflection_classifier_io yaml-cpp
  ${catkin_LIBRARIES})
target_link_libraries(emulate_bag reflection_classifier_ros reflection_classifier_io
  reflection_classifier_emulator ${catkin_LIBRARIES})
add_executable(sensor_statistics src/tools/sensor_statistics.cpp)
target_link_libraries(sensor_statistics reflection_classifier_ros
  reflection_classifier_evaluation ${catkin_LIBRARIES})
add_dependencies(sensor_statistics ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS sensor_statistics RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Generated scenes through the offline chain, scored against their truth (ROS-free).
add_executable(evaluate_scenes src/tools/evaluate_scenes.cpp)
target_link_libraries(evaluate_scenes reflection_classifier_evaluation reflection_classifier_io
  ${OpenCV_LIBS}
  Threads::Threads)

add_executable(demo_monitor src/tools/demo_monitor.cpp)
target_link_libraries(demo_monitor reflection_classifier_ros reflection_classifier_evaluation
  reflection_classifier_io ${OpenCV_LIBS} ${catkin_LIBRARIES})
add_dependencies(demo_monitor ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS reflection_classifier_scip reflection_classifier_core reflection_classifier_io
  reflection_classifier_emulator reflection_classifier_evaluation reflection_classifier_ros
  reflection_classifier_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS scip_emulator urg_driver prefilter postfilter tsd_mapper demo_monitor classify_bag emulate_bag
  evaluate_scenes
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch worlds config rviz urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelets.xml rviz_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(NOT RC_SANITIZE)
  find_package(benchmark QUIET)
endif()
if(benchmark_FOUND)
  add_definitions(-DWORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
  add_executable(bench_scip_decode bench/bench_scip_decode.cpp)
  target_link_libraries(bench_scip_decode reflection_classifier_scip benchmark::benchmark)
  add_executable(bench_prefilter bench/bench_prefilter.cpp)
  target_link_libraries(bench_prefilter reflection_classifier_core reflection_classifier_evaluation
    reflection_classifier_emulator reflection_classifier_io reflection_classifier_ros
    benchmark::benchmark ${catkin_LIBRARIES})
  target_compile_definitions(bench_prefilter PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(bench_tsd bench/bench_tsd.cpp)
  target_link_libraries(bench_tsd reflection_classifier_core benchmark::benchmark ${catkin_LIBRARIES})
  target_compile_definitions(bench_tsd PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(bench_scene_evaluation bench/bench_scene_evaluation.cpp)
  target_link_libraries(bench_scene_evaluation reflection_classifier_evaluation
    benchmark::benchmark Threads::Threads)
  add_executable(bench_postfilter bench/bench_postfilter.cpp)
  target_link_libraries(bench_postfilter reflection_classifier_core reflection_classifier_evaluation
    reflection_classifier_io reflection_classifier_emulator benchmark::benchmark)
  add_executable(bench_chain bench/bench_chain.cpp)
  target_link_libraries(bench_chain reflection_classifier_core reflection_classifier_scip
    reflection_classifier_io reflection_classifier_emulator benchmark::benchmark
    ${catkin_LIBRARIES})
  target_compile_definitions(bench_chain PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # First echoes as a LaserScan for bench/hector_side_by_side.sh (a helper, not a benchmark).
  add_executable(first_echo_relay bench/first_echo_relay.cpp)
  target_link_libraries(first_echo_relay reflection_classifier_ros ${catkin_LIBRARIES})
  add_dependencies(first_echo_relay ${PROJECT_NAME}_generate_messages_cpp)
endif()

if(RC_SANITIZE)
  # libFuzzer targets (scripts/fuzz.sh runs them) and the tool that writes their seeds.
  set(RC_FUZZ_TARGETS fuzz_scip_reply fuzz_emulator_commands fuzz_world fuzz_params
    fuzz_scan_path)
  foreach(target ${RC_FUZZ_TARGETS})
    add_executable(${target} fuzz/${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${target} PRIVATE WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
  endforeach()
  target_link_libraries(fuzz_scip_reply reflection_classifier_scip)
  target_link_libraries(fuzz_emulator_commands reflection_classifier_emulator)
  target_link_libraries(fuzz_world reflection_classifier_emulator)
  target_link_libraries(fuzz_params reflection_classifier_io)
  target_link_libraries(fuzz_scan_path reflection_classifier_ros)
  add_executable(make_seeds fuzz/make_seeds.cpp)
  target_link_libraries(make_seeds reflection_classifier_ros reflection_classifier_emulator)
  target_compile_definitions(make_seeds PRIVATE WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
    SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzz_scan_path ${PROJECT_NAME}_generate_messages_cpp)
  add_dependencies(make_seeds ${PROJECT_NAME}_generate_messages_cpp)
  add_custom_target(rc_fuzz DEPENDS ${RC_FUZZ_TARGETS} make_seeds)
endif()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  # Every launch file parses and names only packages that exist and are declared.
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
  add_definitions(-DWORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
  # Unit tests: plain gtest on the core, no roscore. Each links gtest_main.
  function(rc_unit_test name)
    catkin_add_gtest(${name} test/unit/${name}.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} ${ARGN} gtest_main)
    add_dependencies(rc_unit_tests ${name})
  endfunction()
  # Every unit test (not the rostests): what the sanitizer build runs.
  add_custom_target(rc_unit_tests)
  rc_unit_test(test_scip_codec reflection_classifier_scip)
  rc_unit_test(test_step_selection reflection_classifier_scip)
  rc_unit_test(test_scan_clock reflection_classifier_scip)
  rc_unit_test(test_world reflection_classifier_emulator)
  rc_unit_test(test_scanner_model reflection_classifier_emulator)
  rc_unit_test(test_emulator reflection_classifier_emulator)
  rc_unit_test(test_serial reflection_classifier_emulator)
  set(RC_EMULATED reflection_classifier_core reflection_classifier_evaluation)
  rc_unit_test(test_prefilter ${RC_EMULATED})
  rc_unit_test(test_postfilter ${RC_EMULATED})
  rc_unit_test(test_history ${RC_EMULATED})
  rc_unit_test(test_beam_directions reflection_classifier_core Threads::Threads)
  rc_unit_test(test_tsd_grid ${RC_EMULATED})
  rc_unit_test(test_surface_geometry reflection_classifier_core)
  rc_unit_test(test_ransac_lines reflection_classifier_core)
  rc_unit_test(test_planar_line_model reflection_classifier_core)
  target_include_directories(test_planar_line_model SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(test_planar_line_model ${PCL_LIBRARIES})
  rc_unit_test(test_point_cells reflection_classifier_core)
  rc_unit_test(test_cell_table reflection_classifier_core)
  rc_unit_test(test_scan_gap reflection_classifier_core)
  rc_unit_test(test_nearest_points reflection_classifier_core)
  rc_unit_test(test_material reflection_classifier_core)
  rc_unit_test(test_intensity_noise reflection_classifier_core)
  rc_unit_test(test_law_fit reflection_classifier_core)
  rc_unit_test(test_scan_blocks reflection_classifier_core)
  rc_unit_test(test_global_surface reflection_classifier_core)
  rc_unit_test(test_hole_crossings reflection_classifier_core)
  rc_unit_test(test_hole_surfaces reflection_classifier_core)
  rc_unit_test(test_mirror_backs reflection_classifier_core)
  rc_unit_test(test_surface_labelling ${RC_EMULATED})
  rc_unit_test(test_reflected_points ${RC_EMULATED})
  rc_unit_test(test_pass_by_trigger ${RC_EMULATED})
  rc_unit_test(test_postfilter_stage ${RC_EMULATED})
  rc_unit_test(test_tsd_registration ${RC_EMULATED})
  rc_unit_test(test_tsd_mapper ${RC_EMULATED})
  rc_unit_test(test_odometry_calibration reflection_classifier_core)
  rc_unit_test(test_unexplained_turn reflection_classifier_core)
  rc_unit_test(test_mapper_scan_gate reflection_classifier_core)
  rc_unit_test(test_mapper_tracking reflection_classifier_core)
  rc_unit_test(test_scan_arrivals reflection_classifier_core)
  rc_unit_test(test_trajectory_thinning reflection_classifier_core)
  rc_unit_test(test_latest_only_queue reflection_classifier_core)
  rc_unit_test(test_map_files reflection_classifier_io ${RC_EMULATED})
  rc_unit_test(test_parameters reflection_classifier_core yaml-cpp ${catkin_LIBRARIES})
  add_dependencies(test_parameters ${PROJECT_NAME}_gencfg)
  target_compile_definitions(test_parameters PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rc_unit_test(test_params_file reflection_classifier_io)
  rc_unit_test(test_readme_parameters reflection_classifier_core)
  rc_unit_test(test_surface_file reflection_classifier_io yaml-cpp)
  rc_unit_test(test_laser_mount reflection_classifier_io)
  rc_unit_test(test_surface_sharing reflection_classifier_core)
  target_compile_definitions(test_laser_mount PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rc_unit_test(test_chain ${RC_EMULATED})
  rc_unit_test(test_navigation_scan ${RC_EMULATED})
  rc_unit_test(test_navigation_truth ${RC_EMULATED})
  rc_unit_test(test_world_truth ${RC_EMULATED})
  rc_unit_test(test_label_scores ${RC_EMULATED})
  rc_unit_test(test_trajectory_error ${RC_EMULATED})
  rc_unit_test(test_emulated_drive ${RC_EMULATED})
  rc_unit_test(test_surface_scores ${RC_EMULATED})
  rc_unit_test(test_confidence_calibration ${RC_EMULATED})
  rc_unit_test(test_scene_generator ${RC_EMULATED})
  rc_unit_test(test_scene_evaluation ${RC_EMULATED} yaml-cpp)
  add_dependencies(test_scene_evaluation evaluate_scenes)
  target_compile_definitions(test_scene_evaluation PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  rc_unit_test(test_conversions reflection_classifier_ros)
  add_dependencies(test_conversions ${PROJECT_NAME}_generate_messages_cpp)
  rc_unit_test(test_history_msg reflection_classifier_ros)
  add_dependencies(test_history_msg ${PROJECT_NAME}_generate_messages_cpp)
  rc_unit_test(test_display reflection_classifier_ros)
  rc_unit_test(test_map_messages reflection_classifier_ros)
  rc_unit_test(test_classify_bag reflection_classifier_ros reflection_classifier_evaluation
    reflection_classifier_io ${catkin_LIBRARIES})
  add_dependencies(test_classify_bag classify_bag emulate_bag ${PROJECT_NAME}_generate_messages_cpp)
  target_compile_definitions(test_classify_bag PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  rc_unit_test(test_classify_bag_navigation reflection_classifier_ros
    reflection_classifier_evaluation ${catkin_LIBRARIES})
  add_dependencies(test_classify_bag_navigation classify_bag emulate_bag
    ${PROJECT_NAME}_generate_messages_cpp)
  target_compile_definitions(test_classify_bag_navigation PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  rc_unit_test(test_tool_inputs ${catkin_LIBRARIES})
  add_dependencies(test_tool_inputs classify_bag emulate_bag)
  target_compile_definitions(test_tool_inputs PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  rc_unit_test(test_real_recording reflection_classifier_ros reflection_classifier_evaluation
    reflection_classifier_io ${catkin_LIBRARIES})
  target_compile_definitions(test_real_recording PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rc_unit_test(test_sensor_statistics reflection_classifier_ros ${RC_EMULATED} ${catkin_LIBRARIES})
  target_compile_definitions(test_sensor_statistics PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  add_rostest_gtest(test_driver_emulator test/ros/driver_emulator.test test/ros/test_driver_emulator.cpp)
  target_link_libraries(test_driver_emulator reflection_classifier_emulator ${catkin_LIBRARIES})
  add_rostest(test/ros/driver_emulator_node.test DEPENDENCIES test_driver_emulator)
  add_dependencies(test_driver_emulator ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest_gtest(test_driver_device test/ros/driver_serial_utm30lx.test
    test/ros/test_driver_device.cpp)
  target_link_libraries(test_driver_device reflection_classifier_emulator ${catkin_LIBRARIES})
  foreach(device serial_urg04lx serial_ust10lx tcp_ust10lx)
    add_rostest(test/ros/driver_${device}.test DEPENDENCIES test_driver_device)
  endforeach()
  add_rostest_gtest(test_prefilter_chain test/ros/prefilter_chain.test test/ros/test_prefilter_chain.cpp)
  target_link_libraries(test_prefilter_chain ${catkin_LIBRARIES})
  add_dependencies(test_prefilter_chain ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest_gtest(test_mapper_chain test/ros/mapper_chain.test test/ros/test_mapper_chain.cpp)
  target_link_libraries(test_mapper_chain reflection_classifier_evaluation ${catkin_LIBRARIES})
  add_rostest_gtest(test_postfilter_chain test/ros/postfilter_chain.test test/ros/test_postfilter_chain.cpp)
  target_link_libraries(test_postfilter_chain ${catkin_LIBRARIES})
  add_dependencies(test_postfilter_chain ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest_gtest(test_known_surfaces test/ros/known_surfaces.test test/ros/test_known_surfaces.cpp)
  target_link_libraries(test_known_surfaces reflection_classifier_ros reflection_classifier_io
    ${RC_EMULATED}
    ${catkin_LIBRARIES})
  add_dependencies(test_known_surfaces ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest_gtest(test_localization test/ros/localization.test test/ros/test_localization.cpp)
  target_link_libraries(test_localization reflection_classifier_ros reflection_classifier_io
    ${RC_EMULATED}
    ${catkin_LIBRARIES})
  add_dependencies(test_localization ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest(test/ros/localization_lost.test DEPENDENCIES test_localization)
  add_rostest_gtest(test_two_robots test/ros/two_robots.test test/ros/test_two_robots.cpp)
  target_link_libraries(test_two_robots ${catkin_LIBRARIES})
  add_dependencies(test_two_robots ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest_gtest(test_replay_recording test/ros/replay_recording.test test/ros/test_replay_recording.cpp)
  target_link_libraries(test_replay_recording ${catkin_LIBRARIES})
  add_rostest(test/ros/rviz_config.test)
  if(TARGET reflection_classifier_rviz)
    add_rostest_gtest(test_surfaces_panel test/ros/surfaces_panel.test
      test/ros/test_surfaces_panel.cpp)
    target_include_directories(test_surfaces_panel SYSTEM PRIVATE ${rviz_INCLUDE_DIRS}
      ${PROJECT_SOURCE_DIR}/src/rviz)
    target_link_libraries(test_surfaces_panel reflection_classifier_rviz ${rviz_LIBRARIES}
      Qt5::Widgets ${catkin_LIBRARIES})
    add_dependencies(test_surfaces_panel ${PROJECT_NAME}_generate_messages_cpp)
  endif()
  add_rostest_gtest(test_chain_rates test/ros/chain_rates.test test/ros/test_chain_rates.cpp)
  find_package(topic_tools REQUIRED)
  target_include_directories(test_chain_rates PRIVATE ${topic_tools_INCLUDE_DIRS})
  target_link_libraries(test_chain_rates ${topic_tools_LIBRARIES} ${catkin_LIBRARIES})
  add_rostest_gtest(test_regression_bag test/ros/regression_drive_by_mirror.test
    test/ros/test_regression_bag.cpp)
  target_link_libraries(test_regression_bag reflection_classifier_ros reflection_classifier_evaluation
    ${catkin_LIBRARIES})
  add_dependencies(test_regression_bag ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest(test/ros/regression_drive_by.test DEPENDENCIES test_regression_bag)
  add_rostest(test/ros/regression_museum.test DEPENDENCIES test_regression_bag)
  add_rostest_gtest(test_navigation_scan_ros test/ros/navigation_scan.test
    test/ros/test_navigation_scan.cpp)
  target_link_libraries(test_navigation_scan_ros reflection_classifier_ros
    reflection_classifier_evaluation ${catkin_LIBRARIES})
  add_dependencies(test_navigation_scan_ros ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest_gtest(test_online_offline test/ros/online_offline.test
    test/ros/test_online_offline.cpp)
  target_link_libraries(test_online_offline reflection_classifier_ros ${catkin_LIBRARIES})
  add_dependencies(test_online_offline classify_bag ${PROJECT_NAME}_generate_messages_cpp)
  target_compile_definitions(test_online_offline PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  add_rostest_gtest(test_bad_input test/ros/bad_input.test test/ros/test_bad_input.cpp)
  target_link_libraries(test_bad_input ${catkin_LIBRARIES})
  add_dependencies(test_bad_input ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest_gtest(test_robot_launch test/ros/robot_launch.test test/ros/test_robot_launch.cpp)
  target_link_libraries(test_robot_launch ${catkin_LIBRARIES})
  add_dependencies(test_robot_launch ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest(test/ros/robot_launch_moved_mount.test DEPENDENCIES test_robot_launch)
endif()
