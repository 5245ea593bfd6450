# DDS-Security for a lab (issue 10; README "DDS-Security"):
#   maglev_security  the access policy (a pure function of the scenario plan), the governance
#                    and permissions documents, the lab CA and identities (OpenSSL 3 C API),
#                    the fail-closed checks and the Fast DDS properties of a participant
#   maglev-security  init / update / check of a lab's security directory
find_package(OpenSSL REQUIRED)
find_package(tinyxml2 REQUIRED)
maglev_library(maglev_security ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS maglev_scenario OpenSSL::Crypto tinyxml2::tinyxml2 spdlog::spdlog fmt::fmt)

add_executable(maglev-security ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/app/security_cli.cpp)
target_include_directories(maglev-security PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_link_libraries(maglev-security PRIVATE maglev_security maglev_participant fmt::fmt)
maglev_warnings(maglev-security)

# Unit tests (build/tests/unit_security), from tests/unit/security/: the policy, the files and
# their fail-closed checks, the command line, and real secured Fast DDS participants.
maglev_unit_test(unit_security security
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/app/security_cli.cpp
  LIBS maglev_security maglev_participant maglev_runtime maglev_idl maglev_test_process fastrtps)
if(TARGET unit_security)
  target_include_directories(unit_security PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
  target_compile_definitions(unit_security PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
