# sam_cli: what every main shares about its command line: flag parsing and the exit codes of docs/ERRORS.md.
add_library(sam_cli INTERFACE)
target_include_directories(sam_cli INTERFACE ${SAM_SOURCE_ROOT})
target_link_libraries(sam_cli INTERFACE CLI11::CLI11)
