# mwdctl record-import, run as a user would: the paper's Table 1 as a CSV and
# a candump log written by hand from docs/wire-can.md, each imported and then
# replayed with mwdctl replay (values, line numbers, counts, exit codes).
add_test(NAME cli.mwdctl_record_import
         COMMAND ${CMAKE_COMMAND} -E env MWDCTL=$<TARGET_FILE:mwdctl> DATA=${MWD_DATA_DIR} CONFIG_DIR=${PROJECT_SOURCE_DIR}/config
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/mwdctl_record_import_test.sh)
set_tests_properties(cli.mwdctl_record_import PROPERTIES LABELS unit TIMEOUT 120)
