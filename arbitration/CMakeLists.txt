# The arbitration kernel: standard library only. Templates in the headers; the non-template
# parts (printing, names of enum values) in src/.
arbiter_module(arbitration INSTALL SOURCES src/print.cpp src/structure.cpp)
