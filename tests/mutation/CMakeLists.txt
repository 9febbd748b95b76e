# Each mutation of run.sh still applies to the code it breaks (the mutations themselves
# are run by hand: tests/mutation/run.sh, docs/mutation.md).
add_test(NAME Mutation.EveryMutationStillApplies
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --check-patterns)
