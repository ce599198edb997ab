# End-to-end tests of the turnlab command line: they run the built binary.
turnlab_add_test(app_cli_test SOURCES cli_test.cpp LIBS turnlab_common nlohmann_json::nlohmann_json)
add_dependencies(app_cli_test turnlab)
target_compile_definitions(app_cli_test PRIVATE TURNLAB_CLI="$<TARGET_FILE:turnlab>")

turnlab_add_test(app_render_cli_test SOURCES render_cli_test.cpp LIBS turnlab_common)
add_dependencies(app_render_cli_test turnlab)
target_compile_definitions(app_render_cli_test PRIVATE TURNLAB_CLI="$<TARGET_FILE:turnlab>")

turnlab_add_test(app_study_cli_test SOURCES study_cli_test.cpp LIBS turnlab_common)
add_dependencies(app_study_cli_test turnlab)
target_compile_definitions(app_study_cli_test PRIVATE TURNLAB_CLI="$<TARGET_FILE:turnlab>")

turnlab_add_test(app_score_cli_test SOURCES score_cli_test.cpp LIBS turnlab_common nlohmann_json::nlohmann_json)
add_dependencies(app_score_cli_test turnlab)
target_compile_definitions(app_score_cli_test PRIVATE TURNLAB_CLI="$<TARGET_FILE:turnlab>")

turnlab_add_test(app_real_data_cli_test SOURCES real_data_cli_test.cpp LIBS turnlab_common)
add_dependencies(app_real_data_cli_test turnlab)
target_compile_definitions(app_real_data_cli_test PRIVATE TURNLAB_CLI="$<TARGET_FILE:turnlab>")

turnlab_add_test(app_plugin_cli_test SOURCES plugin_cli_test.cpp LIBS turnlab_common nlohmann_json::nlohmann_json)
add_dependencies(app_plugin_cli_test turnlab test_window_planner test_other_abi_plugin)
target_compile_definitions(app_plugin_cli_test PRIVATE TURNLAB_CLI="$<TARGET_FILE:turnlab>"
                           TURNLAB_TEST_PLUGINS="${CMAKE_BINARY_DIR}/plugins")

turnlab_add_test(app_peer_cli_test SOURCES peer_cli_test.cpp LIBS turnlab_common nlohmann_json::nlohmann_json)
add_dependencies(app_peer_cli_test turnlab)
target_compile_definitions(app_peer_cli_test PRIVATE TURNLAB_CLI="$<TARGET_FILE:turnlab>")
