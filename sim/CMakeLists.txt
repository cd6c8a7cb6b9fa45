# graspbench_render: the pinhole camera, OSMesa off-screen rendering, sensor noise and frame files.
# No Bullet; it draws whatever meshes and poses it is given.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(graspbench_render STATIC ${RENDER_SOURCES})
target_include_directories(graspbench_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(graspbench_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(graspbench_render PUBLIC graspbench_common Eigen3::Eigen ${OpenCV_LIBS}
                                        PUBLIC nlohmann_json::nlohmann_json PRIVATE PkgConfig::OSMESA)

# graspbench_sim: scenes, assets, the Bullet world, the robot, kinematics and grasp execution, one folder of
# src/ per room: scene/ (scene and asset loading), robot/ (model, kinematics, gripper), world/ (the Bullet world,
# placement), grasp/ (execution, the geometric planner, the free gripper, watchers, failure reasons).
# Bullet's double-precision build (Debian ships both): contact and FK accuracy at the 1e-6 m level, and
# grasps that do not jitter. Headers and libraries must agree, hence the PUBLIC definition.
find_package(Bullet REQUIRED CONFIGS BulletConfig-float64.cmake)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
# TinyXML, the XML parser urdfdom is built on: URDF objects' <contact> element, which urdfdom skips.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/robot/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/world/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/grasp/*.cpp)
add_library(graspbench_sim STATIC ${SIM_SOURCES})
target_include_directories(graspbench_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(graspbench_sim SYSTEM PUBLIC ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR} ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(graspbench_sim PUBLIC BT_USE_DOUBLE_PRECISION)
target_link_directories(graspbench_sim PUBLIC ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS})
target_link_libraries(graspbench_sim
  PUBLIC graspbench_render Eigen3::Eigen yaml-cpp
         BulletDynamics-float64 BulletCollision-float64 LinearMath-float64 HACD-float64
         ${urdfdom_LIBRARIES}
  PRIVATE assimp::assimp nlohmann_json::nlohmann_json PkgConfig::TINYXML)
