adaptsph_builtin_family(adaptsph_adaptivity SOURCES patterns.cpp criteria.cpp coarsening_strategies.cpp register.cpp)
