add_executable(raycontact_cli cli/raycontact_cli.cpp)
set_target_properties(raycontact_cli PROPERTIES OUTPUT_NAME raycontact)
target_link_libraries(raycontact_cli PRIVATE raycontact::raycontact raycontact_warnings)
install(TARGETS raycontact_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
