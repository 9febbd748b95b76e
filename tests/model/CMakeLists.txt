# The model's physics (no external library).
tstune_test(arm_model_test LAYER model)
# Serial chains from URDF: the loader and its errors; the chain's dynamics.
tstune_test(urdf_chain_test LAYER model)
tstune_test(chain_arm_test LAYER model)
# The two-link arm at K states in one pass (the lane-batched engine's first piece).
tstune_test(two_link_lanes_test LAYER model)
target_link_libraries(two_link_lanes_test PRIVATE hwy::hwy)
tstune_test(chain_lanes_test LAYER model)
target_link_libraries(chain_lanes_test PRIVATE hwy::hwy)
# The elementary functions both engines share, one value at a time.
tstune_test(lane_math_test LAYER model)
target_link_libraries(lane_math_test PRIVATE hwy::hwy)
# A seeded mutation fuzzer for URDF files: a chain or a ConfigError, never a crash.
tstune_test(urdf_fuzz_test LAYER model)
# The arm models against an independent rigid-body library (orocos KDL), when it is installed.
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  tstune_test(arm_model_kdl_test LAYER model)
  target_include_directories(arm_model_kdl_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(arm_model_kdl_test PRIVATE ${orocos_kdl_LIBRARIES})
  # The KDL chain is made from urdfdom's model in the test, independently of tstune's loader.
  tstune_test(chain_arm_kdl_test LAYER model)
  target_include_directories(chain_arm_kdl_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(chain_arm_kdl_test PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
else()
  message(STATUS "orocos KDL not found: arm_model_kdl_test and chain_arm_kdl_test (the cross-checks against KDL) are not built (liborocos-kdl-dev)")
endif()
