# The model's physics (no external library).
tstune_test(arm_model_test LAYER model)
# The arm model against an independent rigid-body library (orocos KDL), when it is installed.
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  tstune_test(arm_model_kdl_test LAYER model)
  target_include_directories(arm_model_kdl_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(arm_model_kdl_test PRIVATE ${orocos_kdl_LIBRARIES})
else()
  message(STATUS "orocos KDL not found: arm_model_kdl_test (the cross-check against KDL) is not built (liborocos-kdl-dev)")
endif()
