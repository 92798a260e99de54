# Verification: graph files (JSON), lint, the SMT proof of the invariants (z3), replay.
# z3++.h is slow to compile: it is included by src/smt.cpp only and never by a public header.
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(Z3 REQUIRED IMPORTED_TARGET z3)
arbiter_module(verification SOURCES src/format.cpp src/lint.cpp src/smt.cpp src/replay.cpp src/report.cpp
  src/promela.cpp src/spin.cpp src/shadow.cpp)
target_link_libraries(arbiter_verification PUBLIC arbiter::arbitration PRIVATE nlohmann_json::nlohmann_json PkgConfig::Z3)
