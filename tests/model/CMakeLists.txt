# The arm model against an independent rigid-body library (orocos KDL).
find_package(orocos_kdl REQUIRED)
tstune_test(arm_model_test LAYER model)
target_include_directories(arm_model_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(arm_model_test PRIVATE ${orocos_kdl_LIBRARIES})
