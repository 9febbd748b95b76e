# The documentation's checks. docs_numbers: every number of README.md's result tables is
# what scripts/docs_numbers.py computes from the committed configs, gains and runs (a
# changed simulator, run or README number turns it red; `--write` updates the README).
# template_config_*: the config a user copies, configs/template.json (with its comments),
# is read, its arm resolved and its scenario simulated (stdout only, no file written).
add_test(NAME docs_numbers COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/docs_numbers.py --check --binary $<TARGET_FILE:tstune> --root ${PROJECT_SOURCE_DIR})
add_test(NAME template_config_model
         COMMAND $<TARGET_FILE:tstune> model ${PROJECT_SOURCE_DIR}/configs/template.json
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME template_config_simulate
         COMMAND $<TARGET_FILE:tstune> simulate ${PROJECT_SOURCE_DIR}/configs/template.json
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_numbers PROPERTIES TIMEOUT 60)
