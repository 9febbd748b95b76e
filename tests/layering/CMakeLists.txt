# The layers' lines on the source tree: JSON only in io, no command line in the
# optimizer, no private header in the command line.
add_test(NAME Layering.SerializationOptimizerAndCliLinesHold
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR})
