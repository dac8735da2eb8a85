adaptsph_builtin_family(adaptsph_conditions SOURCES damping.cpp gravity.cpp initial_velocity.cpp motion.cpp register.cpp)
