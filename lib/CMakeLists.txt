sailtraj_add_layer(sailtraj_lib DEPS Eigen3::Eigen)
# ERFA (the ephemerides of lib/ephemeris.cc) is private: no public header includes erfa.h.
target_link_libraries(sailtraj_lib PRIVATE SailtrajErfa::erfa)
