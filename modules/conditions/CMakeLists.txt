adaptsph_builtin_family(adaptsph_conditions SOURCES gravity.cpp initial_velocity.cpp motion.cpp register.cpp)
