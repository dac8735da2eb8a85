adaptsph_builtin_family(adaptsph_solid SOURCES eos.cpp strength.cpp register.cpp)
