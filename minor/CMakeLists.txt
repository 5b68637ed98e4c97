cmake_minimum_required(VERSION 3.0.2)
project(minor)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_updater
  geometry_msgs
  message_filters
  nav_msgs
  rosbag
  roscpp
  sensor_msgs
  std_srvs
  tf2
  tf2_msgs
  tf2_ros
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)

catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS diagnostic_updater geometry_msgs message_filters nav_msgs rosbag roscpp
    sensor_msgs std_srvs tf2 tf2_msgs tf2_ros visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# --- the ROS-free core: knows nothing of ROS, tested with gtest alone ---
add_library(${PROJECT_NAME}_core
  src/core/atomic_file.cpp
  src/core/branch_and_bound.cpp
  src/core/corrected_grid.cpp
  src/core/crc32.cpp
  src/core/dense_trajectory.cpp
  src/core/fixed_map.cpp
  src/core/global_localizer.cpp
  src/core/laser_scan.cpp
  src/core/localization_quality.cpp
  src/core/localizer.cpp
  src/core/loop_back_end.cpp
  src/core/loop_closer.cpp
  src/core/map_export.cpp
  src/core/map_renderer.cpp
  src/core/map_update.cpp
  src/core/mapper.cpp
  src/core/motion_model.cpp
  src/core/occupancy_grid.cpp
  src/core/odometry_fusion.cpp
  src/core/particle_filter.cpp
  src/core/pose_covariance.cpp
  src/core/pose_graph.cpp
  src/core/pose_hypotheses.cpp
  src/core/render_grid.cpp
  src/core/resampler.cpp
  src/core/resume_localization.cpp
  src/core/scan_matcher.cpp
  src/core/sensor_model.cpp
  src/core/slam_option_fields.cpp
  src/core/slam_state.cpp
  src/core/state_file.cpp
  src/core/submap_builder.cpp
  src/core/submap_cache.cpp
  src/core/thread_pool.cpp
  src/core/trajectory_map.cpp
)
# Ceres is the pose graph's private business: no public header includes it.
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${CERES_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC Threads::Threads PRIVATE ${CERES_LIBRARIES})

add_executable(benchmark_core src/benchmark/benchmark_core.cpp)
target_include_directories(benchmark_core PRIVATE test/support)
target_link_libraries(benchmark_core ${PROJECT_NAME}_core)
add_executable(benchmark_building src/benchmark/benchmark_building.cpp)
target_include_directories(benchmark_building PRIVATE test/support)
target_link_libraries(benchmark_building ${PROJECT_NAME}_core)

# --- the ROS shell: message conversion, parameters, the node, the offline runner ---
add_library(${PROJECT_NAME}_ros
  src/node/amcl_names.cpp
  src/node/bag_player.cpp
  src/node/gmapping_names.cpp
  src/node/localization_node.cpp
  src/node/localization_params.cpp
  src/node/localization_runner.cpp
  src/node/map_files.cpp
  src/node/map_publisher.cpp
  src/node/msg_conversion.cpp
  src/node/node_diagnostics.cpp
  src/node/offline_runner.cpp
  src/node/param_source.cpp
  src/node/particle_publisher.cpp
  src/node/queue_thread.cpp
  src/node/scan_processor.cpp
  src/node/scan_receiver.cpp
  src/node/slam_node.cpp
  src/node/slam_node_options.cpp
  src/node/slam_params.cpp
  src/node/slam_state_io.cpp
  src/node/tf_wait_queue.cpp
)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES}
  ${YAML_CPP_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_executable(slam_node src/node/slam_node_main.cpp)
target_link_libraries(slam_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(localization_node src/node/localization_node_main.cpp)
target_link_libraries(localization_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(slam_offline src/node/slam_offline.cpp)
target_link_libraries(slam_offline ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

install(TARGETS benchmark_building benchmark_core localization_node ${PROJECT_NAME}_core ${PROJECT_NAME}_ros slam_node slam_offline
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

# --- Python executables, and the package's data ---
catkin_install_python(PROGRAMS
  scripts/autodrive
  scripts/benchmark_live
  scripts/benchmark_localize
  scripts/benchmark_localize_sim
  scripts/benchmark_radish
  scripts/benchmark_state
  scripts/demo_recorder
  scripts/benchmark_sim
  scripts/benchmark_worlds
  scripts/check_robot
  scripts/evaluate
  scripts/in_terminal
  scripts/make_world_maps
  scripts/run_driver
  scripts/serve_map
  scripts/sim_node
  scripts/static_transform
  scripts/teleop_keyboard
  scripts/tf_relay
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY config launch rviz worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

# --- tests ---
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)

  file(GLOB CORE_TEST_SOURCES ${PROJECT_SOURCE_DIR}/test/core/test_*.cpp)
  catkin_add_gtest(test_core test/core/main.cpp ${CORE_TEST_SOURCES})
  if(TARGET test_core)
    target_include_directories(test_core PRIVATE test/support)
    target_link_libraries(test_core ${PROJECT_NAME}_core)
  endif()

  # The ROS shell's conversions, parameters, scan processor and files (no master).
  file(GLOB NODE_TEST_SOURCES ${PROJECT_SOURCE_DIR}/test/node/test_*.cpp)
  catkin_add_gtest(test_node test/node/main.cpp ${NODE_TEST_SOURCES})
  if(TARGET test_node)
    target_include_directories(test_node PRIVATE src/node test/support)
    target_link_libraries(test_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  endif()

  # Python unit tests (no ROS master): one pytest run over test/python.
  catkin_run_tests_target(pytest python pytest-python.xml
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/python --junit-xml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-python.xml"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

  file(GLOB ROSTESTS ${PROJECT_SOURCE_DIR}/test/rostest/*.test)
  foreach(t ${ROSTESTS})
    add_rostest(${t})
  endforeach()

  # Required arguments (bag.launch's bag, localize.launch's map) are given by their users.
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
endif()
